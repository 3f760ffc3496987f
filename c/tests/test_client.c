/*
 * test_client.c: tier 1, black-box tests of the gimbal client against a fake platform
 * (records every frame sent, a settable clock) and a fake gimbal built from the library's
 * own framing (replies in both layouts, split into CAN frames).
 */
#include "djir.h"
#include "test_util.h"

typedef struct {
    uint32_t now;
    uint8_t sent[4096];
    size_t sent_len;
    int frames;
    int fail_at; /* frame number that fails, or -1 */
    int locks, unlocks;
    djir_client_t *client; /* for the re-entrancy test */
    int reentrant_rc;
    int try_reentry;
} fake_t;

static int fake_send(void *ctx, uint32_t id, const uint8_t *data, uint8_t len)
{
    fake_t *f = (fake_t *)ctx;
    if (id != DJIR_CAN_ID_HOST_TX || len == 0 || len > 8) {
        return -1;
    }
    if (f->frames == f->fail_at) {
        return -1;
    }
    if (f->try_reentry) {
        uint8_t q = 1;
        f->try_reentry = 0;
        f->reentrant_rc = djir_client_send(f->client, 0x0E, 0x02, &q, 1, 0x00, 0, NULL, NULL);
    }
    memcpy(f->sent + f->sent_len, data, len);
    f->sent_len += len;
    f->frames++;
    return 0;
}

static uint32_t fake_now(void *ctx)
{
    return ((fake_t *)ctx)->now;
}

static void fake_lock(void *ctx)
{
    ((fake_t *)ctx)->locks++;
}

static void fake_unlock(void *ctx)
{
    ((fake_t *)ctx)->unlocks++;
}

typedef struct {
    int calls;
    int status;
    uint16_t seq;
    uint8_t rc;
    int legacy;
    uint8_t body[64];
    size_t body_len;
} reply_log_t;

static void on_reply(void *user, const djir_reply_t *r)
{
    reply_log_t *log = (reply_log_t *)user;
    log->calls++;
    log->status = r->status;
    log->seq = r->seq;
    log->rc = r->return_code;
    log->legacy = r->legacy;
    log->body_len = r->body_len;
    if (r->body != NULL && r->body_len <= sizeof(log->body)) {
        memcpy(log->body, r->body, r->body_len);
    }
}

typedef struct {
    int calls;
    uint8_t cmd_id;
    size_t len;
} push_log_t;

static void on_push(void *user, uint8_t cmd_set, uint8_t cmd_id, const uint8_t *payload, size_t len)
{
    push_log_t *log = (push_log_t *)user;
    (void)cmd_set;
    (void)payload;
    log->calls++;
    log->cmd_id = cmd_id;
    log->len = len;
}

/* The gimbal answers: frame `data` with `seq` as a reply and feed it in CAN frames. */
static void gimbal_says(djir_client_t *c, uint16_t seq, uint8_t cmd_type, const uint8_t *data, uint16_t len)
{
    uint8_t pkt[300];
    djir_packet_t p;
    int n;
    size_t i;
    memset(&p, 0, sizeof(p));
    p.data = data;
    p.data_len = len;
    p.seq = seq;
    p.cmd_type = cmd_type;
    n = djir_packet_encode(&p, pkt, sizeof(pkt));
    for (i = 0; i < DJIR_CAN_FRAME_COUNT(n); i++) {
        const uint8_t *f = NULL;
        uint8_t fl = djir_can_frame(pkt, (size_t)n, i, &f);
        djir_client_on_frame(c, DJIR_CAN_ID_GIMBAL_TX, 0, f, fl);
        /* other bus traffic between our frames */
        djir_client_on_frame(c, 0x530, 0, f, fl);
    }
}

static djir_client_t client;

static void setup(fake_t *f, push_log_t *pushes)
{
    djir_platform_t plat;
    memset(f, 0, sizeof(*f));
    f->fail_at = -1;
    f->client = &client;
    memset(&plat, 0, sizeof(plat));
    plat.send_frame = fake_send;
    plat.now_ms = fake_now;
    plat.lock = fake_lock;
    plat.unlock = fake_unlock;
    plat.ctx = f;
    CHECK(djir_client_init(&client, &plat, on_push, pushes) == DJIR_OK);
}

int main(void)
{
    fake_t f;
    push_log_t pushes;
    reply_log_t log;
    djir_position_control_t pc;
    djir_platform_t plat;
    int seq;
    size_t i;

    memset(&plat, 0, sizeof(plat));
    CHECK(djir_client_init(&client, &plat, NULL, NULL) == DJIR_E_ARG); /* no send_frame/now_ms */

    /* a request goes out as the exact packet, in order, under the lock */
    memset(&pushes, 0, sizeof(pushes));
    setup(&f, &pushes);
    memset(&pc, 0, sizeof(pc));
    pc.yaw = 32;
    pc.roll = 48;
    pc.pitch = 64;
    pc.absolute = true;
    pc.time_for_action = 20;
    memset(&log, 0, sizeof(log));
    seq = djir_client_position_control(&client, &pc, 100, on_reply, &log);
    CHECK(seq >= 3 && seq <= 0xFFFD);
    CHECK(f.frames == 4 && f.sent_len == 26 && f.locks == 1 && f.unlocks == 1);
    {
        djir_packet_t p;
        CHECK(djir_packet_decode(f.sent, f.sent_len, DJIR_MAX_PACKET_LEN, &p) == DJIR_OK);
        CHECK(p.seq == seq && p.cmd_type == 0x03 && p.data[0] == 0x0E && p.data[1] == 0x00);
        CHECK(memcmp(p.data + 2, "\x20\x00\x30\x00\x40\x00\x01\x14", 8) == 0);
    }
    CHECK(djir_client_pending(&client) == 1);

    /* latest-layout reply with the wrong CmdID: not ours. Right one: callback once. */
    {
        static const uint8_t wrong[] = {0x0E, 0x01, 0x00};
        static const uint8_t right[] = {0x0E, 0x00, 0x00};
        gimbal_says(&client, (uint16_t)seq, 0x20, wrong, sizeof(wrong));
        CHECK(log.calls == 0 && client.stats.unmatched == 1);
        gimbal_says(&client, (uint16_t)seq, 0x20, right, sizeof(right));
        CHECK(log.calls == 1 && log.status == DJIR_OK && log.seq == seq && log.rc == 0 && !log.legacy);
        CHECK(log.body_len == 1);
        gimbal_says(&client, (uint16_t)seq, 0x20, right, sizeof(right)); /* duplicate */
        CHECK(log.calls == 1 && client.stats.unmatched == 2);
        CHECK(client.rx.foreign_frames > 0);
        CHECK(djir_client_pending(&client) == 0);
    }

    /* legacy reply (body only), matched by SEQ; angles unpack from the body */
    memset(&log, 0, sizeof(log));
    seq = djir_client_get_angles(&client, DJIR_ANGLE_QUERY_ATTITUDE, 100, on_reply, &log);
    CHECK(seq > 0);
    {
        static const uint8_t body[] = {0x00, 0x01, 0x10, 0x00, 0xF6, 0xFF, 0x2C, 0x01};
        djir_angles_reply_t a;
        gimbal_says(&client, (uint16_t)seq, 0x20, body, sizeof(body));
        CHECK(log.calls == 1 && log.legacy && log.body_len == 8);
        CHECK(djir_angles_reply_unpack(log.body, log.body_len, &a) == DJIR_OK);
        CHECK(a.yaw == 16 && a.roll == -10 && a.pitch == 300);
    }

    /* timeout against the caller's clock, across the 32-bit wrap; late reply unmatched */
    f.now = 0xFFFFFFF0u;
    memset(&log, 0, sizeof(log));
    seq = djir_client_get_angles(&client, DJIR_ANGLE_QUERY_JOINT, 0x20, on_reply, &log);
    f.now = 0x0000000Fu; /* 31 ms later */
    djir_client_poll(&client);
    CHECK(log.calls == 0);
    f.now = 0x00000010u; /* 32 ms: deadline */
    djir_client_poll(&client);
    CHECK(log.calls == 1 && log.status == DJIR_E_TIMEOUT && client.stats.timeouts == 1);
    djir_client_poll(&client);
    CHECK(log.calls == 1);
    {
        static const uint8_t late[] = {0x0E, 0x02, 0x00, 0x02, 0, 0, 0, 0, 0, 0};
        unsigned before = client.stats.unmatched;
        gimbal_says(&client, (uint16_t)seq, 0x20, late, sizeof(late));
        CHECK(log.calls == 1 && client.stats.unmatched == before + 1);
    }

    /* the table fills up: DJIR_E_FULL and nothing sent */
    memset(&log, 0, sizeof(log));
    for (i = 0; i < DJIR_CLIENT_PENDING; i++) {
        CHECK(djir_client_get_angles(&client, 1, 1000, on_reply, &log) >= 0);
    }
    {
        size_t before = f.sent_len;
        CHECK(djir_client_get_angles(&client, 1, 1000, on_reply, &log) == DJIR_E_FULL);
        CHECK(f.sent_len == before);
    }
    /* SEQs of pending requests are all distinct */
    for (i = 0; i < DJIR_CLIENT_PENDING; i++) {
        size_t j;
        for (j = i + 1; j < DJIR_CLIENT_PENDING; j++) {
            CHECK(client.pending[i].seq != client.pending[j].seq);
        }
    }
    djir_client_cancel_all(&client);
    CHECK(log.calls == DJIR_CLIENT_PENDING && log.status == DJIR_E_CANCELLED && djir_client_pending(&client) == 0);

    /* single-sender rule: a send from inside send_frame is refused, frames not interleaved */
    setup(&f, &pushes);
    f.try_reentry = 1;
    memset(&log, 0, sizeof(log));
    seq = djir_client_position_control(&client, &pc, 100, on_reply, &log);
    CHECK(seq >= 0 && f.reentrant_rc == DJIR_E_BUSY && f.sent_len == 26);

    /* a platform failure: DJIR_E_SEND, no pending slot kept */
    setup(&f, &pushes);
    f.fail_at = 1;
    CHECK(djir_client_position_control(&client, &pc, 100, on_reply, &log) == DJIR_E_SEND);
    CHECK(djir_client_pending(&client) == 0 && client.stats.send_errors == 1);
    f.fail_at = -1;

    /* argument errors */
    CHECK(djir_client_send(&client, 0x0E, 0x00, NULL, 1, 0x03, 10, on_reply, &log) == DJIR_E_ARG);
    CHECK(djir_client_send(&client, 0x0E, 0x00, NULL, 0, 0x03, 10, NULL, NULL) == DJIR_E_ARG);
    CHECK(djir_client_send(&client, 0x0E, 0x00, NULL, 0, 0x20, 10, on_reply, &log) == DJIR_E_ARG);
    pc.yaw = 2000;
    CHECK(djir_client_position_control(&client, &pc, 100, on_reply, &log) == DJIR_E_RANGE);
    pc.yaw = 0;

    /* fire and forget: no slot */
    {
        uint8_t js[DJIR_JOYSTICK_CONTROL_LEN];
        djir_joystick_control_t j = {100, 0, -100};
        int n = djir_joystick_control_pack(&j, js, sizeof(js), NULL);
        CHECK(djir_client_send(&client, 0x0E, 0x0A, js, (size_t)n, DJIR_CMD_TYPE_NO_REPLY, 0, NULL, NULL) >= 0);
        CHECK(djir_client_pending(&client) == 0);
    }

    /* pushes from the gimbal reach on_push */
    {
        uint8_t push[24] = {0x0E, 0x08};
        memset(&pushes, 0, sizeof(pushes));
        gimbal_says(&client, 0x1234, 0x00, push, sizeof(push));
        CHECK(pushes.calls == 1 && pushes.cmd_id == 0x08 && pushes.len == 22);
    }

    /* bus garbage never reaches a callback and is counted by the reassembler */
    {
        static const uint8_t junk[8] = {0xAA, 0x11, 0x00, 0x20, 1, 2, 3, 4};
        for (i = 0; i < 100; i++) {
            djir_client_on_frame(&client, DJIR_CAN_ID_GIMBAL_TX, 0, junk, sizeof(junk));
        }
        CHECK(client.rx.stream.stats.bad_crc16 > 0 && pushes.calls == 1);
    }

    printf("sizeof(djir_client_t) = %u bytes on this host (DJIR_CLIENT_PENDING=%d, max packet %d)\n",
           (unsigned)sizeof(djir_client_t), DJIR_CLIENT_PENDING, DJIR_CLIENT_MAX_PACKET_LEN);
    return t_finish("test_client");
}

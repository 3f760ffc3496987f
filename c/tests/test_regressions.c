/*
 * test_regressions.c: one test per fixed C bug, each failing before its fix (the commit or
 * issue is named). Add new ones at the end; run by ctest, so also under the sanitizers.
 *
 *  1. unit conversions rounded exact halves to even (0.25 deg -> 2 tenths), the Python
 *     package away from zero (3): the languages disagreed;
 *  2. the DJIR_CRC_FAST build carried crc32_table, a 1 KiB copy of crc32_slice[0];
 *  3. every client session started at SEQ 0x0003, so a late reply to the previous session
 *     (a reset, a reboot, another program) matched the next one's request (issue 9);
 *  4. the client repeated the CAN receive layer's accept check instead of using it
 *     (djir_can_rx_t), and accepted CAN IDs above 0x7FF that no frame can carry (issue 14);
 *  5. the joystick/dial full scale was a bare 15000/2048 in several places (issue 14);
 *  6. reassembler fast paths (issue 14): a candidate that passed its header check and got
 *     its last bytes in chunks shorter than a CAN frame, and frames that end one packet
 *     and start the next.
 */

/* --- 2, first: djir_crc.c compiled here in its fast configuration, renamed, to see its
 *     static tables. A definition of crc32_table would collide with the one below (the
 *     test then fails to compile, which is the failure). */
#define DJIR_CRC_FAST 1
#define DJIR_CRC_SMALL_TABLES 0
#define djir_crc16_update reg_crc16_update
#define djir_crc32_update reg_crc32_update
#define djir_crc16 reg_crc16
#define djir_crc32 reg_crc32
#define djir_crc16_header reg_crc16_header
#define crc32_table crc32_table_must_not_exist_in_the_fast_build
#include "../src/djir_crc.c"
#undef crc32_table
#undef djir_crc16_update
#undef djir_crc32_update
#undef djir_crc16
#undef djir_crc32
#undef djir_crc16_header
static const char crc32_table_must_not_exist_in_the_fast_build = 1;

#include "djir.h"
#include "test_util.h"

/* The library's own CRC entry points (djir_crc.h was included above under other names). */
uint32_t djir_crc32(const uint8_t *data, size_t len);
uint16_t djir_crc16(const uint8_t *data, size_t len);

/* Bit by bit, from the polynomial: the reference the tables must reproduce. */
static uint32_t bitwise_crc32_byte(uint32_t crc)
{
    int k;
    for (k = 0; k < 8; k++) {
        crc = (crc & 1u) != 0u ? (crc >> 1) ^ 0xEDB88320u : crc >> 1;
    }
    return crc;
}

static void test_fast_crc_has_one_byte_table(void)
{
    static const uint8_t sample[] = "\xAA\x1A\x00\x03\x00\x00\x00\x00\x22\x11 the fast build's tables";
    uint32_t i;
    int same = 1;
    for (i = 0; i < 256; i++) {
        same = same && crc32_slice[0][i] == bitwise_crc32_byte(i);
    }
    CHECK(same); /* slice 0 is the byte table the copy duplicated */
    CHECK(sizeof(crc32_slice) == 4u * 256u * sizeof(uint32_t));
    /* const tables of the fast build: 2 x 512 B (CRC16) + 4 KiB (CRC32), no 1 KiB copy */
    CHECK(sizeof(crc16_table) + sizeof(crc16_slice1) + sizeof(crc32_slice) == 5120u);
    CHECK(crc32_table_must_not_exist_in_the_fast_build == 1);
    CHECK(reg_crc32(sample, sizeof(sample) - 1u) == djir_crc32(sample, sizeof(sample) - 1u));
    CHECK(reg_crc16_header(sample) == djir_crc16(sample, 10));
}

/* --- 1 ------------------------------------------------------------------------------- */
static void test_halves_round_away_from_zero(void)
{
    int16_t t16 = 0;
    uint8_t t8 = 0;
    int32_t t32 = 0;
    /* exact binary halves: ties-to-even gives 2, 12, 2, 0 */
    CHECK(djir_deg_to_tenths(0.25, &t16) == DJIR_OK && t16 == 3);
    CHECK(djir_deg_to_tenths(-0.25, &t16) == DJIR_OK && t16 == -3);
    CHECK(djir_deg_to_tenths(1.25, &t16) == DJIR_OK && t16 == 13);
    CHECK(djir_dps_to_tenths(0.25, &t16) == DJIR_OK && t16 == 3);
    CHECK(djir_seconds_to_tenths(0.25, &t8) == DJIR_OK && t8 == 3);
    CHECK(djir_to_tenths(0.05, -10, 10, &t32) == DJIR_OK && t32 == 1);
    /* not halves: nearest, either side */
    CHECK(djir_deg_to_tenths(0.24, &t16) == DJIR_OK && t16 == 2);
    CHECK(djir_deg_to_tenths(-0.26, &t16) == DJIR_OK && t16 == -3);
}

/* --- a fake bus for the client tests: frames the host sends, a settable clock -------- */
typedef struct {
    uint32_t now;
    uint8_t sent[512];
    size_t sent_len;
} bus_t;

static int bus_send(void *ctx, uint32_t id, const uint8_t *data, uint8_t len)
{
    bus_t *b = (bus_t *)ctx;
    if (id != DJIR_CAN_ID_HOST_TX || b->sent_len + len > sizeof(b->sent)) {
        return -1;
    }
    memcpy(b->sent + b->sent_len, data, len);
    b->sent_len += len;
    return 0;
}

static uint32_t bus_now(void *ctx)
{
    return ((bus_t *)ctx)->now;
}

typedef struct {
    int calls;
    int status;
    uint16_t seq;
    int16_t yaw;
} got_t;

static void on_reply(void *user, const djir_reply_t *r)
{
    got_t *g = (got_t *)user;
    djir_angles_reply_t a;
    g->calls++;
    g->status = r->status;
    g->seq = r->seq;
    if (r->status == DJIR_OK && djir_angles_reply_unpack(r->body, r->body_len, &a) == DJIR_OK) {
        g->yaw = a.yaw;
    }
}

static djir_platform_t platform_for(bus_t *b, uint16_t first_seq)
{
    djir_platform_t p;
    memset(&p, 0, sizeof(p));
    p.send_frame = bus_send;
    p.now_ms = bus_now;
    p.ctx = b;
    p.first_seq = first_seq;
    return p;
}

/* The gimbal's 0E/02 reply (latest layout) with this SEQ and yaw, as CAN frames. */
static void deliver_angles_reply(djir_client_t *c, uint16_t seq, int16_t yaw)
{
    djir_angles_reply_t a = {DJIR_RETURN_SUCCESS, DJIR_ANGLE_TYPE_ATTITUDE, 0, 0, 0};
    uint8_t data[2 + DJIR_ANGLES_REPLY_LEN] = {DJIR_CMD_SET_GIMBAL, DJIR_CMD_GET_ANGLES};
    uint8_t packet[64];
    djir_packet_t p;
    int n;
    size_t i;
    a.yaw = yaw;
    CHECK(djir_angles_reply_pack(&a, data + 2, sizeof(data) - 2, NULL) == (int)DJIR_ANGLES_REPLY_LEN);
    memset(&p, 0, sizeof(p));
    p.data = data;
    p.data_len = sizeof(data);
    p.seq = seq;
    p.cmd_type = DJIR_CMD_TYPE_REPLY;
    n = djir_packet_encode(&p, packet, sizeof(packet));
    CHECK(n > 0);
    for (i = 0; i < DJIR_CAN_FRAME_COUNT(n); i++) {
        const uint8_t *f = NULL;
        uint8_t len = djir_can_frame(packet, (size_t)n, i, &f);
        djir_client_on_frame(c, DJIR_CAN_ID_GIMBAL_TX, 0, f, len);
    }
}

/* --- 3 ------------------------------------------------------------------------------- */
static void test_first_seq_is_the_callers_and_clamped(void)
{
    static const struct {
        uint16_t given, first, second;
    } cases[] = {
        {0x0000u, 0x0003u, 0x0004u}, /* 0: the old start, so existing code behaves the same */
        {0x0002u, 0x0003u, 0x0004u}, {0x0003u, 0x0003u, 0x0004u},
        {0x1234u, 0x1234u, 0x1235u}, {0xFFFDu, 0xFFFDu, 0x0003u}, /* wraps from the top of the range to its bottom */
        {0xFFFEu, 0xFFFDu, 0x0003u}, {0xFFFFu, 0xFFFDu, 0x0003u},
    };
    size_t i;
    for (i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
        bus_t bus;
        static djir_client_t c;
        djir_platform_t p;
        memset(&bus, 0, sizeof(bus));
        p = platform_for(&bus, cases[i].given);
        CHECK(djir_client_init(&c, &p, NULL, NULL) == DJIR_OK);
        CHECK_MSG(djir_client_send(&c, 0x0E, 0x0A, (const uint8_t *)"\x02\x00\x00", 3, DJIR_CMD_TYPE_NO_REPLY, 0, NULL,
                                   NULL) == (int)cases[i].first,
                  "first_seq 0x%04X", (unsigned)cases[i].given);
        /* the SEQ is on the wire too (bytes 8..9 of the packet) */
        CHECK(bus.sent[8] == (uint8_t)(cases[i].first & 0xFFu) && bus.sent[9] == (uint8_t)(cases[i].first >> 8));
        CHECK(djir_client_send(&c, 0x0E, 0x0A, (const uint8_t *)"\x02\x00\x00", 3, DJIR_CMD_TYPE_NO_REPLY, 0, NULL,
                               NULL) == (int)cases[i].second);
    }
}

static void test_a_late_reply_does_not_reach_the_next_session(void)
{
    bus_t bus;
    static djir_client_t a, b;
    djir_platform_t p;
    got_t ga, gb;
    int seq_a, seq_b;
    memset(&bus, 0, sizeof(bus));
    memset(&ga, 0, sizeof(ga));
    memset(&gb, 0, sizeof(gb));

    /* session A asks, the gimbal is slow, A times out and ends */
    p = platform_for(&bus, 0x5A17u);
    CHECK(djir_client_init(&a, &p, NULL, NULL) == DJIR_OK);
    seq_a = djir_client_get_angles(&a, DJIR_ANGLE_QUERY_ATTITUDE, 100, on_reply, &ga);
    CHECK(seq_a == 0x5A17);
    bus.now += 100;
    djir_client_poll(&a);
    CHECK(ga.calls == 1 && ga.status == DJIR_E_TIMEOUT);

    /* session B on the same bus, seeded differently (as each session should be) */
    p = platform_for(&bus, 0xC0DEu);
    CHECK(djir_client_init(&b, &p, NULL, NULL) == DJIR_OK);
    seq_b = djir_client_get_angles(&b, DJIR_ANGLE_QUERY_ATTITUDE, 100, on_reply, &gb);
    CHECK(seq_b == 0xC0DE);

    /* A's reply arrives late: B must not take it for its own */
    deliver_angles_reply(&b, (uint16_t)seq_a, 111);
    CHECK(gb.calls == 0);
    CHECK(b.stats.unmatched == 1 && b.stats.replies == 0);
    CHECK(djir_client_pending(&b) == 1);

    /* B's own reply is delivered */
    deliver_angles_reply(&b, (uint16_t)seq_b, 222);
    CHECK(gb.calls == 1 && gb.status == DJIR_OK && gb.seq == 0xC0DE && gb.yaw == 222);

    /* what happened before first_seq (every session at 0x0003): the late reply matched */
    memset(&gb, 0, sizeof(gb));
    p = platform_for(&bus, 0);
    CHECK(djir_client_init(&a, &p, NULL, NULL) == DJIR_OK);
    CHECK(djir_client_init(&b, &p, NULL, NULL) == DJIR_OK);
    seq_a = djir_client_get_angles(&a, DJIR_ANGLE_QUERY_ATTITUDE, 100, on_reply, &ga);
    seq_b = djir_client_get_angles(&b, DJIR_ANGLE_QUERY_ATTITUDE, 100, on_reply, &gb);
    CHECK(seq_a == seq_b);
    deliver_angles_reply(&b, (uint16_t)seq_a, 111);
    CHECK(gb.calls == 1 && gb.yaw == 111); /* the wrong reply: why first_seq must differ */
}

/* --- 4 ------------------------------------------------------------------------------- */
static void test_client_receives_through_the_can_layer(void)
{
    bus_t bus;
    static djir_client_t c;
    djir_platform_t p;
    got_t g;
    uint8_t junk[9] = {0xAA, 0x1A, 0x00, 0x03, 0, 0, 0, 0, 0};
    int seq;
    memset(&bus, 0, sizeof(bus));
    memset(&g, 0, sizeof(g));
    p = platform_for(&bus, 0);
    p.rx_id = 0x800u; /* no 11-bit frame has it */
    CHECK(djir_client_init(&c, &p, NULL, NULL) == DJIR_E_RANGE);
    p.rx_id = 0;
    p.tx_id = 0x800u;
    CHECK(djir_client_init(&c, &p, NULL, NULL) == DJIR_E_RANGE);
    p.tx_id = 0;
    CHECK(djir_client_init(&c, &p, NULL, NULL) == DJIR_OK);
    CHECK(c.rx.rx_id == DJIR_CAN_ID_GIMBAL_TX);
    CHECK(djir_can_rx_accepts(&c.rx, DJIR_CAN_ID_GIMBAL_TX, 0));

    seq = djir_client_get_angles(&c, DJIR_ANGLE_QUERY_ATTITUDE, 100, on_reply, &g);
    CHECK(seq > 0);
    /* not ours: each counted once in rx.foreign_frames, nothing reaches the reassembler */
    djir_client_on_frame(&c, 0x426u, 0, junk, 8);                                     /* other ID */
    djir_client_on_frame(&c, DJIR_CAN_ID_GIMBAL_TX, DJIR_CAN_FLAG_EXTENDED, junk, 8); /* 29-bit */
    djir_client_on_frame(&c, DJIR_CAN_ID_GIMBAL_TX, DJIR_CAN_FLAG_REMOTE, junk, 0);   /* RTR */
    djir_client_on_frame(&c, DJIR_CAN_ID_GIMBAL_TX, DJIR_CAN_FLAG_ERROR, junk, 8);    /* error */
    djir_client_on_frame(&c, DJIR_CAN_ID_GIMBAL_TX, 0, junk, 9);                      /* DLC 9 */
    djir_client_on_frame(&c, DJIR_CAN_ID_GIMBAL_TX, 0, NULL, 5);                      /* no data */
    CHECK(c.rx.foreign_frames == 6);
    CHECK(djir_stream_buffered(&c.rx.stream) == 0 && c.rx.stream.stats.skipped_bytes == 0);
    deliver_angles_reply(&c, (uint16_t)seq, 7);
    CHECK(g.calls == 1 && g.status == DJIR_OK && g.yaw == 7);
    CHECK(c.rx.stream.stats.packets == 1 && c.rx.foreign_frames == 6);
}

/* --- 5 ------------------------------------------------------------------------------- */
static void test_external_control_full_scale(void)
{
    djir_joystick_control_t j;
    djir_dial_control_t d;
    uint8_t out[8];
    const char *bad = NULL;
    j.pitch_speed = -DJIR_JOYSTICK_FULL_SCALE;
    j.roll_speed = 0;
    j.yaw_speed = DJIR_JOYSTICK_FULL_SCALE;
    CHECK(djir_joystick_control_pack(&j, out, sizeof(out), &bad) == (int)DJIR_JOYSTICK_CONTROL_LEN);
    j.yaw_speed = DJIR_JOYSTICK_FULL_SCALE + 1;
    CHECK(djir_joystick_control_pack(&j, out, sizeof(out), &bad) == DJIR_E_RANGE && strcmp(bad, "yaw_speed") == 0);
    d.dial_speed = -DJIR_DIAL_FULL_SCALE;
    CHECK(djir_dial_control_pack(&d, out, sizeof(out), &bad) == (int)DJIR_DIAL_CONTROL_LEN);
    d.dial_speed = DJIR_DIAL_FULL_SCALE + 1;
    CHECK(djir_dial_control_pack(&d, out, sizeof(out), &bad) == DJIR_E_RANGE && strcmp(bad, "dial_speed") == 0);
}

/* --- 6 ------------------------------------------------------------------------------- */
static int encode_test_packet(uint16_t seq, size_t data_len, uint8_t *out, size_t cap)
{
    uint8_t data[64];
    djir_packet_t p;
    size_t i;
    for (i = 0; i < data_len; i++) {
        data[i] = (uint8_t)(0x30u + i);
    }
    memset(&p, 0, sizeof(p));
    p.data = data;
    p.data_len = (uint16_t)data_len;
    p.seq = seq;
    return djir_packet_encode(&p, out, cap);
}

/* Feed data[0..len) in one call and drain: the number of packets (and their SEQs). */
static int feed_all(djir_stream_t *s, const uint8_t *data, size_t len, uint16_t *seqs, int max)
{
    djir_stream_event_t ev;
    int packets = 0;
    for (;;) {
        size_t n = djir_stream_feed(s, data, len, &ev);
        CHECK(n <= len);
        data += n;
        len -= n;
        if (ev.kind == DJIR_EV_NONE) {
            CHECK(len == 0);
            return packets;
        }
        CHECK(ev.kind == DJIR_EV_PACKET);
        if (ev.kind == DJIR_EV_PACKET && packets < max) {
            seqs[packets] = ev.packet.seq;
        }
        packets++;
    }
}

static void test_reassembler_fast_paths(void)
{
    static uint8_t buf[DJIR_MAX_PACKET_LEN];
    uint8_t two[128];
    djir_stream_t s;
    uint16_t seqs[4];
    int n1, n2;
    size_t off, k;

    /* a 40-byte packet: first frame, header frame, then the rest 3 bytes at a time */
    n1 = encode_test_packet(0x0101u, 24, two, sizeof(two));
    CHECK(n1 == 40);
    djir_stream_init(&s, buf, DJIR_MAX_PACKET_LEN);
    CHECK(feed_all(&s, two, 8, seqs, 4) == 0);
    CHECK(feed_all(&s, two + 8, 8, seqs, 4) == 0); /* header checked: waits for 40 */
    for (off = 16; off + 3 < (size_t)n1; off += 3) {
        CHECK_MSG(feed_all(&s, two + off, 3, seqs, 4) == 0, "emitted early at %u bytes", (unsigned)(off + 3));
    }
    CHECK(feed_all(&s, two + off, (size_t)n1 - off, seqs, 4) == 1 && seqs[0] == 0x0101u);
    CHECK(s.stats.packets == 1 && s.stats.bad_crc32 == 0 && djir_stream_buffered(&s) == 0);

    /* two packets back to back, cut into 8-byte frames regardless of where they meet */
    n1 = encode_test_packet(0x0202u, 11, two, sizeof(two));
    n2 = encode_test_packet(0x0303u, 9, two + n1, sizeof(two) - (size_t)n1);
    CHECK(n1 == 27 && n2 == 25);
    for (k = 1; k <= 8; k++) {
        int got = 0;
        djir_stream_init(&s, buf, DJIR_MAX_PACKET_LEN);
        for (off = 0; off < (size_t)(n1 + n2); off += k) {
            size_t len = (size_t)(n1 + n2) - off < k ? (size_t)(n1 + n2) - off : k;
            int n = feed_all(&s, two + off, len, seqs + got, 4 - got);
            got += n;
        }
        CHECK_MSG(got == 2 && seqs[0] == 0x0202u && seqs[1] == 0x0303u, "%u-byte chunks: %d packets", (unsigned)k, got);
        CHECK(s.stats.skipped_bytes == 0 && djir_stream_buffered(&s) == 0);
    }
}

int main(void)
{
    test_halves_round_away_from_zero();
    test_fast_crc_has_one_byte_table();
    test_first_seq_is_the_callers_and_clamped();
    test_a_late_reply_does_not_reach_the_next_session();
    test_client_receives_through_the_can_layer();
    test_external_control_full_scale();
    test_reassembler_fast_paths();
    return t_finish("test_regressions");
}

/*
 * fuzz_client: the gimbal client driven by arbitrary operations (SECURITY.md C1-C4):
 * requests, received frames (arbitrary bytes on 0x222 and other IDs), clock steps, polls.
 */
#include <string.h>

#include "djir.h"
#include "fuzz_invariant.h"

typedef struct {
    uint32_t now;
    uint8_t tx[256];
    size_t tx_len;
    int fail;
} fake_t;

static unsigned callbacks;

static int fake_send(void *ctx, uint32_t id, const uint8_t *data, uint8_t len)
{
    fake_t *f = (fake_t *)ctx;
    INVARIANT(id == DJIR_CAN_ID_HOST_TX && len >= 1 && len <= 8);
    if (f->fail) {
        return -1;
    }
    INVARIANT(f->tx_len + len <= sizeof(f->tx));
    memcpy(f->tx + f->tx_len, data, len);
    f->tx_len += len;
    return 0;
}

static uint32_t fake_now(void *ctx)
{
    return ((fake_t *)ctx)->now;
}

static void on_reply(void *user, const djir_reply_t *r)
{
    (void)user;
    INVARIANT(r->status == DJIR_OK || r->status == DJIR_E_TIMEOUT || r->status == DJIR_E_CANCELLED);
    INVARIANT((r->status == DJIR_OK) == (r->body != NULL));
    callbacks++;
}

static void on_push(void *user, uint8_t cmd_set, uint8_t cmd_id, const uint8_t *payload, size_t len)
{
    (void)user;
    (void)cmd_set;
    (void)cmd_id;
    INVARIANT(len == 0 || payload != NULL);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static djir_client_t c;
    fake_t f;
    djir_platform_t plat;
    unsigned sent_ok = 0;
    size_t i = 0;
    memset(&f, 0, sizeof(f));
    memset(&plat, 0, sizeof(plat));
    plat.send_frame = fake_send;
    plat.now_ms = fake_now;
    plat.ctx = &f;
    callbacks = 0;
    djir_client_init(&c, &plat, on_push, NULL);
    while (i < size) {
        uint8_t op = data[i++];
        switch (op % 5u) {
        case 0: { /* request: payload from the input */
            size_t n = i < size ? data[i++] % 12u : 0u;
            int rc;
            if (n > size - i) {
                n = size - i;
            }
            f.tx_len = 0;
            f.fail = (op & 0x80u) != 0u;
            rc = djir_client_send(&c, 0x0E, (uint8_t)(op >> 3), data + i, n, DJIR_CMD_TYPE_REPLY_REQUIRED,
                                  (uint32_t)(op * 3u), on_reply, NULL);
            i += n;
            if (rc >= 0) {
                djir_packet_t p;
                sent_ok++;
                /* C3: one send puts exactly one whole, valid packet on the bus */
                INVARIANT(djir_packet_decode(f.tx, f.tx_len, DJIR_MAX_PACKET_LEN, &p) == DJIR_OK);
                INVARIANT(p.seq == (uint16_t)rc && p.seq >= 3 && p.seq <= 0xFFFD);
            } else {
                INVARIANT(rc == DJIR_E_FULL || rc == DJIR_E_SEND);
            }
            break;
        }
        case 1:
        case 2: { /* a frame from the bus */
            size_t n = i < size ? data[i++] % 9u : 0u;
            uint32_t id = (op & 0x40u) ? 0x426u : DJIR_CAN_ID_GIMBAL_TX;
            if (n > size - i) {
                n = size - i;
            }
            djir_client_on_frame(&c, id, (op & 0x20u) ? DJIR_CAN_FLAG_EXTENDED : 0u, data + i, n);
            i += n;
            break;
        }
        case 3:
            f.now += (uint32_t)op * 7u;
            djir_client_poll(&c);
            break;
        default: { /* a reply for a pending request, well framed */
            size_t k = op % DJIR_CLIENT_PENDING;
            if (c.pending[k].used) {
                uint8_t pkt[64];
                uint8_t body[3];
                djir_packet_t p;
                int n;
                size_t fi;
                memset(&p, 0, sizeof(p));
                body[0] = c.pending[k].cmd_set;
                body[1] = c.pending[k].cmd_id;
                body[2] = 0;
                p.data = (op & 0x10u) ? body + 2 : body;
                p.data_len = (op & 0x10u) ? 1 : 3;
                p.seq = c.pending[k].seq;
                p.cmd_type = 0x20;
                n = djir_packet_encode(&p, pkt, sizeof(pkt));
                for (fi = 0; fi < DJIR_CAN_FRAME_COUNT(n); fi++) {
                    const uint8_t *fr = NULL;
                    uint8_t fl = djir_can_frame(pkt, (size_t)n, fi, &fr);
                    djir_client_on_frame(&c, DJIR_CAN_ID_GIMBAL_TX, 0, fr, fl);
                }
            }
            break;
        }
        }
        /* C1: bounded state */
        INVARIANT(djir_client_pending(&c) <= DJIR_CLIENT_PENDING);
        INVARIANT(c.rx.stream.head <= c.rx.stream.tail && c.rx.stream.tail <= c.rx.stream.max_len);
        /* C2: every accepted request is answered exactly once (so far: at most once) */
        INVARIANT(callbacks + djir_client_pending(&c) == sent_ok);
    }
    djir_client_cancel_all(&c);
    INVARIANT(callbacks == sent_ok && djir_client_pending(&c) == 0);
    return 0;
}

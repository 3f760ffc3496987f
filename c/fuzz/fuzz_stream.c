/*
 * fuzz_stream: the reassembler on arbitrary bytes (SECURITY.md invariants S1-S5).
 * Byte 0 picks max_len, byte 1 seeds the chunking; the rest is the stream. The same stream
 * goes through a second reassembler in one call; both must report the same events.
 */
#include <string.h>

#include "djir.h"
#include "fuzz_invariant.h"

typedef struct {
    int kinds[4096];
    uint32_t sums[4096];
    size_t n;
    uint64_t packet_bytes;
} log_t;

static log_t la, lb;

static void check_event(djir_stream_t *s, const djir_stream_event_t *ev, log_t *l, const uint8_t *in, size_t in_len)
{
    if (ev->kind == DJIR_EV_PACKET) {
        const uint8_t *d = ev->packet.data;
        size_t total = (size_t)ev->packet.data_len + 16u;
        uint8_t re[DJIR_MAX_PACKET_LEN];
        djir_packet_t q;
        int n;
        /* S3: the packet lies inside the reassembler's buffer or the caller's input */
        INVARIANT((d - 12 >= s->buf && d + ev->packet.data_len + 4 <= s->buf + s->max_len) ||
                  (d - 12 >= in && d + ev->packet.data_len + 4 <= in + in_len));
        INVARIANT(total >= DJIR_MIN_PACKET_LEN && total <= s->max_len);
        /* S4: both CRCs verify on the bytes as they arrived */
        INVARIANT(djir_packet_decode(d - 12, total, s->max_len, &q) == DJIR_OK);
        n = djir_packet_encode(&ev->packet, re, sizeof(re));
        INVARIANT(n == (int)total && memcmp(re, d - 12, total) == 0);
        l->packet_bytes += total;
    }
    if (l->n < 4096) {
        l->kinds[l->n] = (int)ev->kind;
        l->sums[l->n] = ev->kind == DJIR_EV_PACKET ? djir_crc32(ev->packet.data, ev->packet.data_len) : ev->nbytes;
        l->n++;
    }
}

static void finish(djir_stream_t *s, log_t *l, size_t fed)
{
    djir_stream_event_t ev;
    int guard = 0;
    while (djir_stream_flush(s, &ev)) {
        check_event(s, &ev, l, NULL, 0);
        INVARIANT(++guard < 100000); /* S5: flush terminates */
    }
    INVARIANT(djir_stream_buffered(s) == 0);
    /* S2: conservation, every byte accounted for */
    INVARIANT((uint64_t)s->stats.skipped_bytes + l->packet_bytes + s->stats.bad_length + s->stats.bad_crc16 +
                  s->stats.bad_crc32 + s->stats.truncated ==
              fed);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static uint8_t buf_a[DJIR_MAX_PACKET_LEN];
    static uint8_t buf_b[DJIR_MAX_PACKET_LEN];
    djir_stream_t a;
    djir_stream_t b;
    djir_stream_event_t ev;
    uint16_t max_len;
    uint32_t seed;
    size_t off = 0;
    if (size < 2) {
        return 0;
    }
    max_len = (uint16_t)(DJIR_MIN_PACKET_LEN + (data[0] * 4u) % (DJIR_MAX_PACKET_LEN - DJIR_MIN_PACKET_LEN + 1u));
    seed = data[1] | 1u;
    data += 2;
    size -= 2;
    memset(&la, 0, sizeof(la));
    memset(&lb, 0, sizeof(lb));
    djir_stream_init(&a, buf_a, max_len);
    djir_stream_init(&b, buf_b, max_len);
    while (off < size) {
        size_t chunk;
        const uint8_t *p = data + off;
        size_t left;
        seed = seed * 1103515245u + 12345u;
        chunk = 1 + (seed >> 16) % 20u;
        if (chunk > size - off) {
            chunk = size - off;
        }
        left = chunk;
        for (;;) {
            size_t used = djir_stream_feed(&a, p, left, &ev);
            INVARIANT(used <= left);
            /* S1: bounded state */
            INVARIANT(a.head <= a.tail && a.tail <= a.max_len);
            p += used;
            left -= used;
            if (ev.kind == DJIR_EV_NONE) {
                INVARIANT(left == 0);
                break;
            }
            check_event(&a, &ev, &la, data + off, chunk);
        }
        off += chunk;
    }
    finish(&a, &la, size);
    {
        const uint8_t *p = data;
        size_t left = size;
        for (;;) {
            size_t used = djir_stream_feed(&b, p, left, &ev);
            p += used;
            left -= used;
            if (ev.kind == DJIR_EV_NONE) {
                break;
            }
            check_event(&b, &ev, &lb, data, size);
        }
        finish(&b, &lb, size);
    }
    /* chunking does not change the events */
    INVARIANT(la.n == lb.n && memcmp(la.kinds, lb.kinds, la.n * sizeof(int)) == 0 &&
              memcmp(la.sums, lb.sums, la.n * sizeof(uint32_t)) == 0);
    INVARIANT(memcmp(&a.stats, &b.stats, sizeof(a.stats)) == 0);
    return 0;
}

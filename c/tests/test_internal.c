/*
 * test_internal.c: tier 2, white-box. Properties of the reassembler on a seeded random
 * corpus (valid packets, corruptions, garbage, random splits), checked against its state:
 *  - head <= tail <= max_len after every call (bounded state);
 *  - every emitted packet passes djir_packet_decode (both CRCs verified);
 *  - the event sequence does not depend on the chunking;
 *  - conservation: every input byte is skipped, part of a packet, or a dropped SOF;
 *  - the reassembler without its fast paths (the -Os build) yields the same events;
 * and the small, the plain 256-entry and the fast (slicing) CRC tables compute the same CRCs.
 */
#include "djir.h"
#include "test_util.h"

uint16_t small_crc16_update(uint16_t crc, const uint8_t *data, size_t len);
uint32_t small_crc32_update(uint32_t crc, const uint8_t *data, size_t len);
uint16_t fast_crc16_update(uint16_t crc, const uint8_t *data, size_t len);
uint32_t fast_crc32_update(uint32_t crc, const uint8_t *data, size_t len);
uint16_t small_crc16_header(const uint8_t header[10]);
uint16_t fast_crc16_header(const uint8_t header[10]);
uint16_t plain_crc16_update(uint16_t crc, const uint8_t *data, size_t len);
uint32_t plain_crc32_update(uint32_t crc, const uint8_t *data, size_t len);
uint16_t plain_crc16_header(const uint8_t header[10]);
/* djir_stream.c built with DJIR_STREAM_FAST_PATHS=0 (the -Os configuration) */
int lean_stream_init(djir_stream_t *s, uint8_t *buf, uint16_t max_len);
size_t lean_stream_feed(djir_stream_t *s, const uint8_t *data, size_t len, djir_stream_event_t *ev);
int lean_stream_flush(djir_stream_t *s, djir_stream_event_t *ev);
size_t lean_stream_buffered(const djir_stream_t *s);

typedef struct {
    const char *name;
    int (*init)(djir_stream_t *s, uint8_t *buf, uint16_t max_len);
    size_t (*feed)(djir_stream_t *s, const uint8_t *data, size_t len, djir_stream_event_t *ev);
    int (*flush)(djir_stream_t *s, djir_stream_event_t *ev);
    size_t (*buffered)(const djir_stream_t *s);
} impl_t;

static const impl_t fast_impl = {"fast paths", djir_stream_init, djir_stream_feed, djir_stream_flush,
                                 djir_stream_buffered};
static const impl_t lean_impl = {"lean (-Os)", lean_stream_init, lean_stream_feed, lean_stream_flush,
                                 lean_stream_buffered};

static uint32_t rng_state = 12345u;

static uint32_t rnd(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 17;
    rng_state ^= rng_state << 5;
    return rng_state;
}

static uint8_t corpus[200000];
static size_t corpus_len;

static void build_corpus(void)
{
    while (corpus_len < sizeof(corpus) - 1100) {
        uint32_t r = rnd() % 10;
        if (r < 6) { /* a valid packet, maybe corrupted */
            uint8_t data[300];
            djir_packet_t p;
            size_t dl = 1 + rnd() % (r == 0 ? 299u : 30u);
            size_t i;
            int n;
            for (i = 0; i < dl; i++) {
                data[i] = (uint8_t)rnd();
            }
            memset(&p, 0, sizeof(p));
            p.data = data;
            p.data_len = (uint16_t)dl;
            p.seq = (uint16_t)rnd();
            p.cmd_type = (uint8_t)rnd();
            n = djir_packet_encode(&p, corpus + corpus_len, sizeof(corpus) - corpus_len);
            if (n > 0) {
                if (rnd() % 4 == 0) {
                    corpus[corpus_len + rnd() % (uint32_t)n] ^= (uint8_t)(1u << (rnd() % 8));
                }
                if (rnd() % 8 == 0) {
                    n = (int)(rnd() % (uint32_t)n); /* cut short */
                }
                corpus_len += (size_t)n;
            }
        } else if (r < 8) { /* garbage, SOF-rich */
            size_t k = rnd() % 40;
            while (k-- > 0) {
                corpus[corpus_len++] = (uint8_t)(rnd() % 3 == 0 ? 0xAA : rnd());
            }
        } else { /* an SOF with a plausible length but junk after */
            corpus[corpus_len++] = 0xAA;
            corpus[corpus_len++] = (uint8_t)(17 + rnd() % 200);
            corpus[corpus_len++] = 0x00;
        }
    }
}

typedef struct {
    char kinds[60000];
    uint32_t sums[60000];
    size_t n;
    uint64_t packet_bytes;
} events_t;

static events_t ev_a, ev_b;

static void record(events_t *e, const djir_stream_event_t *ev)
{
    if (e->n < sizeof(e->kinds)) {
        e->kinds[e->n] = (char)ev->kind;
        e->sums[e->n] = ev->kind == DJIR_EV_PACKET ? djir_crc32(ev->packet.data, ev->packet.data_len) : ev->nbytes;
        e->n++;
    }
    if (ev->kind == DJIR_EV_PACKET) {
        uint8_t re[DJIR_MAX_PACKET_LEN];
        djir_packet_t q;
        int n = djir_packet_encode(&ev->packet, re, sizeof(re));
        /* the emitted packet verifies: both CRCs recomputed from its bytes */
        CHECK(n > 0 && djir_packet_decode(re, (size_t)n, DJIR_MAX_PACKET_LEN, &q) == DJIR_OK);
        e->packet_bytes += (uint64_t)n;
    }
}

/* chunking: 0 whole, 1 8-byte frames, 2 random 1..64, 3 random CAN DLCs 1..8 */
static void run_impl(const impl_t *impl, events_t *e, uint16_t max_len, int chunking)
{
    static uint8_t buf[DJIR_MAX_PACKET_LEN];
    djir_stream_t s;
    djir_stream_event_t ev;
    size_t off = 0;
    uint64_t dropped;
    memset(e, 0, sizeof(*e));
    impl->init(&s, buf, max_len);
    while (off < corpus_len) {
        size_t c = chunking == 0 ? corpus_len : chunking == 1 ? 8 : chunking == 2 ? 1 + rnd() % 64 : 1 + rnd() % 8;
        const uint8_t *p = corpus + off;
        size_t left;
        if (c > corpus_len - off) {
            c = corpus_len - off;
        }
        left = c;
        for (;;) {
            size_t used = impl->feed(&s, p, left, &ev);
            CHECK(used <= left);
            CHECK(s.head <= s.tail && s.tail <= s.max_len);
            p += used;
            left -= used;
            if (ev.kind == DJIR_EV_NONE) {
                CHECK(left == 0);
                break;
            }
            record(e, &ev);
        }
        off += c;
    }
    while (impl->flush(&s, &ev)) {
        CHECK(s.head <= s.tail && s.tail <= s.max_len);
        record(e, &ev);
    }
    CHECK(impl->buffered(&s) == 0);
    dropped = (uint64_t)s.stats.bad_length + s.stats.bad_crc16 + s.stats.bad_crc32 + s.stats.truncated;
    CHECK_MSG(s.stats.skipped_bytes + e->packet_bytes + dropped == corpus_len,
              "conservation: %lu skipped + %lu packet + %lu dropped != %lu", (unsigned long)s.stats.skipped_bytes,
              (unsigned long)e->packet_bytes, (unsigned long)dropped, (unsigned long)corpus_len);
    CHECK(s.stats.packets > 0);
}

static void run(events_t *e, uint16_t max_len, int chunking)
{
    run_impl(&fast_impl, e, max_len, chunking);
}

static void same(const events_t *a, const events_t *b, const char *what)
{
    CHECK_MSG(a->n == b->n && memcmp(a->kinds, b->kinds, a->n) == 0 &&
                  memcmp(a->sums, b->sums, a->n * sizeof(a->sums[0])) == 0,
              "%s: event sequences differ (%u vs %u events)", what, (unsigned)a->n, (unsigned)b->n);
}

int main(void)
{
    size_t i;
    build_corpus();
    run(&ev_a, DJIR_MAX_PACKET_LEN, 0);
    run(&ev_b, DJIR_MAX_PACKET_LEN, 1);
    same(&ev_a, &ev_b, "whole vs 8-byte frames");
    run(&ev_b, DJIR_MAX_PACKET_LEN, 2);
    same(&ev_a, &ev_b, "whole vs random chunks");
    run(&ev_b, DJIR_MAX_PACKET_LEN, 3);
    same(&ev_a, &ev_b, "whole vs random CAN DLCs");
    run_impl(&lean_impl, &ev_b, DJIR_MAX_PACKET_LEN, 1);
    same(&ev_a, &ev_b, "fast paths vs lean: 8-byte frames");
    run_impl(&lean_impl, &ev_b, DJIR_MAX_PACKET_LEN, 3);
    same(&ev_a, &ev_b, "fast paths vs lean: random CAN DLCs");
    run(&ev_a, 64, 0);
    run(&ev_b, 64, 2);
    same(&ev_a, &ev_b, "max_len 64: whole vs random chunks");
    run(&ev_b, 64, 1);
    same(&ev_a, &ev_b, "max_len 64: whole vs 8-byte frames");
    run_impl(&lean_impl, &ev_b, 64, 3);
    same(&ev_a, &ev_b, "max_len 64: fast whole vs lean random CAN DLCs");

    /* small tables == full tables */
    for (i = 0; i < 2000; i++) {
        size_t off = rnd() % (corpus_len - 600);
        size_t n = rnd() % 600;
        uint16_t c16 = (uint16_t)rnd();
        uint32_t c32 = rnd();
        CHECK(small_crc16_update(c16, corpus + off, n) == djir_crc16_update(c16, corpus + off, n));
        CHECK(small_crc32_update(c32, corpus + off, n) == djir_crc32_update(c32, corpus + off, n));
        CHECK(fast_crc16_update(c16, corpus + off, n) == djir_crc16_update(c16, corpus + off, n));
        CHECK(fast_crc32_update(c32, corpus + off, n) == djir_crc32_update(c32, corpus + off, n));
        CHECK(djir_crc16_header(corpus + off) == djir_crc16(corpus + off, 10));
        CHECK(small_crc16_header(corpus + off) == djir_crc16(corpus + off, 10));
        CHECK(fast_crc16_header(corpus + off) == djir_crc16(corpus + off, 10));
        CHECK(plain_crc16_update(c16, corpus + off, n) == djir_crc16_update(c16, corpus + off, n));
        CHECK(plain_crc32_update(c32, corpus + off, n) == djir_crc32_update(c32, corpus + off, n));
        CHECK(plain_crc16_header(corpus + off) == djir_crc16(corpus + off, 10));
    }
    printf("corpus %lu bytes, %u events\n", (unsigned long)corpus_len, (unsigned)ev_a.n);
    return t_finish("test_internal");
}

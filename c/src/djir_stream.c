/* djir_stream.c: the stream reassembler (see djir_stream.h for the rules). */
#include "djir_stream.h"

#include <string.h>

#include "djir_crc.h"

/* Result of looking at a candidate that starts with SOF. */
#define NEED_MORE 0u
/* Classic CAN frame size: the common unit of input. */
#define DJIR_STREAM_FRAME 8u

/* The fast paths (the first, middle, header and last CAN frame of a packet handled without
   the general loop, and inlined helpers) cost about 600 bytes of code: on by default,
   off when the build optimises for size (-Os), where the general loop alone decides the
   same events. DJIR_STREAM_FAST_PATHS=0/1 chooses. */
#ifndef DJIR_STREAM_FAST_PATHS
#if defined(__OPTIMIZE_SIZE__)
#define DJIR_STREAM_FAST_PATHS 0
#else
#define DJIR_STREAM_FAST_PATHS 1
#endif
#endif

/* Keep the slow path out of line so the hot path's entry stays small; inline the decision
   into the fast paths when they are on. */
#if defined(__GNUC__)
#define DJIR_NOINLINE __attribute__((noinline))
#if !DJIR_STREAM_FAST_PATHS
#define DJIR_HOT_INLINE
#else
#define DJIR_HOT_INLINE __attribute__((always_inline)) inline
#endif
#else
#define DJIR_NOINLINE
#define DJIR_HOT_INLINE
#endif

int djir_stream_init(djir_stream_t *s, uint8_t *buf, uint16_t max_len)
{
    if (s == NULL || buf == NULL) {
        return DJIR_E_ARG;
    }
    if (max_len < DJIR_MIN_PACKET_LEN || max_len > DJIR_MAX_PACKET_LEN) {
        return DJIR_E_RANGE;
    }
    memset(s, 0, sizeof(*s));
    s->buf = buf;
    s->max_len = max_len;
    return DJIR_OK;
}

void djir_stream_reset(djir_stream_t *s)
{
    if (s != NULL) {
        s->head = 0;
        s->tail = 0;
        s->header_ok = 0;
        s->skip_run = 0;
        s->need = 0;
    }
}

size_t djir_stream_buffered(const djir_stream_t *s)
{
    return s == NULL ? 0u : (size_t)(s->tail - s->head);
}

/* A little-endian u32: one load where the compiler knows the byte order. */
static uint32_t load_le32(const uint8_t *p)
{
#if defined(__BYTE_ORDER__) && defined(__ORDER_LITTLE_ENDIAN__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    uint32_t v;
    memcpy(&v, p, 4);
    return v;
#else
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
#endif
}

static unsigned length_field(const uint8_t *b)
{
    return ((unsigned)b[1] | ((unsigned)b[2] << 8)) & 0x3FFu;
}

/* Rule 5: the candidate b[0..length) passed both CRCs. */
static DJIR_HOT_INLINE void emit(djir_stream_t *s, const uint8_t *b, unsigned length, djir_stream_event_t *ev)
{
    s->stats.packets++;
    ev->kind = DJIR_EV_PACKET;
    ev->packet.data = b + DJIR_HEADER_LEN;
    ev->packet.data_len = (uint16_t)(length - DJIR_HEADER_LEN - DJIR_CRC32_LEN);
    ev->packet.seq = (uint16_t)((unsigned)b[8] | ((unsigned)b[9] << 8));
    ev->packet.cmd_type = b[3];
    ev->packet.enc = b[4];
    ev->packet.version = (uint8_t)(b[2] >> 2);
    memcpy(ev->packet.reserved, b + 5, sizeof(ev->packet.reserved));
}

/*
 * Decide on the candidate b[0..avail) (b[0] is SOF). Returns NEED_MORE when no decision
 * can be taken yet, otherwise the number of bytes to drop (1 for a false SOF, the packet
 * length for a packet) with *ev filled.
 */
static DJIR_HOT_INLINE unsigned decide(djir_stream_t *s, const uint8_t *b, size_t avail, djir_stream_event_t *ev)
{
    unsigned length;
    uint32_t want;
    if (avail < 3u) {
        return NEED_MORE;
    }
    length = length_field(b);
    if (length < DJIR_MIN_PACKET_LEN || length > s->max_len) {
        s->stats.bad_length++;
        ev->kind = DJIR_EV_BAD_LENGTH;
        return 1u;
    }
    if (!s->header_ok) {
        if (avail < DJIR_HEADER_LEN) {
            return NEED_MORE;
        }
        if (djir_crc16_header(b) != (uint16_t)((unsigned)b[10] | ((unsigned)b[11] << 8))) {
            s->stats.bad_crc16++;
            ev->kind = DJIR_EV_BAD_CRC16;
            return 1u;
        }
        s->header_ok = 1;
    }
    if (avail < length) {
        return NEED_MORE;
    }
    s->header_ok = 0;
    want = load_le32(b + length - 4u);
    if (djir_crc32_update(DJIR_CRC32_INIT, b, length - 4u) != want) {
        s->stats.bad_crc32++;
        ev->kind = DJIR_EV_BAD_CRC32;
        return 1u;
    }
    emit(s, b, length, ev);
    return length;
}

static int report_skip(djir_stream_t *s, djir_stream_event_t *ev)
{
    if (s->skip_run == 0u) {
        return 0;
    }
    ev->kind = DJIR_EV_SKIPPED;
    ev->nbytes = s->skip_run;
    s->stats.skipped_bytes += s->skip_run;
    s->skip_run = 0;
    return 1;
}

/* Take every decision the buffered bytes allow; 1 when an event was produced. */
static int scan_buffer(djir_stream_t *s, djir_stream_event_t *ev)
{
    while (s->head < s->tail) {
        const uint8_t *b = s->buf + s->head;
        size_t avail = (size_t)(s->tail - s->head);
        unsigned drop;
        if (b[0] != DJIR_SOF) {
            const uint8_t *p = (const uint8_t *)memchr(b, DJIR_SOF, avail);
            size_t k = p == NULL ? avail : (size_t)(p - b);
            s->skip_run += (uint32_t)k;
            s->head = (uint16_t)(s->head + k);
            continue;
        }
        if (report_skip(s, ev)) {
            return 1;
        }
        drop = decide(s, b, avail, ev);
        if (drop == NEED_MORE) {
            return 0;
        }
        s->head = (uint16_t)(s->head + drop);
        return 1;
    }
    s->head = 0;
    s->tail = 0;
    return 0;
}

/* The next decision point of the candidate buffered at head (scan_buffer said NEED_MORE). */
static DJIR_HOT_INLINE uint16_t next_need(const djir_stream_t *s)
{
    size_t avail = (size_t)(s->tail - s->head);
    if (avail < 3u) {
        return 3u;
    }
    return (uint16_t)(s->header_ok ? length_field(s->buf + s->head) : DJIR_HEADER_LEN);
}

/* Wait for the candidate's next decision point; make room for it in the buffer now, so
   appending never needs to check (invariant: head + need <= max_len while need is set). */
static DJIR_HOT_INLINE void set_need(djir_stream_t *s)
{
    s->need = next_need(s);
    if ((size_t)s->head + s->need > s->max_len) {
        memmove(s->buf, s->buf + s->head, (size_t)(s->tail - s->head));
        s->tail = (uint16_t)(s->tail - s->head);
        s->head = 0;
    }
}

static DJIR_HOT_INLINE void append(djir_stream_t *s, const uint8_t *data, size_t n)
{
    uint8_t *dst = s->buf + s->tail;
    if (DJIR_STREAM_FAST_PATHS && n <= DJIR_STREAM_FRAME) {
        /* At most one CAN frame: fixed-size moves, no call (the compiler inlines them). */
        if (n == DJIR_STREAM_FRAME) {
            memcpy(dst, data, DJIR_STREAM_FRAME);
        } else {
            size_t i = 0;
            if ((n & 4u) != 0u) {
                memcpy(dst, data, 4);
                i = 4;
            }
            if ((n & 2u) != 0u) {
                memcpy(dst + i, data + i, 2);
                i += 2u;
            }
            if ((n & 1u) != 0u) {
                dst[i] = data[i];
            }
        }
    } else {
        memcpy(dst, data, n);
    }
    s->tail = (uint16_t)(s->tail + n);
}

/* Drop `drop` bytes at head after a decision; an emptied buffer starts over at 0 (the
   bytes stay in place, so an emitted packet's data is still valid until the next call). */
static DJIR_HOT_INLINE void advance(djir_stream_t *s, unsigned drop)
{
    s->head = (uint16_t)(s->head + drop);
    if (s->head == s->tail) {
        s->head = 0;
        s->tail = 0;
    }
}

#if DJIR_STREAM_FAST_PATHS
/* The candidate buffered at head has the s->need bytes its next decision waits for (maybe
   more): take every decision they allow, up to one event. */
static DJIR_HOT_INLINE void settle(djir_stream_t *s, djir_stream_event_t *ev)
{
    for (;;) {
        unsigned drop = decide(s, s->buf + s->head, (size_t)(s->tail - s->head), ev);
        if (drop != NEED_MORE) {
            s->need = 0;
            advance(s, drop);
            return;
        }
        set_need(s);
        if ((size_t)(s->tail - s->head) < s->need) {
            return;
        }
    }
}

#endif

static DJIR_NOINLINE size_t feed_slow(djir_stream_t *s, const uint8_t *data, size_t len, djir_stream_event_t *ev);

#if DJIR_STREAM_FAST_PATHS
/* A candidate is buffered and the input fits in the buffer: take all of it and, if the
   candidate's next decision point is reached, decide on the buffer (bytes past the
   candidate stay buffered for the next call). */
static DJIR_NOINLINE size_t feed_settle(djir_stream_t *s, const uint8_t *data, size_t len, djir_stream_event_t *ev)
{
    append(s, data, len);
    if ((size_t)(s->tail - s->head) >= s->need) {
        settle(s, ev);
    }
    return len;
}

#endif

#if DJIR_STREAM_FAST_PATHS
/* The candidate at head waits for its header check (s->need == 12, its length already
   checked) and the input reaches it (and fits): rule 3, then wait for the whole packet. */
static DJIR_NOINLINE size_t feed_header(djir_stream_t *s, const uint8_t *data, size_t len, djir_stream_event_t *ev)
{
    const uint8_t *b;
    unsigned length;
    append(s, data, len);
    b = s->buf + s->head;
    length = length_field(b);
    if ((size_t)(s->tail - s->head) >= length) {
        settle(s, ev); /* the whole packet is here already */
        return len;
    }
    if (djir_crc16_header(b) != (uint16_t)((unsigned)b[10] | ((unsigned)b[11] << 8))) {
        s->stats.bad_crc16++;
        ev->kind = DJIR_EV_BAD_CRC16;
        s->need = 0;
        advance(s, 1u);
        return len;
    }
    s->header_ok = 1;
    s->need = (uint16_t)length;
    if ((size_t)s->head + length > s->max_len) {
        memmove(s->buf, b, (size_t)(s->tail - s->head));
        s->tail = (uint16_t)(s->tail - s->head);
        s->head = 0;
    }
    return len;
}

/* The candidate at head passed its header check and the input completes it (and fits):
   rule 4, then emit it. Bytes past it stay buffered for the next call. */
static DJIR_NOINLINE size_t feed_finish(djir_stream_t *s, const uint8_t *data, size_t len, djir_stream_event_t *ev)
{
    const uint8_t *b;
    unsigned length = s->need;
    append(s, data, len);
    b = s->buf + s->head;
    s->header_ok = 0;
    s->need = 0;
    if (djir_crc32_update(DJIR_CRC32_INIT, b, length - 4u) != load_le32(b + length - 4u)) {
        s->stats.bad_crc32++;
        ev->kind = DJIR_EV_BAD_CRC32;
        advance(s, 1u);
        return len;
    }
    emit(s, b, length, ev);
    advance(s, length);
    return len;
}

/* Nothing pending and the input starts with an SOF (a packet boundary, the usual first CAN
   frame of a packet): decide on the caller's bytes, without copying a packet that is whole. */
static DJIR_NOINLINE size_t feed_start(djir_stream_t *s, const uint8_t *data, size_t len, djir_stream_event_t *ev)
{
    unsigned drop = decide(s, data, len, ev);
    if (drop != NEED_MORE) {
        return drop;
    }
    s->head = 0; /* shorter than the candidate's length, so it fits */
    s->tail = 0;
    append(s, data, len);
    set_need(s);
    return len;
}

#endif

/* The entry only routes (no decision here), so the calls that merely append stay cheap. */
size_t djir_stream_feed(djir_stream_t *s, const uint8_t *data, size_t len, djir_stream_event_t *ev)
{
    unsigned have;
    if (s == NULL || ev == NULL) {
        return 0;
    }
    ev->kind = DJIR_EV_NONE;
    ev->nbytes = 0;
    if (data == NULL || len == 0u) {
        if (s->head == s->tail) {
            return 0; /* nothing buffered, nothing given (e.g. the call after an event) */
        }
        return feed_slow(s, NULL, 0, ev);
    }
    have = (unsigned)s->tail - (unsigned)s->head;
#if !DJIR_STREAM_FAST_PATHS
    if (s->need != 0u && have + len < s->need) {
        append(s, data, len); /* a middle CAN frame of a packet (see set_need for why it fits) */
        return len;
    }
#else
    if (s->need != 0u) {
        /* A candidate waits for s->need buffered bytes (set_need made room for them). */
        if (have + len < s->need) {
            if (len == DJIR_STREAM_FRAME) {
                /* A middle CAN frame of a packet: copy it, nothing to decide. */
                memcpy(s->buf + s->tail, data, DJIR_STREAM_FRAME);
                s->tail = (uint16_t)(s->tail + DJIR_STREAM_FRAME);
                return DJIR_STREAM_FRAME;
            }
            return feed_settle(s, data, len, ev); /* appends only */
        }
        if ((size_t)s->tail + len <= s->max_len) {
            if (s->header_ok) {
                return feed_finish(s, data, len, ev);
            }
            return s->need == DJIR_HEADER_LEN ? feed_header(s, data, len, ev) : feed_settle(s, data, len, ev);
        }
    } else if (have == 0u && data[0] == DJIR_SOF && s->skip_run == 0u) {
        if (len == DJIR_STREAM_FRAME) {
            /* The first CAN frame of a packet: with a plausible length, its next decision
               is the header check at 12 bytes (the same rules as decide, in short). */
            unsigned length = length_field(data);
            if (length >= DJIR_MIN_PACKET_LEN && length <= s->max_len) {
                memcpy(s->buf, data, DJIR_STREAM_FRAME);
                s->head = 0;
                s->tail = DJIR_STREAM_FRAME;
                s->need = DJIR_HEADER_LEN;
                return DJIR_STREAM_FRAME;
            }
        }
        return feed_start(s, data, len, ev);
    }
#endif
    return feed_slow(s, data, len, ev);
}

static DJIR_NOINLINE size_t feed_slow(djir_stream_t *s, const uint8_t *data, size_t len, djir_stream_event_t *ev)
{
    size_t consumed = 0;
    for (;;) {
        unsigned drop;
        if (s->need != 0u) {
            /* A candidate is buffered and waits for s->need bytes: append up to that point,
               no rescan. */
            size_t have = (size_t)(s->tail - s->head);
            if (have < s->need) {
                size_t room = (size_t)s->need - have;
                size_t n = len - consumed < room ? len - consumed : room;
                if (n > 0u) {
                    append(s, data + consumed, n);
                    consumed += n;
                }
                if (n < room) {
                    return consumed; /* all input used, still waiting */
                }
            }
            /* The candidate at head (an SOF) has what its next decision needs. */
            drop = decide(s, s->buf + s->head, (size_t)(s->tail - s->head), ev);
            if (drop == NEED_MORE) {
                set_need(s);
                continue;
            }
            s->need = 0;
            advance(s, drop);
            return consumed;
        }
        if (scan_buffer(s, ev)) {
            return consumed;
        }
        if (s->tail > s->head) {
            set_need(s);
            continue;
        }
        if (consumed == len) {
            ev->kind = DJIR_EV_NONE;
            return consumed;
        }
        {
            /* Nothing buffered: hunt and decide on the caller's bytes directly. */
            const uint8_t *b = data + consumed;
            size_t avail = len - consumed;
            if (b[0] != DJIR_SOF) {
                const uint8_t *p = (const uint8_t *)memchr(b, DJIR_SOF, avail);
                if (p == NULL) {
                    s->skip_run += (uint32_t)avail;
                    return len;
                }
                s->skip_run += (uint32_t)(p - b);
                consumed += (size_t)(p - b);
                b = p;
                avail = len - consumed;
            }
            if (report_skip(s, ev)) {
                return consumed;
            }
            drop = decide(s, b, avail, ev);
            if (drop != NEED_MORE) {
                return consumed + drop;
            }
            /* Not enough for the next decision: all of it is the start of a candidate. */
            memcpy(s->buf, b, avail);
            s->head = 0;
            s->tail = (uint16_t)avail;
            set_need(s);
            return len;
        }
    }
}

int djir_stream_flush(djir_stream_t *s, djir_stream_event_t *ev)
{
    if (s == NULL || ev == NULL) {
        return 0;
    }
    ev->kind = DJIR_EV_NONE;
    ev->nbytes = 0;
    s->need = 0;
    if (scan_buffer(s, ev)) {
        return 1;
    }
    if (s->head < s->tail) {
        ev->kind = DJIR_EV_TRUNCATED;
        ev->nbytes = (uint32_t)(s->tail - s->head);
        s->stats.truncated++;
        s->head++;
        s->header_ok = 0;
        return 1;
    }
    if (report_skip(s, ev)) {
        return 1;
    }
    ev->kind = DJIR_EV_NONE;
    return 0;
}

/* djir_stream.c: the stream reassembler (see djir_stream.h for the rules). */
#include "djir_stream.h"

#include <string.h>

#include "djir_crc.h"

/* Result of looking at a candidate that starts with SOF. */
#define NEED_MORE 0u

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

static unsigned length_field(const uint8_t *b)
{
    return ((unsigned)b[1] | ((unsigned)b[2] << 8)) & 0x3FFu;
}

/*
 * Decide on the candidate b[0..avail) (b[0] is SOF). Returns NEED_MORE when no decision
 * can be taken yet, otherwise the number of bytes to drop (1 for a false SOF, the packet
 * length for a packet) with *ev filled.
 */
static unsigned decide(djir_stream_t *s, const uint8_t *b, size_t avail, djir_stream_event_t *ev)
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
    want = (uint32_t)b[length - 4u] | ((uint32_t)b[length - 3u] << 8) | ((uint32_t)b[length - 2u] << 16) |
           ((uint32_t)b[length - 1u] << 24);
    if (djir_crc32(b, length - 4u) != want) {
        s->stats.bad_crc32++;
        ev->kind = DJIR_EV_BAD_CRC32;
        return 1u;
    }
    s->stats.packets++;
    ev->kind = DJIR_EV_PACKET;
    ev->packet.data = b + DJIR_HEADER_LEN;
    ev->packet.data_len = (uint16_t)(length - DJIR_HEADER_LEN - DJIR_CRC32_LEN);
    ev->packet.seq = (uint16_t)((unsigned)b[8] | ((unsigned)b[9] << 8));
    ev->packet.cmd_type = b[3];
    ev->packet.enc = b[4];
    ev->packet.version = (uint8_t)(b[2] >> 2);
    ev->packet.reserved[0] = b[5];
    ev->packet.reserved[1] = b[6];
    ev->packet.reserved[2] = b[7];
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
static uint16_t next_need(const djir_stream_t *s)
{
    size_t avail = (size_t)(s->tail - s->head);
    if (avail < 3u) {
        return 3u;
    }
    return (uint16_t)(s->header_ok ? length_field(s->buf + s->head) : DJIR_HEADER_LEN);
}

/* Wait for the candidate's next decision point; make room for it in the buffer now, so
   appending never needs to check (invariant: head + need <= max_len while need is set). */
static void set_need(djir_stream_t *s)
{
    s->need = next_need(s);
    if ((size_t)s->head + s->need > s->max_len) {
        memmove(s->buf, s->buf + s->head, (size_t)(s->tail - s->head));
        s->tail = (uint16_t)(s->tail - s->head);
        s->head = 0;
    }
}

static void append(djir_stream_t *s, const uint8_t *data, size_t n)
{
    memcpy(s->buf + s->tail, data, n);
    s->tail = (uint16_t)(s->tail + n);
}
/* Keep the slow path out of line so the hot path's entry stays small. */
#if defined(__GNUC__)
#define DJIR_NOINLINE __attribute__((noinline))
#else
#define DJIR_NOINLINE
#endif

static DJIR_NOINLINE size_t feed_slow(djir_stream_t *s, const uint8_t *data, size_t len, djir_stream_event_t *ev);

size_t djir_stream_feed(djir_stream_t *s, const uint8_t *data, size_t len, djir_stream_event_t *ev)
{
    if (s == NULL || ev == NULL) {
        return 0;
    }
    ev->kind = DJIR_EV_NONE;
    ev->nbytes = 0;
    if (data == NULL || len == 0u) {
        if (s->head == s->tail) {
            return 0; /* nothing buffered, nothing given (e.g. the call after an event) */
        }
        len = 0;
    } else if (s->need != 0u && (size_t)(s->tail - s->head) + len < s->need) {
        /* Hot path: a middle CAN frame of a packet (see set_need for why it fits). */
        append(s, data, len);
        return len;
    }
    return feed_slow(s, data, len, ev);
}

static DJIR_NOINLINE size_t feed_slow(djir_stream_t *s, const uint8_t *data, size_t len, djir_stream_event_t *ev)
{
    size_t consumed = 0;
    for (;;) {
        unsigned drop;
        if (s->need != 0u) {
            /* A candidate is buffered and waits for s->need bytes (the common case while a
               packet arrives in 8-byte CAN frames): append up to that point, no rescan. */
            size_t room = (size_t)s->need - (size_t)(s->tail - s->head);
            size_t n = len - consumed < room ? len - consumed : room;
            if (n > 0u) {
                append(s, data + consumed, n);
                consumed += n;
            }
            if (n < room) {
                return consumed; /* all input used, still waiting */
            }
            /* The candidate at head (an SOF) has what its next decision needs. */
            drop = decide(s, s->buf + s->head, (size_t)(s->tail - s->head), ev);
            if (drop == NEED_MORE) {
                set_need(s);
                continue;
            }
            s->need = 0;
            s->head = (uint16_t)(s->head + drop);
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

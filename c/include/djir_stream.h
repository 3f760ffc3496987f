/*
 * djir_stream.h: the stream reassembler. Bytes in (any chunking), packets out.
 *
 * Rules (identical to the Python package; vectors/README.md):
 *  1. discard bytes until SOF 0xAA, counting them (the run is reported when it ends);
 *  2. with 3 bytes: 10-bit length below 17 or above max_len: bad_length, drop the SOF;
 *  3. with 12 bytes: header CRC16 wrong: bad_crc16, drop the SOF;
 *  4. with `length` bytes: CRC32 wrong: bad_crc32, drop the SOF;
 *  5. emit the packet, go on after it.
 * After a dropped SOF the scan resumes at the next byte, so a real packet that starts
 * inside a false one is never lost. Decisions are taken only when enough bytes are present,
 * so the events do not depend on how the input is split. A packet is emitted only after
 * both its CRCs verified.
 *
 * Memory: the caller provides the buffer (max_len bytes, 17..1023); nothing else grows.
 *
 * Pull interface (no callbacks): each call consumes input until one event happens.
 *
 *     djir_stream_event_t ev;
 *     for (;;) {
 *         size_t n = djir_stream_feed(&s, data, len, &ev);
 *         data += n;
 *         len -= n;
 *         if (ev.kind == DJIR_EV_NONE) {
 *             break;                 // all input consumed
 *         }
 *         handle(&ev);               // ev.packet.data valid until the next call
 *     }
 */
#ifndef DJIR_STREAM_H
#define DJIR_STREAM_H

#include "djir_packet.h"

#ifdef __cplusplus
extern "C" {
#endif

/** What a feed or flush call produced. */
typedef enum djir_event_kind {
    DJIR_EV_NONE = 0,   /**< nothing: all input consumed (feed) or nothing left (flush) */
    DJIR_EV_PACKET,     /**< ev.packet is a packet whose CRC16 and CRC32 verified */
    DJIR_EV_SKIPPED,    /**< a run of ev.nbytes non-SOF bytes ended */
    DJIR_EV_BAD_LENGTH, /**< an SOF with an impossible length field was dropped */
    DJIR_EV_BAD_CRC16,  /**< an SOF whose header CRC16 failed was dropped */
    DJIR_EV_BAD_CRC32,  /**< an SOF whose packet CRC32 failed was dropped */
    DJIR_EV_TRUNCATED   /**< flush only: an incomplete candidate of ev.nbytes was dropped */
} djir_event_kind_t;

/** One event. For DJIR_EV_PACKET, packet.data points into the reassembler's buffer or
 *  into the caller's input (a packet that arrived whole in one chunk is not copied); it
 *  stays valid until the next call on the same reassembler, or until the caller's input
 *  goes away, whichever comes first. */
typedef struct djir_stream_event {
    djir_event_kind_t kind;
    uint32_t nbytes;      /**< SKIPPED: bytes discarded; TRUNCATED: bytes buffered */
    djir_packet_t packet; /**< PACKET only */
} djir_stream_event_t;

/** Counters; they only ever grow (wrap at 2^32). Same names as the Python StreamStats. */
typedef struct djir_stream_stats {
    uint32_t packets;
    uint32_t bad_crc16;
    uint32_t bad_crc32;
    uint32_t bad_length;
    uint32_t skipped_bytes;
    uint32_t truncated;
} djir_stream_stats_t;

/** Reassembler state. Treat as opaque; the caller owns it and its buffer. */
typedef struct djir_stream {
    uint8_t *buf;      /**< caller's buffer of max_len bytes */
    uint16_t max_len;  /**< longest packet accepted, 17..1023 */
    uint16_t head;     /**< start of buffered bytes */
    uint16_t tail;     /**< end of buffered bytes */
    uint16_t need;     /**< buffered bytes at which the next decision falls (0: rescan) */
    uint8_t header_ok; /**< candidate at head passed its CRC16 */
    uint32_t skip_run; /**< non-SOF bytes discarded, not yet reported */
    djir_stream_stats_t stats;
} djir_stream_t;

/**
 * Initialise `s` to use buf[0..max_len) (max_len 17..1023; DJIR_MAX_PACKET_LEN accepts every
 * packet). The buffer must outlive `s` and not be used by anything else. Counters start at 0.
 * Returns DJIR_OK, DJIR_E_ARG (NULL) or DJIR_E_RANGE (max_len). Cost: O(1).
 */
int djir_stream_init(djir_stream_t *s, uint8_t *buf, uint16_t max_len);

/**
 * Consume bytes from data[0..len) until one event happens or the input is used up.
 * Returns how many bytes were consumed (possibly 0 when the event came from bytes already
 * buffered) and fills *ev; ev->kind == DJIR_EV_NONE means all len bytes were consumed and
 * nothing more can happen until more input arrives. Call again with the rest of the input
 * after each event. data may be NULL when len is 0. Never fails: malformed input is
 * reported as events and counted in s->stats. NULL s or ev: returns 0 and does nothing.
 * Cost: O(consumed + max_len) per call; amortised O(1) per input byte plus one CRC32 pass
 * over each candidate packet.
 */
size_t djir_stream_feed(djir_stream_t *s, const uint8_t *data, size_t len, djir_stream_event_t *ev);

/**
 * End of input: report what is left one event per call (TRUNCATED for an incomplete
 * candidate, then whatever re-scanning its bytes yields, then a final SKIPPED), returning
 * 1 while an event was produced and 0 (ev->kind == DJIR_EV_NONE) when the reassembler is
 * empty. Call until it returns 0; afterwards the stream can be fed again. Cost: as feed.
 */
int djir_stream_flush(djir_stream_t *s, djir_stream_event_t *ev);

/** Forget any partial packet and unreported skip run; counters are kept. Cost: O(1). */
void djir_stream_reset(djir_stream_t *s);

/** Bytes held: an incomplete candidate, plus input taken whole with a CAN frame that
 *  completed a decision and not yet scanned (the next call scans it, even with no new
 *  input); never more than max_len. Cost: O(1). */
size_t djir_stream_buffered(const djir_stream_t *s);

#ifdef __cplusplus
}
#endif
#endif /* DJIR_STREAM_H */

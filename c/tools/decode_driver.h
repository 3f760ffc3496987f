/*
 * decode_driver.h: the conformance decode driver behind `djir-decode` (host only; uses
 * stdio-free callbacks, but a 64 KiB line buffer and a 64 Ki-entry SEQ table, so it is not
 * part of the embedded library). Input forms, output format and counters: vectors/README.md.
 */
#ifndef DJIR_DECODE_DRIVER_H
#define DJIR_DECODE_DRIVER_H

#include "djir.h"

#define DD_MAX_STREAMS 3
#define DD_LINE_CAP 65536

/** Receives one complete output line (no newline). */
typedef void (*dd_out_fn)(void *ctx, const char *line, size_t len);

typedef struct dd_stream {
    int can_id; /* -1: bare hex lines */
    djir_stream_t stream;
    uint8_t buf[DJIR_MAX_PACKET_LEN];
} dd_stream_t;

typedef struct dd_driver {
    uint16_t max_len;
    int nstreams;
    dd_stream_t streams[DD_MAX_STREAMS]; /* in order of first use */
    uint8_t req_known[65536];
    uint8_t req_set[65536];
    uint8_t req_id[65536];
    uint32_t foreign_frames;
    uint32_t bad_lines;
    unsigned long lineno;
    dd_out_fn out;
    void *ctx;
    char line[DD_LINE_CAP];
    size_t pos;
    int overflow;
    /* The timestamp of the candump line being fed (into the caller's text), or NULL: every
     * object that line produces starts {"ts":"<it>",... */
    const char *ts;
    size_t ts_len;
} dd_driver_t;

/** Initialise (max_len 17..1023). The driver struct is large: allocate it statically. */
int dd_init(dd_driver_t *d, uint16_t max_len, dd_out_fn out, void *ctx);
/** One input line (without its line terminator). */
void dd_feed_line(dd_driver_t *d, const char *text, size_t len);
/** End of input: flush every reassembler in order of first use. */
void dd_finish(dd_driver_t *d);
/** Print the {"stats":{...}} line. */
void dd_stats(dd_driver_t *d);
/** Split a whole input buffer into lines (lines end at LF only; a CR is whitespace) and
 *  feed them, then finish (and print stats when `stats` is set). */
void dd_run(dd_driver_t *d, const char *input, size_t len, int stats);

#endif

/*
 * bench_stream: the reassembler on a stream of valid packets, for callgrind.
 *   bench_stream whole|frames [packets]
 * Builds the stream first (not measured), then feeds it in 4 KiB chunks ("whole") or in
 * 8-byte CAN frames ("frames") inside feed_stream(), the only function tools/bench.py
 * feeds; tools/bench.py counts instructions inside djir_stream_feed only (valgrind --tool=callgrind --toggle-collect=djir_stream_feed), not the harness.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "djir.h"

static uint8_t stream[1 << 22];
static size_t stream_len;
static size_t starts[200001]; /* packet boundaries: "frames" cuts each packet into CAN frames */
static size_t npackets;
static uint8_t rxbuf[DJIR_MAX_PACKET_LEN];

/* not inlined, so callgrind can toggle on it */
__attribute__((noinline)) size_t feed_stream(djir_stream_t *s, size_t chunk);

size_t feed_stream(djir_stream_t *s, size_t chunk)
{
    size_t off = 0;
    size_t packets = 0;
    size_t k = 0;
    djir_stream_event_t ev;
    while (off < stream_len) {
        size_t n = stream_len - off < chunk ? stream_len - off : chunk;
        if (chunk == 8) {
            /* a CAN frame never holds bytes of two packets */
            while (k < npackets && starts[k + 1] <= off) {
                k++;
            }
            if (starts[k + 1] - off < n) {
                n = starts[k + 1] - off;
            }
        }
        const uint8_t *p = stream + off;
        for (;;) {
            size_t used = djir_stream_feed(s, p, n, &ev);
            p += used;
            n -= used;
            if (ev.kind == DJIR_EV_NONE) {
                break;
            }
            packets += ev.kind == DJIR_EV_PACKET;
        }
        off += (size_t)(p - (stream + off)) + n;
    }
    return packets;
}

int main(int argc, char **argv)
{
    /* a realistic mix: position/speed commands, angle replies, parameter pushes */
    static const size_t data_lens[] = {10, 9, 10, 24, 3, 11};
    size_t count = argc > 2 ? (size_t)strtoul(argv[2], NULL, 10) : 20000;
    if (count > 200000) {
        count = 200000;
    }
    size_t i;
    djir_stream_t s;
    size_t got;
    size_t chunk = argc > 1 && strcmp(argv[1], "frames") == 0 ? 8 : 4096;
    for (i = 0; i < count; i++) {
        uint8_t data[64];
        djir_packet_t p;
        size_t k;
        int n;
        memset(&p, 0, sizeof(p));
        p.data_len = (uint16_t)data_lens[i % 6];
        for (k = 0; k < p.data_len; k++) {
            data[k] = (uint8_t)(i * 31u + k);
        }
        data[0] = 0x0E;
        p.data = data;
        p.seq = (uint16_t)i;
        p.cmd_type = (uint8_t)(i % 2 ? 0x20 : 0x03);
        n = djir_packet_encode(&p, stream + stream_len, sizeof(stream) - stream_len);
        if (n < 0) {
            break;
        }
        starts[npackets++] = stream_len;
        stream_len += (size_t)n;
    }
    starts[npackets] = stream_len;
    djir_stream_init(&s, rxbuf, DJIR_MAX_PACKET_LEN);
    got = feed_stream(&s, chunk);
    printf("bytes=%lu packets=%lu chunk=%lu\n", (unsigned long)stream_len, (unsigned long)got, (unsigned long)chunk);
    return got == count ? 0 : 1;
}

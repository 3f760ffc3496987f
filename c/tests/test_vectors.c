/*
 * test_vectors.c: every file in vectors/ through the C library, unchanged. The vectors are
 * compiled in (vectors_data.h, generated at build time by tools/gen_vectors_header.py).
 *   crc.json      djir_crc16 / djir_crc32
 *   packets.json  the decode driver prints `decoded` exactly; re-packing the decoded
 *                 message and framing it with the decoded header reproduces `hex`
 *   invalid.json  the pack function (or the documented conversion helper) refuses, naming
 *                 the field, and writes nothing; values the C types cannot express are
 *                 counted and listed (-v)
 *   can.json      segmentation gives exactly `frames`; feeding them back gives the packet
 *   streams.json  the decode driver prints `output` and the final stats exactly
 */
#include "decode_driver.h"
#include "msg_pack.h"
#include "test_util.h"

typedef struct {
    const char *name;
    const char *data;
    uint16_t crc16;
    uint32_t crc32;
} vec_crc_t;
typedef struct {
    const char *name;
    const char *hex;
    const char *request;
    const char *json;
} vec_packet_t;
typedef struct {
    const char *name;
    uint32_t can_id;
    const char *packet;
    const char *frames;
} vec_can_t;
typedef struct {
    const char *name;
    const char *input;
    const char *output;
} vec_stream_t;

static int verbose;
static int n_pack_refused, n_helper_refused, n_type_refused;

/* --- invalid.json machinery (used by the generated run_invalid_vectors) ------------------ */
#define BEGIN_CASE(NAME, FIELD)                                                                                \
    do {                                                                                                       \
        const char *case_name = (NAME);                                                                        \
        const char *want_field = (FIELD);                                                                      \
        uint8_t out[1100];                                                                                     \
        uint8_t sentinel[1100];                                                                                \
        memset(sentinel, 0x5A, sizeof(sentinel));                                                              \
        (void)out;          \
        (void)want_field;                                                                                      \
        (void)case_name;                                                                                       \
        (void)sentinel;
#define END_CASE()                                                                                             \
    }                                                                                                          \
    while (0)
#define PACK_OK(FN)                                                                                            \
    rc = FN(&m, out, sizeof(out), &bad);                                                                       \
    CHECK_MSG(rc > 0, "%s: defaults must pack (rc %d)", case_name, rc);
#define PACK_EXPECT_REFUSED(FN)                                                                                \
    memset(out, 0x5A, sizeof(out));                                                                            \
    bad = NULL;                                                                                                \
    rc = FN(&m, out, sizeof(out), &bad);                                                                       \
    CHECK_MSG(rc == DJIR_E_RANGE, "%s: rc %d", case_name, rc);                                                 \
    CHECK_MSG(bad != NULL && strcmp(bad, want_field) == 0, "%s: named %s, want %s", case_name,                 \
              bad ? bad : "(null)", want_field);                                                               \
    CHECK_MSG(memcmp(out, sentinel, sizeof(out)) == 0, "%s: bytes written on failure", case_name);             \
    n_pack_refused++;
#define HELPER_REFUSED(WHAT)                                                                                   \
    {                                                                                                          \
        CHECK_MSG(rc == DJIR_E_RANGE, "%s: %s rc %d", case_name, WHAT, rc);                                    \
        n_helper_refused++;                                                                                    \
        if (verbose) printf("  refused by %s: %s\n", WHAT, case_name);                                         \
        break;                                                                                                 \
    }
#define PACK_REFUSED_AT(BAD)                                                                                   \
    {                                                                                                          \
        CHECK_MSG((BAD) != NULL && strcmp((BAD), want_field) == 0, "%s: TLV helper named %s, want %s",         \
                  case_name, (BAD) ? (BAD) : "(null)", want_field);                                            \
        n_pack_refused++;                                                                                      \
        break;                                                                                                 \
    }
#define TYPE_REFUSED(WHY)                                                                                      \
    n_type_refused++;                                                                                          \
    if (verbose) printf("  not expressible in C: %s: %s\n", case_name, WHY);

#include "vectors_data.h"

#define COUNT(a) (sizeof(a) / sizeof((a)[0]))

/* --- driver output capture ---------------------------------------------------------------- */
static char captured[1 << 20];
static size_t captured_len;

static void capture(void *ctx, const char *line, size_t len)
{
    (void)ctx;
    if (captured_len + len + 1 < sizeof(captured)) {
        memcpy(captured + captured_len, line, len);
        captured_len += len;
        captured[captured_len++] = '\n';
    }
    captured[captured_len] = '\0';
}

static dd_driver_t driver;

static void run_driver(const char *input, int stats)
{
    captured_len = 0;
    captured[0] = '\0';
    dd_init(&driver, DJIR_MAX_PACKET_LEN, capture, NULL);
    dd_run(&driver, input, strlen(input), stats);
}

static void test_crc(void)
{
    size_t i;
    for (i = 0; i < COUNT(vec_crc); i++) {
        uint8_t buf[2048];
        size_t n = t_unhex(vec_crc[i].data, buf, sizeof(buf));
        CHECK_MSG(djir_crc16(buf, n) == vec_crc[i].crc16, "%s", vec_crc[i].name);
        CHECK_MSG(djir_crc32(buf, n) == vec_crc[i].crc32, "%s", vec_crc[i].name);
    }
}

static void test_packets(void)
{
    size_t i;
    for (i = 0; i < COUNT(vec_packets); i++) {
        const vec_packet_t *v = &vec_packets[i];
        char input[8192];
        const char *last;
        uint8_t raw[1100];
        uint8_t data[1100];
        uint8_t again[1100];
        size_t n;
        djir_packet_t p;
        djir_decoded_t dec;
        djir_request_t req;
        size_t data_len = 0;
        int rc;
        snprintf(input, sizeof(input), "%s%s%s\n", v->request ? v->request : "", v->request ? "\n" : "", v->hex);
        run_driver(input, 0);
        /* the packet's line is the last one */
        captured[captured_len - 1] = '\0';
        last = strrchr(captured, '\n');
        last = last ? last + 1 : captured;
        CHECK_MSG(strcmp(last, v->json) == 0, "%s\n  got  %s\n  want %s", v->name, last, v->json);

        /* re-encode */
        n = t_unhex(v->hex, raw, sizeof(raw));
        rc = djir_packet_decode(raw, n, DJIR_MAX_PACKET_LEN, &p);
        CHECK_MSG(rc == DJIR_OK, "%s: packet_decode %d", v->name, rc);
        if (rc != DJIR_OK) {
            continue;
        }
        memset(&req, 0, sizeof(req));
        if (v->request) {
            uint8_t rq[1100];
            djir_packet_t rp;
            size_t rn = t_unhex(v->request, rq, sizeof(rq));
            if (djir_packet_decode(rq, rn, DJIR_MAX_PACKET_LEN, &rp) == DJIR_OK && rp.data_len >= 2) {
                req.known = 1;
                req.cmd_set = rp.data[0];
                req.cmd_id = rp.data[1];
            }
        }
        djir_decode(&p, &req, &dec);
        if (dec.layout != DJIR_LAYOUT_LEGACY && dec.has_cmd) {
            data[data_len++] = dec.cmd_set;
            data[data_len++] = dec.cmd_id;
        }
        if (dec.status == DJIR_DECODE_OK) {
            rc = test_pack_message(&dec.msg, data + data_len, sizeof(data) - data_len);
            CHECK_MSG(rc >= 0, "%s: repack %d", v->name, rc);
            if (rc < 0) {
                continue;
            }
            data_len += (size_t)rc;
        } else {
            memcpy(data + data_len, dec.payload, dec.payload_len);
            data_len += dec.payload_len;
        }
        p.data = data;
        p.data_len = (uint16_t)data_len;
        rc = djir_packet_encode(&p, again, sizeof(again));
        CHECK_MSG(rc == (int)n && memcmp(again, raw, n) == 0, "%s: re-encoding differs", v->name);
    }
}

static void test_can(void)
{
    size_t i;
    for (i = 0; i < COUNT(vec_can); i++) {
        const vec_can_t *v = &vec_can[i];
        uint8_t pkt[1100];
        uint8_t buf[DJIR_MAX_PACKET_LEN];
        size_t n = t_unhex(v->packet, pkt, sizeof(pkt));
        const char *f = v->frames;
        size_t k = 0;
        djir_can_rx_t rx;
        int packets = 0;
        djir_can_rx_init(&rx, v->can_id, buf, DJIR_MAX_PACKET_LEN);
        for (;;) {
            uint8_t want[8];
            const char *comma = strchr(f, ',');
            char hex[32];
            size_t hl = comma ? (size_t)(comma - f) : strlen(f);
            const uint8_t *frame = NULL;
            uint8_t len;
            size_t wn;
            memcpy(hex, f, hl);
            hex[hl] = '\0';
            wn = t_unhex(hex, want, sizeof(want));
            len = djir_can_frame(pkt, n, k, &frame);
            CHECK_MSG(len == wn && memcmp(frame, want, wn) == 0, "%s: frame %u", v->name, (unsigned)k);
            {
                djir_stream_event_t ev;
                const uint8_t *d = frame;
                size_t left = len;
                for (;;) {
                    size_t used = djir_can_rx_feed(&rx, v->can_id, 0, d, left, &ev);
                    d += used;
                    left -= used;
                    if (ev.kind == DJIR_EV_NONE) {
                        break;
                    }
                    CHECK_MSG(ev.kind == DJIR_EV_PACKET, "%s: event %d", v->name, (int)ev.kind);
                    if (ev.kind == DJIR_EV_PACKET) {
                        packets++;
                        CHECK(ev.packet.data_len + 16u == n);
                        CHECK(memcmp(ev.packet.data, pkt + 12, ev.packet.data_len) == 0);
                    }
                }
            }
            k++;
            if (!comma) {
                break;
            }
            f = comma + 1;
        }
        CHECK_MSG(k == DJIR_CAN_FRAME_COUNT(n), "%s: frame count", v->name);
        CHECK_MSG(djir_can_frame(pkt, n, k, &(const uint8_t *){NULL}) == 0, "%s: extra frame", v->name);
        CHECK_MSG(packets == 1, "%s: %d packets reassembled", v->name, packets);
    }
}

static void test_streams(void)
{
    size_t i;
    for (i = 0; i < COUNT(vec_streams); i++) {
        run_driver(vec_streams[i].input, 1);
        CHECK_MSG(strcmp(captured, vec_streams[i].output) == 0, "%s\n--- got\n%s--- want\n%s", vec_streams[i].name,
                  captured, vec_streams[i].output);
    }
}

int main(int argc, char **argv)
{
    verbose = argc > 1 && strcmp(argv[1], "-v") == 0;
    test_crc();
    test_packets();
    test_can();
    test_streams();
    run_invalid_vectors();
    printf("vectors: %u crc, %u packets, %u can, %u streams, %u invalid (%d refused by pack, %d by a "
           "conversion helper, %d not expressible in the C types)\n",
           (unsigned)COUNT(vec_crc), (unsigned)COUNT(vec_packets), (unsigned)COUNT(vec_can),
           (unsigned)COUNT(vec_streams), (unsigned)(n_pack_refused + n_helper_refused + n_type_refused),
           n_pack_refused, n_helper_refused, n_type_refused);
    CHECK(COUNT(vec_crc) > 0 && COUNT(vec_packets) > 0 && COUNT(vec_can) > 0 && COUNT(vec_streams) > 0);
    return t_finish("test_vectors");
}

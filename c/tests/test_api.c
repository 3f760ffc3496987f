/*
 * test_api.c: tier 1, black-box tests of the public API (CRC, framing, reassembler, CAN,
 * commands, message decoding). Only public headers; behaviour, not implementation.
 */
#include "djir.h"
#include "test_util.h"

/* The document's section 3.3 sample: position control yaw 3.2, roll 4.8, pitch 6.4, abs, 2 s */
static const uint8_t SAMPLE[] = {0xAA, 0x1A, 0x00, 0x03, 0x00, 0x00, 0x00, 0x00, 0x22, 0x11, 0xA2, 0x42, 0x0E,
                                 0x00, 0x20, 0x00, 0x30, 0x00, 0x40, 0x00, 0x01, 0x14, 0x7B, 0x40, 0x97, 0xBE};

static void test_crc(void)
{
    CHECK(djir_crc16(SAMPLE, 10) == 0x42A2u);
    CHECK(djir_crc32(SAMPLE, sizeof(SAMPLE) - 4) == 0xBE97407BuL);
    /* incremental == one shot */
    CHECK(djir_crc32_update(djir_crc32(SAMPLE, 7), SAMPLE + 7, sizeof(SAMPLE) - 11) == 0xBE97407BuL);
    CHECK(djir_crc16_update(djir_crc16(SAMPLE, 3), SAMPLE + 3, 7) == 0x42A2u);
    /* empty input gives the init; NULL is allowed with length 0 */
    CHECK(djir_crc16(NULL, 0) == DJIR_CRC16_INIT);
    CHECK(djir_crc32(NULL, 0) == DJIR_CRC32_INIT);
}

static void test_packet(void)
{
    uint8_t out[64];
    uint8_t guard[64];
    djir_packet_t p;
    djir_packet_t q;
    static const uint8_t data[] = {0x0E, 0x00, 0x20, 0x00, 0x30, 0x00, 0x40, 0x00, 0x01, 0x14};
    memset(&p, 0, sizeof(p));
    p.data = data;
    p.data_len = sizeof(data);
    p.seq = 0x1122;
    p.cmd_type = 0x03;
    CHECK(djir_packet_encode(&p, out, sizeof(out)) == (int)sizeof(SAMPLE));
    CHECK(memcmp(out, SAMPLE, sizeof(SAMPLE)) == 0);
    /* too small a buffer: refused, nothing written */
    memset(out, 0x5A, sizeof(out));
    memset(guard, 0x5A, sizeof(guard));
    CHECK(djir_packet_encode(&p, out, sizeof(SAMPLE) - 1) == DJIR_E_NOSPACE);
    CHECK(memcmp(out, guard, sizeof(out)) == 0);
    p.data_len = 0;
    CHECK(djir_packet_encode(&p, out, sizeof(out)) == DJIR_E_RANGE);
    p.data_len = DJIR_MAX_DATA_LEN + 1;
    CHECK(djir_packet_encode(&p, out, sizeof(out)) == DJIR_E_RANGE);
    CHECK(djir_packet_encode(NULL, out, sizeof(out)) == DJIR_E_ARG);

    CHECK(djir_packet_decode(SAMPLE, sizeof(SAMPLE), DJIR_MAX_PACKET_LEN, &q) == DJIR_OK);
    CHECK(q.seq == 0x1122 && q.cmd_type == 3 && q.data_len == 10 && q.data == SAMPLE + 12);
    memcpy(out, SAMPLE, sizeof(SAMPLE));
    out[13] ^= 1; /* data: CRC32 fails */
    CHECK(djir_packet_decode(out, sizeof(SAMPLE), DJIR_MAX_PACKET_LEN, &q) == DJIR_E_FRAMING);
    memcpy(out, SAMPLE, sizeof(SAMPLE));
    out[8] ^= 1; /* header: CRC16 fails */
    CHECK(djir_packet_decode(out, sizeof(SAMPLE), DJIR_MAX_PACKET_LEN, &q) == DJIR_E_FRAMING);
    CHECK(djir_packet_decode(SAMPLE, sizeof(SAMPLE) - 1, DJIR_MAX_PACKET_LEN, &q) == DJIR_E_FRAMING);
    CHECK(djir_packet_decode(SAMPLE, sizeof(SAMPLE), 20, &q) == DJIR_E_FRAMING); /* above max_len */
}

/* Feed everything, collect event kinds into kinds[] (packets as 'P'). */
static size_t feed_all(djir_stream_t *s, const uint8_t *d, size_t n, size_t chunk, char *kinds, size_t cap)
{
    size_t k = 0;
    djir_stream_event_t ev;
    static const char letters[] = "NPSLHCT";
    while (n > 0) {
        size_t c = n < chunk ? n : chunk;
        const uint8_t *p = d;
        size_t left = c;
        for (;;) {
            size_t used = djir_stream_feed(s, p, left, &ev);
            p += used;
            left -= used;
            if (ev.kind == DJIR_EV_NONE) {
                break;
            }
            if (k < cap) {
                kinds[k++] = letters[ev.kind];
            }
        }
        d += c;
        n -= c;
    }
    while (djir_stream_flush(s, &ev)) {
        if (k < cap) {
            kinds[k++] = letters[ev.kind];
        }
    }
    kinds[k < cap ? k : cap - 1] = '\0';
    return k;
}

static void test_stream(void)
{
    uint8_t buf[DJIR_MAX_PACKET_LEN];
    uint8_t in[256];
    char kinds[64];
    djir_stream_t s;
    djir_stream_event_t ev;
    size_t n = 0;
    size_t used;
    size_t chunk;
    CHECK(djir_stream_init(&s, buf, 16) == DJIR_E_RANGE);
    CHECK(djir_stream_init(&s, buf, 1024) == DJIR_E_RANGE);
    CHECK(djir_stream_init(NULL, buf, 100) == DJIR_E_ARG);
    CHECK(djir_stream_init(&s, buf, DJIR_MAX_PACKET_LEN) == DJIR_OK);

    /* one packet in one call: emitted, bytes consumed exactly */
    used = djir_stream_feed(&s, SAMPLE, sizeof(SAMPLE), &ev);
    CHECK(used == sizeof(SAMPLE) && ev.kind == DJIR_EV_PACKET);
    CHECK(ev.packet.seq == 0x1122 && ev.packet.data_len == 10 && memcmp(ev.packet.data, SAMPLE + 12, 10) == 0);
    used = djir_stream_feed(&s, NULL, 0, &ev);
    CHECK(used == 0 && ev.kind == DJIR_EV_NONE);
    CHECK(s.stats.packets == 1);

    /* garbage, false SOF with bad length, packet, a cut packet: same events for every split */
    in[n++] = 0x01;
    in[n++] = 0x02;
    in[n++] = 0xAA;
    in[n++] = 0x05; /* length 5: bad_length */
    in[n++] = 0x00;
    memcpy(in + n, SAMPLE, sizeof(SAMPLE));
    n += sizeof(SAMPLE);
    memcpy(in + n, SAMPLE, 15); /* truncated */
    n += 15;
    for (chunk = 1; chunk <= n; chunk++) {
        djir_stream_init(&s, buf, DJIR_MAX_PACKET_LEN);
        feed_all(&s, in, n, chunk, kinds, sizeof(kinds));
        /* skipped(2), bad_length, skipped(2: 05 00), packet, truncated, then rescan of the
           14 buffered bytes: no SOF among them -> skipped */
        CHECK_MSG(strcmp(kinds, "SLSPTS") == 0, "chunk %u: %s", (unsigned)chunk, kinds);
        CHECK(s.stats.packets == 1 && s.stats.bad_length == 1 && s.stats.truncated == 1);
        CHECK(s.stats.skipped_bytes == 2 + 2 + 14);
        CHECK(djir_stream_buffered(&s) == 0);
    }

    /* bad CRC16 and bad CRC32 drop only the SOF; the real packet inside is found */
    n = 0;
    memcpy(in, SAMPLE, 12);
    in[9] ^= 0xFF; /* header CRC16 now wrong */
    n = 12;
    memcpy(in + n, SAMPLE, sizeof(SAMPLE));
    n += sizeof(SAMPLE);
    djir_stream_init(&s, buf, DJIR_MAX_PACKET_LEN);
    feed_all(&s, in, n, 8, kinds, sizeof(kinds));
    CHECK_MSG(strcmp(kinds, "HSP") == 0, "%s", kinds);
    memcpy(in, SAMPLE, sizeof(SAMPLE));
    in[20] ^= 0xFF; /* CRC32 wrong */
    memcpy(in + sizeof(SAMPLE), SAMPLE, sizeof(SAMPLE));
    djir_stream_init(&s, buf, DJIR_MAX_PACKET_LEN);
    feed_all(&s, in, 2 * sizeof(SAMPLE), 8, kinds, sizeof(kinds));
    CHECK_MSG(strcmp(kinds, "CSP") == 0, "%s", kinds);
    CHECK(s.stats.bad_crc32 == 1 && s.stats.packets == 1);

    /* max_len: a 26-byte packet is a bad length for a 25-byte reassembler */
    djir_stream_init(&s, buf, 25);
    feed_all(&s, SAMPLE, sizeof(SAMPLE), 26, kinds, sizeof(kinds));
    CHECK(s.stats.packets == 0 && s.stats.bad_length == 1);

    /* reset forgets a partial packet but keeps counters */
    djir_stream_init(&s, buf, DJIR_MAX_PACKET_LEN);
    djir_stream_feed(&s, SAMPLE, 10, &ev);
    CHECK(djir_stream_buffered(&s) == 10);
    djir_stream_reset(&s);
    CHECK(djir_stream_buffered(&s) == 0);
    CHECK(djir_stream_flush(&s, &ev) == 0);
}

static void test_can(void)
{
    uint8_t buf[DJIR_MAX_PACKET_LEN];
    djir_can_rx_t rx;
    djir_stream_event_t ev;
    const uint8_t *f = NULL;
    size_t i;
    int packets = 0;
    CHECK(DJIR_CAN_FRAME_COUNT(26) == 4);
    CHECK(djir_can_frame(SAMPLE, 26, 3, &f) == 2 && f == SAMPLE + 24);
    CHECK(djir_can_frame(SAMPLE, 26, 4, &f) == 0);
    CHECK(djir_can_rx_init(&rx, 0x800, buf, 100) == DJIR_E_RANGE);
    CHECK(djir_can_rx_init(&rx, DJIR_CAN_ID_HOST_TX, buf, DJIR_MAX_PACKET_LEN) == DJIR_OK);
    /* other traffic interleaved: counted, never mixed in */
    for (i = 0; i < 4; i++) {
        uint8_t n = djir_can_frame(SAMPLE, 26, i, &f);
        static const uint8_t noise[8] = {0xAA, 0xAA, 0xAA, 0xAA, 0xAA, 0xAA, 0xAA, 0xAA};
        djir_can_rx_feed(&rx, 0x426, 0, noise, 8, &ev);
        CHECK(ev.kind == DJIR_EV_NONE);
        djir_can_rx_feed(&rx, DJIR_CAN_ID_HOST_TX, DJIR_CAN_FLAG_EXTENDED, noise, 8, &ev);
        CHECK(ev.kind == DJIR_EV_NONE);
        djir_can_rx_feed(&rx, DJIR_CAN_ID_HOST_TX, 0, f, n, &ev);
        if (ev.kind == DJIR_EV_PACKET) {
            packets++;
        }
    }
    CHECK(packets == 1);
    CHECK(rx.foreign_frames == 8);
}

static void test_commands(void)
{
    uint8_t out[64];
    uint8_t guard[64];
    const char *bad = NULL;
    djir_position_control_t pc;
    djir_position_control_t back;
    int16_t t16;
    uint8_t t8;
    memset(&pc, 0, sizeof(pc));
    CHECK(djir_deg_to_tenths(3.2, &pc.yaw) == DJIR_OK && pc.yaw == 32);
    CHECK(djir_deg_to_tenths(4.8, &pc.roll) == DJIR_OK && pc.roll == 48);
    CHECK(djir_deg_to_tenths(6.4, &pc.pitch) == DJIR_OK && pc.pitch == 64);
    CHECK(djir_seconds_to_tenths(2.0, &pc.time_for_action) == DJIR_OK && pc.time_for_action == 20);
    pc.absolute = true;
    CHECK(djir_position_control_pack(&pc, out, sizeof(out), &bad) == 8);
    CHECK(memcmp(out, SAMPLE + 14, 8) == 0);
    CHECK(djir_position_control_unpack(out, 8, &back) == DJIR_OK);
    CHECK(back.yaw == 32 && back.roll == 48 && back.pitch == 64 && back.absolute && !back.ignore_yaw);
    CHECK(djir_tenths_to_deg(back.pitch) == 6.4);
    /* out of range: named, nothing written */
    pc.roll = 1801;
    memset(out, 0x5A, sizeof(out));
    memset(guard, 0x5A, sizeof(guard));
    CHECK(djir_position_control_pack(&pc, out, sizeof(out), &bad) == DJIR_E_RANGE);
    CHECK(bad != NULL && strcmp(bad, "roll") == 0);
    CHECK(memcmp(out, guard, sizeof(out)) == 0);
    pc.roll = 0;
    CHECK(djir_position_control_pack(&pc, out, 7, NULL) == DJIR_E_NOSPACE);
    CHECK(djir_position_control_unpack(out, 7, &back) == DJIR_E_LENGTH);
    out[6] = 0x10; /* reserved ctrl bit */
    CHECK(djir_position_control_unpack(out, 8, &back) == DJIR_E_VALUE);
    /* conversions: nearest tenth, halves away from zero (as Python), range and NaN refused */
    CHECK(djir_deg_to_tenths(-180.0, &t16) == DJIR_OK && t16 == -1800);
    CHECK(djir_deg_to_tenths(180.04, &t16) == DJIR_OK && t16 == 1800);
    CHECK(djir_deg_to_tenths(180.06, &t16) == DJIR_E_RANGE);
    CHECK(djir_deg_to_tenths(0.25, &t16) == DJIR_OK && t16 == 3);   /* 2.5 -> 3 (regression: was ties-to-even) */
    CHECK(djir_deg_to_tenths(-0.25, &t16) == DJIR_OK && t16 == -3); /* -2.5 -> -3 */
    CHECK(djir_seconds_to_tenths(0.05, &t8) == DJIR_OK && t8 == 1); /* 0.5 -> 1 (0.05 * 10 == 0.5 in binary) */
    CHECK(djir_deg_to_tenths(-0.35, &t16) == DJIR_OK && t16 == -4); /* -3.5 -> -4 (as Python) */
    CHECK(djir_dps_to_tenths(360.0, &t16) == DJIR_OK && t16 == 3600);
    CHECK(djir_seconds_to_tenths(25.6, &t8) == DJIR_E_RANGE);
    {
        volatile double zero = 0.0;
        CHECK(djir_deg_to_tenths(zero / zero, &t16) == DJIR_E_RANGE);      /* NaN */
        CHECK(djir_deg_to_tenths(1.0 / zero, &t16) == DJIR_E_RANGE);       /* +inf */
        CHECK(djir_deg_to_tenths(-1e308, &t16) == DJIR_E_RANGE);
        {
            int32_t big = 0;
            CHECK(djir_to_tenths(3e8, INT32_MIN, INT32_MAX, &big) == DJIR_E_RANGE); /* 3e9 tenths */
            CHECK(djir_to_tenths(-12.25, INT32_MIN, INT32_MAX, &big) == DJIR_OK && big == -123); /* -122.5 -> -123 */
        }
    }
    {
        djir_speed_control_t sc;
        memset(&sc, 0, sizeof(sc));
        sc.take_control = true;
        sc.ignore_focal_length = true;
        sc.yaw_speed = -100;
        CHECK(djir_speed_control_pack(&sc, out, sizeof(out), &bad) == 7);
        CHECK(out[0] == 0x9C && out[1] == 0xFF && out[6] == 0x88);
    }
    {
        djir_recenter_selfie_follow_t r = {DJIR_FOLLOW_MODE_LOCK, DJIR_MODE_ACTION_RECENTER};
        CHECK(djir_recenter_selfie_follow_pack(&r, out, sizeof(out), &bad) == DJIR_E_RANGE && strcmp(bad, "action") == 0);
        r.mode = DJIR_FOLLOW_MODE_UNCHANGED;
        CHECK(djir_recenter_selfie_follow_pack(&r, out, sizeof(out), &bad) == 2 && out[0] == 0xFE && out[1] == 1);
    }
    {
        /* TLVs: build, count, iterate */
        uint8_t tlv[32];
        size_t len = 0;
        size_t off = 0;
        size_t count = 0;
        djir_user_param_t prm;
        static const uint8_t raw[] = {1, 2};
        CHECK(djir_tlv_append_parameter_table(tlv, sizeof(tlv), &len, 1, &bad) == DJIR_OK);
        CHECK(djir_tlv_append_follow_function(tlv, sizeof(tlv), &len, DJIR_ROLL_MODE_ROLL_360, 0, &bad) == DJIR_OK);
        CHECK(djir_tlv_append_motor_function(tlv, sizeof(tlv), &len, true, 0, &bad) == DJIR_OK);
        CHECK(djir_tlv_append(tlv, sizeof(tlv), &len, 0x14, raw, 2) == DJIR_OK);
        CHECK(djir_tlv_append_parameter_table(tlv, sizeof(tlv), &len, 3, &bad) == DJIR_E_RANGE && strcmp(bad, "table") == 0);
        CHECK(len == 3 + 3 + 3 + 4);
        CHECK(djir_tlv_count(tlv, len, &count) == DJIR_OK && count == 4);
        CHECK(djir_tlv_next(tlv, len, &off, &prm) == 1 && prm.kind == DJIR_PARAM_KIND_PARAMETER_TABLE && prm.table == 1);
        CHECK(djir_tlv_next(tlv, len, &off, &prm) == 1 && prm.kind == DJIR_PARAM_KIND_FOLLOW_FUNCTION && prm.roll_mode == 2);
        CHECK(djir_tlv_next(tlv, len, &off, &prm) == 1 && prm.kind == DJIR_PARAM_KIND_MOTOR_FUNCTION && prm.motor_off);
        CHECK(djir_tlv_next(tlv, len, &off, &prm) == 1 && prm.kind == DJIR_PARAM_KIND_RAW && prm.len == 2);
        CHECK(djir_tlv_next(tlv, len, &off, &prm) == 0);
        CHECK(djir_tlv_count(tlv, len - 1, &count) == DJIR_E_LENGTH);
    }
}

static void test_message(void)
{
    djir_packet_t p;
    djir_decoded_t d;
    djir_request_t req = {1, 0x0E, 0x02};
    static const uint8_t legacy_angles[] = {0x00, 0x01, 0x20, 0x00, 0x30, 0x00, 0x40, 0x00};
    static const uint8_t latest_fail[] = {0x0E, 0x02, 0x01};
    static const uint8_t cmd_unknown[] = {0x0E, 0x7F, 0x00};
    CHECK(djir_registry_lookup(0x0E, 0x00) != NULL && strcmp(djir_registry_lookup(0x0E, 0x00)->name, "position_control") == 0);
    CHECK(djir_registry_lookup(0x0E, 0x13) == NULL && djir_registry_lookup(0x0D, 0x02) == NULL);
    memset(&p, 0, sizeof(p));
    p.cmd_type = DJIR_CMD_TYPE_REPLY;
    p.data = legacy_angles;
    p.data_len = sizeof(legacy_angles);
    CHECK(djir_decode(&p, NULL, &d) == DJIR_OK && d.status == DJIR_DECODE_UNPAIRED_REPLY && d.layout == DJIR_LAYOUT_LEGACY);
    CHECK(djir_decode(&p, &req, &d) == DJIR_OK && d.status == DJIR_DECODE_OK);
    CHECK(d.msg.type == DJIR_MSG_ANGLES_REPLY && d.msg.u.angles_reply.pitch == 64);
    /* a cut-short failure reply decodes as a status reply */
    p.data = latest_fail;
    p.data_len = sizeof(latest_fail);
    CHECK(djir_decode(&p, NULL, &d) == DJIR_OK && d.status == DJIR_DECODE_OK && d.layout == DJIR_LAYOUT_LATEST);
    CHECK(d.msg.type == DJIR_MSG_STATUS_REPLY && d.msg.u.status_reply.return_code == DJIR_RETURN_PARSE_ERROR);
    p.cmd_type = 0x03;
    p.data = cmd_unknown;
    p.data_len = sizeof(cmd_unknown);
    CHECK(djir_decode(&p, NULL, &d) == DJIR_OK && d.status == DJIR_DECODE_UNKNOWN_COMMAND && d.entry == NULL);
    p.enc = 0x20;
    CHECK(djir_decode(&p, NULL, &d) == DJIR_OK && d.status == DJIR_DECODE_ENCRYPTED && !d.has_cmd);
    CHECK(strcmp(djir_strerror(DJIR_E_RANGE), "field out of range") == 0);
}

int main(void)
{
    test_crc();
    test_packet();
    test_stream();
    test_can();
    test_commands();
    test_message();
    return t_finish("test_api");
}

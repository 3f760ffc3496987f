/* djir_packet.c: packet framing (see djir_packet.h). */
#include "djir_packet.h"

#include <string.h>

#include "djir_crc.h"

static void put_le16(uint8_t *p, unsigned v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)((v >> 8) & 0xFFu);
}

static void put_le32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)((v >> 8) & 0xFFu);
    p[2] = (uint8_t)((v >> 16) & 0xFFu);
    p[3] = (uint8_t)((v >> 24) & 0xFFu);
}

int djir_packet_encode_in_place(const djir_packet_t *p, uint16_t data_len, uint8_t *out, size_t cap)
{
    size_t total;
    uint32_t crc32;
    if (p == NULL || out == NULL) {
        return DJIR_E_ARG;
    }
    if (data_len == 0u || data_len > DJIR_MAX_DATA_LEN || p->version > 63u) {
        return DJIR_E_RANGE;
    }
    total = DJIR_PACKET_SIZE(data_len);
    if (cap < total) {
        return DJIR_E_NOSPACE;
    }
    out[0] = (uint8_t)DJIR_SOF;
    put_le16(out + 1, ((unsigned)p->version << 10) | (unsigned)total);
    out[3] = p->cmd_type;
    out[4] = p->enc;
    out[5] = p->reserved[0];
    out[6] = p->reserved[1];
    out[7] = p->reserved[2];
    put_le16(out + 8, p->seq);
    put_le16(out + 10, djir_crc16(out, 10));
    crc32 = djir_crc32(out, total - DJIR_CRC32_LEN);
    put_le32(out + total - DJIR_CRC32_LEN, crc32);
    return (int)total;
}

int djir_packet_encode(const djir_packet_t *p, uint8_t *out, size_t cap)
{
    if (p == NULL || out == NULL || (p->data == NULL && p->data_len > 0u)) {
        return DJIR_E_ARG;
    }
    if (p->data_len == 0u || p->data_len > DJIR_MAX_DATA_LEN || p->version > 63u) {
        return DJIR_E_RANGE;
    }
    if (cap < DJIR_PACKET_SIZE(p->data_len)) {
        return DJIR_E_NOSPACE;
    }
    memcpy(out + DJIR_HEADER_LEN, p->data, p->data_len);
    return djir_packet_encode_in_place(p, p->data_len, out, cap);
}

int djir_packet_decode(const uint8_t *raw, size_t len, size_t max_len, djir_packet_t *out)
{
    size_t length;
    uint32_t got32;
    if (raw == NULL || out == NULL) {
        return DJIR_E_ARG;
    }
    if (max_len < DJIR_MIN_PACKET_LEN) {
        max_len = DJIR_MIN_PACKET_LEN;
    }
    if (max_len > DJIR_MAX_PACKET_LEN) {
        max_len = DJIR_MAX_PACKET_LEN;
    }
    if (len < DJIR_MIN_PACKET_LEN || raw[0] != DJIR_SOF) {
        return DJIR_E_FRAMING;
    }
    length = ((size_t)raw[1] | ((size_t)raw[2] << 8)) & 0x3FFu;
    if (length < DJIR_MIN_PACKET_LEN || length > max_len || length != len) {
        return DJIR_E_FRAMING;
    }
    if (djir_crc16(raw, 10) != (uint16_t)(raw[10] | (raw[11] << 8))) {
        return DJIR_E_FRAMING;
    }
    got32 = (uint32_t)raw[len - 4] | ((uint32_t)raw[len - 3] << 8) | ((uint32_t)raw[len - 2] << 16) |
            ((uint32_t)raw[len - 1] << 24);
    if (djir_crc32(raw, len - 4) != got32) {
        return DJIR_E_FRAMING;
    }
    out->data = raw + DJIR_HEADER_LEN;
    out->data_len = (uint16_t)(len - DJIR_HEADER_LEN - DJIR_CRC32_LEN);
    out->seq = (uint16_t)(raw[8] | (raw[9] << 8));
    out->cmd_type = raw[3];
    out->enc = raw[4];
    out->version = (uint8_t)(raw[2] >> 2);
    out->reserved[0] = raw[5];
    out->reserved[1] = raw[6];
    out->reserved[2] = raw[7];
    return DJIR_OK;
}

/*
 * djir_packet.h: packet framing.
 *
 *   SOF | ver/len (u16 LE) | CmdType | ENC | RES[3] | SEQ (u16 LE) | CRC16 | DATA | CRC32
 *
 * The 10-bit length counts the whole packet; bits 15..10 are a version (0 today). The
 * CRC16 covers bytes 0..9, the CRC32 every byte before it. DATA is opaque at this layer
 * (CmdSet/CmdID and the payload belong to djir_message.h / djir_commands.h).
 */
#ifndef DJIR_PACKET_H
#define DJIR_PACKET_H

#include "djir_common.h"

#ifdef __cplusplus
extern "C" {
#endif

/** One packet. `data` is borrowed: it points into the caller's (or the reassembler's) bytes. */
typedef struct djir_packet {
    const uint8_t *data; /**< DATA: everything between CRC16 and CRC32 */
    uint16_t data_len;   /**< 1..DJIR_MAX_DATA_LEN */
    uint16_t seq;        /**< SEQ (little-endian on the wire) */
    uint8_t cmd_type;    /**< the whole CmdType byte; bit 5 = reply frame */
    uint8_t enc;         /**< the whole ENC byte; anything but 0 means encrypted */
    uint8_t version;     /**< bits 15..10 of ver/len, 0..63 */
    uint8_t reserved[3]; /**< RES, sent as given */
} djir_packet_t;

/** Encoded size of a packet with data_len DATA bytes (header + data + CRC32). */
#define DJIR_PACKET_SIZE(data_len) ((size_t)(data_len) + DJIR_HEADER_LEN + DJIR_CRC32_LEN)

/** CmdType bit 5: whether the packet is a reply frame. Cost: O(1). */
#define DJIR_PACKET_IS_REPLY(p) (((p)->cmd_type & DJIR_CMD_TYPE_REPLY_FRAME) != 0u)

/**
 * Frame `p` into out[0..cap). Returns the packet length (17..1023) or:
 *  DJIR_E_ARG     p or out NULL, or p->data NULL with data_len > 0;
 *  DJIR_E_RANGE   data_len is 0 or above DJIR_MAX_DATA_LEN, or version > 63;
 *  DJIR_E_NOSPACE cap is below DJIR_PACKET_SIZE(p->data_len).
 * Nothing is written on failure. p->data may not overlap out. Cost: O(data_len).
 */
int djir_packet_encode(const djir_packet_t *p, uint8_t *out, size_t cap);

/**
 * Frame a header + data in place: out[12..12+data_len) must already hold DATA (lets a
 * caller build the payload directly into its send buffer). Other fields from `p`
 * (p->data is ignored). Returns the packet length or the errors of djir_packet_encode.
 * Cost: O(data_len).
 */
int djir_packet_encode_in_place(const djir_packet_t *p, uint16_t data_len, uint8_t *out, size_t cap);

/**
 * Parse exactly one packet from raw[0..len): len must equal the length field.
 * On success fills *out (out->data points into raw) and returns DJIR_OK; otherwise
 * DJIR_E_ARG (NULL pointer) or DJIR_E_FRAMING (too short, not SOF, length field outside
 * 17..max_len or unequal to len, CRC16 or CRC32 mismatch). max_len is clamped to 17..1023.
 * Cost: O(len).
 */
int djir_packet_decode(const uint8_t *raw, size_t len, size_t max_len, djir_packet_t *out);

#ifdef __cplusplus
}
#endif
#endif /* DJIR_PACKET_H */

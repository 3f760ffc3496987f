/*
 * djir_can.h: classic-CAN transport. Packets are cut into 8-byte frames in order; the last
 * frame carries the remainder (no padding). The receive side treats one CAN ID as a byte
 * stream (djir_stream.h); frames on other IDs, extended-ID, remote and error frames are
 * somebody else's traffic (RS 5 broadcasts on 0x426, a Focus Wheel on 0x530) and are only
 * counted.
 */
#ifndef DJIR_CAN_H
#define DJIR_CAN_H

#include "djir_stream.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DJIR_CAN_MAX_DLC 8u

/** Flags of a received frame (OR them together). */
#define DJIR_CAN_FLAG_EXTENDED 0x01u /**< 29-bit identifier */
#define DJIR_CAN_FLAG_REMOTE 0x02u   /**< remote transmission request */
#define DJIR_CAN_FLAG_ERROR 0x04u    /**< error frame */

/** Number of CAN frames a packet of packet_len bytes takes: ceil(packet_len / 8). O(1). */
#define DJIR_CAN_FRAME_COUNT(packet_len) (((size_t)(packet_len) + 7u) / 8u)

/**
 * Frame number `index` of a packet: sets *frame to packet + 8 * index and returns its length
 * (1..8), or 0 when index is past the end (or packet/frame is NULL, or packet_len is 0).
 * The frame data is borrowed from `packet`. Cost: O(1).
 */
uint8_t djir_can_frame(const uint8_t *packet, size_t packet_len, size_t index, const uint8_t **frame);

/** Receiver for one CAN ID: a reassembler plus the count of frames that are not ours. */
typedef struct djir_can_rx {
    djir_stream_t stream;
    uint32_t rx_id;          /**< the 11-bit ID listened to (hosts: 0x222) */
    uint32_t foreign_frames; /**< frames on other IDs, extended, remote or error frames */
} djir_can_rx_t;

/**
 * Initialise a receiver for rx_id (0..0x7FF) with a reassembler over buf[0..max_len).
 * Returns DJIR_OK, DJIR_E_ARG (NULL) or DJIR_E_RANGE (rx_id or max_len). Cost: O(1).
 */
int djir_can_rx_init(djir_can_rx_t *rx, uint32_t rx_id, uint8_t *buf, uint16_t max_len);

/**
 * Whether a frame with this ID and flags belongs to the receiver. Cost: O(1).
 */
int djir_can_rx_accepts(const djir_can_rx_t *rx, uint32_t can_id, unsigned flags);

/**
 * Feed one received frame. A frame that is not ours (see djir_can_rx_accepts) or has a
 * DLC above 8 increments foreign_frames and yields nothing (returns dlc, all consumed,
 * ev->kind = DJIR_EV_NONE). Otherwise behaves exactly as djir_stream_feed on the frame's
 * bytes: returns the bytes consumed, and must be called again with the rest (or use
 * djir_stream_feed(&rx->stream, ...) for the rest) until ev->kind is DJIR_EV_NONE.
 * Cost: O(dlc) plus the reassembler's CRC32 pass when a packet completes.
 */
size_t djir_can_rx_feed(djir_can_rx_t *rx, uint32_t can_id, unsigned flags, const uint8_t *data, size_t dlc,
                        djir_stream_event_t *ev);

#ifdef __cplusplus
}
#endif
#endif /* DJIR_CAN_H */

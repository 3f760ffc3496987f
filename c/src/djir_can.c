/* djir_can.c: CAN segmentation and ingestion (see djir_can.h). */
#include "djir_can.h"

uint8_t djir_can_frame(const uint8_t *packet, size_t packet_len, size_t index, const uint8_t **frame)
{
    size_t off;
    size_t n;
    if (packet == NULL || frame == NULL || index >= DJIR_CAN_FRAME_COUNT(packet_len)) {
        return 0;
    }
    off = index * DJIR_CAN_MAX_DLC;
    n = packet_len - off;
    if (n > DJIR_CAN_MAX_DLC) {
        n = DJIR_CAN_MAX_DLC;
    }
    *frame = packet + off;
    return (uint8_t)n;
}

int djir_can_rx_init(djir_can_rx_t *rx, uint32_t rx_id, uint8_t *buf, uint16_t max_len)
{
    int rc;
    if (rx == NULL || buf == NULL) {
        return DJIR_E_ARG;
    }
    if (rx_id > 0x7FFu) {
        return DJIR_E_RANGE;
    }
    rc = djir_stream_init(&rx->stream, buf, max_len);
    if (rc != DJIR_OK) {
        return rc;
    }
    rx->rx_id = rx_id;
    rx->foreign_frames = 0;
    return DJIR_OK;
}

int djir_can_rx_accepts(const djir_can_rx_t *rx, uint32_t can_id, unsigned flags)
{
    return rx != NULL && can_id == rx->rx_id &&
           (flags & (DJIR_CAN_FLAG_EXTENDED | DJIR_CAN_FLAG_REMOTE | DJIR_CAN_FLAG_ERROR)) == 0u;
}

size_t djir_can_rx_feed(djir_can_rx_t *rx, uint32_t can_id, unsigned flags, const uint8_t *data, size_t dlc,
                        djir_stream_event_t *ev)
{
    if (rx == NULL || ev == NULL) {
        return 0;
    }
    if (!djir_can_rx_accepts(rx, can_id, flags) || dlc > DJIR_CAN_MAX_DLC || (data == NULL && dlc > 0u)) {
        rx->foreign_frames++;
        ev->kind = DJIR_EV_NONE;
        ev->nbytes = 0;
        return dlc;
    }
    return djir_stream_feed(&rx->stream, data, dlc, ev);
}

/*
 * quickstart: libdjir without hardware. A client talks to a tiny gimbal stand-in in the same
 * process (it answers 0E/02 with a fixed attitude), through the same CAN frames a bus would
 * carry. docs/c.md walks through this file; python/tests/c/test_examples.py runs it.
 */
#include <stdio.h>
#include <string.h>

#include "djir.h"

/* --- the bus: frames from the host are queued for the "gimbal" ---------------------------- */
typedef struct {
    uint8_t frames[32][8];
    uint8_t lens[32];
    int count;
    uint32_t now_ms;
} loopback_t;

static int send_frame(void *ctx, uint32_t can_id, const uint8_t *data, uint8_t len)
{
    loopback_t *bus = (loopback_t *)ctx;
    if (can_id != DJIR_CAN_ID_HOST_TX || bus->count == 32) {
        return -1;
    }
    memcpy(bus->frames[bus->count], data, len);
    bus->lens[bus->count++] = len;
    return 0;
}

static uint32_t now_ms(void *ctx)
{
    return ((loopback_t *)ctx)->now_ms;
}

/* --- the reply callback ------------------------------------------------------------------------ */
static void on_angles(void *user, const djir_reply_t *reply)
{
    djir_angles_reply_t angles;
    (void)user;
    if (reply->status != DJIR_OK) {
        printf("get_angles failed: %s\n", djir_strerror(reply->status));
        return;
    }
    if (djir_angles_reply_unpack(reply->body, reply->body_len, &angles) == DJIR_OK) {
        printf("attitude: yaw %.1f, roll %.1f, pitch %.1f degrees\n", djir_tenths_to_deg(angles.yaw),
               djir_tenths_to_deg(angles.roll), djir_tenths_to_deg(angles.pitch));
    }
}

/* --- the gimbal stand-in: reassemble the host's frames, answer 0E/02 ----------------------- */
static void gimbal_answer(loopback_t *bus, djir_client_t *host)
{
    static uint8_t rx_buf[DJIR_MAX_PACKET_LEN];
    djir_can_rx_t rx;
    djir_stream_event_t ev;
    int i;
    djir_can_rx_init(&rx, DJIR_CAN_ID_HOST_TX, rx_buf, sizeof(rx_buf));
    for (i = 0; i < bus->count; i++) {
        djir_can_rx_feed(&rx, DJIR_CAN_ID_HOST_TX, 0, bus->frames[i], bus->lens[i], &ev);
        if (ev.kind == DJIR_EV_PACKET && ev.packet.data[1] == DJIR_CMD_GET_ANGLES) {
            djir_angles_reply_t a = {DJIR_RETURN_SUCCESS, DJIR_ANGLE_TYPE_ATTITUDE, 300, -15, 120};
            uint8_t data[2 + DJIR_ANGLES_REPLY_LEN] = {DJIR_CMD_SET_GIMBAL, DJIR_CMD_GET_ANGLES};
            uint8_t packet[64];
            djir_packet_t reply = {0};
            size_t f;
            int n;
            djir_angles_reply_pack(&a, data + 2, DJIR_ANGLES_REPLY_LEN, NULL);
            reply.data = data;
            reply.data_len = sizeof(data);
            reply.seq = ev.packet.seq; /* the reply echoes the request's SEQ */
            reply.cmd_type = DJIR_CMD_TYPE_REPLY;
            n = djir_packet_encode(&reply, packet, sizeof(packet));
            for (f = 0; f < DJIR_CAN_FRAME_COUNT(n); f++) {
                const uint8_t *frame;
                uint8_t len = djir_can_frame(packet, (size_t)n, f, &frame);
                djir_client_on_frame(host, DJIR_CAN_ID_GIMBAL_TX, 0, frame, len);
            }
        }
    }
    bus->count = 0;
}

int main(void)
{
    static loopback_t bus;
    static djir_client_t gimbal;
    djir_platform_t platform = {0};
    int seq;

    platform.send_frame = send_frame;
    platform.now_ms = now_ms;
    platform.ctx = &bus;
    platform.first_seq = 0x1234; /* per session: from a hardware RNG, a free-running timer or the unique ID */
    if (djir_client_init(&gimbal, &platform, NULL, NULL) != DJIR_OK) {
        return 1;
    }
    seq = djir_client_get_angles(&gimbal, DJIR_ANGLE_QUERY_ATTITUDE, 100, on_angles, NULL);
    printf("sent get_angles, SEQ %d, %d CAN frames\n", seq, bus.count);
    gimbal_answer(&bus, &gimbal); /* on a real bus: your CAN receive interrupt or loop */
    bus.now_ms += 10;
    djir_client_poll(&gimbal); /* fires timeouts; call it regularly */
    printf("pending requests: %u, client RAM: %u bytes\n", (unsigned)djir_client_pending(&gimbal),
           (unsigned)sizeof(gimbal));
    return djir_client_pending(&gimbal) == 0 ? 0 : 1;
}

/* The document's sample move, built with libdjir and printed as cansend lines. */
#include <stdio.h>
#include <string.h>

#include "djir.h"

int main(void)
{
    djir_position_control_t move;
    uint8_t data[2 + 8], packet[DJIR_PACKET_SIZE(sizeof(data))];
    const uint8_t *frame;
    memset(&move, 0, sizeof(move));
    move.absolute = true;
    if (djir_deg_to_tenths(3.2, &move.yaw) != DJIR_OK || djir_deg_to_tenths(4.8, &move.roll) != DJIR_OK ||
        djir_deg_to_tenths(6.4, &move.pitch) != DJIR_OK || djir_seconds_to_tenths(2.0, &move.time_for_action) != DJIR_OK) {
        return 2; /* out of range: nothing built */
    }
    data[0] = DJIR_CMD_SET_GIMBAL;
    data[1] = DJIR_CMD_POSITION_CONTROL;
    int n = djir_position_control_pack(&move, data + 2, sizeof(data) - 2, NULL);
    djir_packet_t p = {data, (uint16_t)(2 + n), 0x1122, DJIR_CMD_TYPE_REPLY_REQUIRED, 0, 0, {0, 0, 0}};
    int len = djir_packet_encode(&p, packet, sizeof(packet));
    if (n < 0 || len < 0) {
        return 1;
    }
    uint8_t dlc;
    for (size_t i = 0; (dlc = djir_can_frame(packet, (size_t)len, i, &frame)) != 0; i++) {
        printf("223#");
        for (uint8_t k = 0; k < dlc; k++) {
            printf("%02X", frame[k]);
        }
        printf("\n");
    }
    return 0;
}

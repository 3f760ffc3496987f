/* consumer: frames the document's sample command with an installed libdjir and prints it. */
#include <stdio.h>

#include "djir.h"

int main(void)
{
    djir_position_control_t move = {32, 48, 64, true, false, false, false, 20};
    uint8_t data[2 + DJIR_POSITION_CONTROL_LEN] = {DJIR_CMD_SET_GIMBAL, DJIR_CMD_POSITION_CONTROL};
    uint8_t packet[64];
    djir_packet_t p = {0};
    int i;
    int n;
    if (djir_position_control_pack(&move, data + 2, sizeof(data) - 2, NULL) < 0) {
        return 1;
    }
    p.data = data;
    p.data_len = sizeof(data);
    p.seq = 0x1122;
    p.cmd_type = DJIR_CMD_TYPE_REPLY_REQUIRED;
    n = djir_packet_encode(&p, packet, sizeof(packet));
    for (i = 0; i < n; i++) {
        printf("%02X%s", packet[i], i + 1 < n ? " " : "\n");
    }
    return n == 26 ? 0 : 1;
}

// Any Arduino board, no CAN hardware: build the document's sample move with libdjir and
// print its CAN frames as cansend lines ("223#AA1A000300000000" ...) on Serial once a second.
// Integer tenths only (yaw 32 = 3.2 degrees), so it needs no floating point.
#include <Arduino.h>

#include <djir.h>

void setup()
{
    Serial.begin(115200);
}

void loop()
{
    djir_position_control_t move;
    uint8_t data[2 + DJIR_POSITION_CONTROL_LEN] = {DJIR_CMD_SET_GIMBAL, DJIR_CMD_POSITION_CONTROL};
    uint8_t packet[DJIR_PACKET_SIZE(sizeof(data))];
    memset(&move, 0, sizeof(move));
    move.yaw = 32;
    move.roll = 48;
    move.pitch = 64;
    move.absolute = true;
    move.time_for_action = 20;
    int n = djir_position_control_pack(&move, data + 2, sizeof(data) - 2, NULL);
    djir_packet_t p = {data, (uint16_t)(2 + n), 0x1122, DJIR_CMD_TYPE_REPLY_REQUIRED, 0, 0, {0, 0, 0}};
    int len = djir_packet_encode(&p, packet, sizeof(packet));
    if (n < 0 || len < 0) {
        Serial.println("pack failed");
    } else {
        const uint8_t *frame;
        uint8_t dlc;
        for (size_t i = 0; (dlc = djir_can_frame(packet, (size_t)len, i, &frame)) != 0; i++) {
            Serial.print("223#");
            for (uint8_t k = 0; k < dlc; k++) {
                if (frame[k] < 0x10) {
                    Serial.print('0');
                }
                Serial.print(frame[k], HEX);
            }
            Serial.println();
        }
    }
    delay(1000);
}

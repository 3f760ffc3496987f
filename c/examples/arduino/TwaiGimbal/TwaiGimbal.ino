// Arduino (arduino-esp32 core) + TWAI: read a DJI RS gimbal's attitude ten times a second.
//
// Any ESP32 with TWAI (ESP32, -S3, -C3, -C6) and a 3.3 V CAN transceiver (SN65HVD230,
// TJA1051T/3) on TX_GPIO/RX_GPIO; CANH/CANL to the gimbal's RSA/NATO port, 1 Mbit/s.
// The arduino-esp32 core ships ESP-IDF's TWAI driver, used here directly.
#include <Arduino.h>
#include <string.h>

#include "driver/twai.h"

#include <djir.h>

static const int TX_GPIO = 5;
static const int RX_GPIO = 4;

static djir_client_t gimbal;
static djir_platform_t platform;
static uint32_t next_poll;

static int send_frame(void *ctx, uint32_t can_id, const uint8_t *data, uint8_t len)
{
    (void)ctx;
    twai_message_t msg;
    memset(&msg, 0, sizeof(msg));
    msg.identifier = can_id;
    msg.data_length_code = len;
    memcpy(msg.data, data, len);
    return twai_transmit(&msg, pdMS_TO_TICKS(10)) == ESP_OK ? 0 : -1;
}

static uint32_t now_ms(void *ctx)
{
    (void)ctx;
    return millis();
}

static void print_tenths(const char *name, int32_t t)
{
    int32_t a = t < 0 ? -t : t;
    Serial.printf(" %s %s%ld.%ld", name, t < 0 ? "-" : "", (long)(a / 10), (long)(a % 10));
}

static void on_angles(void *user, const djir_reply_t *reply)
{
    (void)user;
    djir_angles_reply_t a;
    if (reply->status != DJIR_OK) {
        Serial.printf("get_angles: %s\n", djir_strerror(reply->status));
        return;
    }
    if (djir_angles_reply_unpack(reply->body, reply->body_len, &a) == DJIR_OK) {
        Serial.print("attitude:");
        print_tenths("yaw", a.yaw);
        print_tenths("roll", a.roll);
        print_tenths("pitch", a.pitch);
        Serial.println(" deg");
    }
}

void setup()
{
    Serial.begin(115200);
    twai_general_config_t g = TWAI_GENERAL_CONFIG_DEFAULT((gpio_num_t)TX_GPIO, (gpio_num_t)RX_GPIO, TWAI_MODE_NORMAL);
    twai_timing_config_t t = TWAI_TIMING_CONFIG_1MBITS();
    twai_filter_config_t f = TWAI_FILTER_CONFIG_ACCEPT_ALL();
    if (twai_driver_install(&g, &t, &f) != ESP_OK || twai_start() != ESP_OK) {
        Serial.println("TWAI did not start: check the pins");
        return;
    }
    memset(&platform, 0, sizeof(platform));
    platform.send_frame = send_frame;
    platform.now_ms = now_ms;
    djir_client_init(&gimbal, &platform, NULL, NULL);
}

void loop()
{
    twai_message_t rx;
    if (twai_receive(&rx, 0) == ESP_OK) {
        unsigned flags = (rx.extd ? DJIR_CAN_FLAG_EXTENDED : 0u) | (rx.rtr ? DJIR_CAN_FLAG_REMOTE : 0u);
        djir_client_on_frame(&gimbal, rx.identifier, flags, rx.data, rx.data_length_code);
    }
    djir_client_poll(&gimbal);
    if ((int32_t)(millis() - next_poll) >= 0) {
        next_poll = millis() + 100;
        djir_client_get_angles(&gimbal, DJIR_ANGLE_QUERY_ATTITUDE, 100, on_angles, NULL);
    }
}

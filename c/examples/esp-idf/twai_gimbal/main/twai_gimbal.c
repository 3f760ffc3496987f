/*
 * ESP-IDF + TWAI: read a DJI RS gimbal's attitude ten times a second.
 *
 * Wiring: the ESP32's TWAI TX/RX pins to a 3.3 V CAN transceiver (SN65HVD230, TJA1051T/3),
 * CANH/CANL to the gimbal's RSA/NATO port (docs/hardware.md), 1 Mbit/s, 120 ohm at each end.
 * Integer tenths only (no floating point: builds with DJIR_NO_DOUBLE too).
 */
#include <stdio.h>
#include <string.h>

#include "driver/twai.h"
#include "esp_timer.h"
#include "freertos/FreeRTOS.h"
#include "freertos/task.h"

#include "djir.h"

#define TX_GPIO 5
#define RX_GPIO 4

static djir_client_t gimbal;

static int send_frame(void *ctx, uint32_t can_id, const uint8_t *data, uint8_t len)
{
    twai_message_t msg;
    (void)ctx;
    memset(&msg, 0, sizeof(msg));
    msg.identifier = can_id;
    msg.data_length_code = len;
    memcpy(msg.data, data, len);
    return twai_transmit(&msg, pdMS_TO_TICKS(10)) == ESP_OK ? 0 : -1;
}

static uint32_t now_ms(void *ctx)
{
    (void)ctx;
    return (uint32_t)(esp_timer_get_time() / 1000);
}

static void print_tenths(const char *name, int32_t t)
{
    int32_t a = t < 0 ? -t : t;
    printf(" %s %s%ld.%ld", name, t < 0 ? "-" : "", (long)(a / 10), (long)(a % 10));
}

static void on_angles(void *user, const djir_reply_t *reply)
{
    djir_angles_reply_t a;
    (void)user;
    if (reply->status != DJIR_OK) {
        printf("get_angles: %s\n", djir_strerror(reply->status));
        return;
    }
    if (djir_angles_reply_unpack(reply->body, reply->body_len, &a) == DJIR_OK) {
        printf("attitude:");
        print_tenths("yaw", a.yaw);
        print_tenths("roll", a.roll);
        print_tenths("pitch", a.pitch);
        printf(" deg\n");
    }
}

void app_main(void)
{
    twai_general_config_t g = TWAI_GENERAL_CONFIG_DEFAULT(TX_GPIO, RX_GPIO, TWAI_MODE_NORMAL);
    twai_timing_config_t t = TWAI_TIMING_CONFIG_1MBITS();
    /* Accept 0x222 only (gimbal to host): code 0x222 << 21, standard-ID mask bits. */
    twai_filter_config_t f = {
        .acceptance_code = 0x222u << 21, .acceptance_mask = ~(0x7FFu << 21), .single_filter = true};
    djir_platform_t platform;
    uint32_t next = 0;
    ESP_ERROR_CHECK(twai_driver_install(&g, &t, &f));
    ESP_ERROR_CHECK(twai_start());
    memset(&platform, 0, sizeof(platform));
    platform.send_frame = send_frame;
    platform.now_ms = now_ms;
    if (djir_client_init(&gimbal, &platform, NULL, NULL) != DJIR_OK) {
        return;
    }
    for (;;) {
        twai_message_t rx;
        if (twai_receive(&rx, pdMS_TO_TICKS(5)) == ESP_OK) {
            unsigned flags = (rx.extd ? DJIR_CAN_FLAG_EXTENDED : 0u) | (rx.rtr ? DJIR_CAN_FLAG_REMOTE : 0u);
            djir_client_on_frame(&gimbal, rx.identifier, flags, rx.data, rx.data_length_code);
        }
        djir_client_poll(&gimbal);
        if ((int32_t)(now_ms(NULL) - next) >= 0) {
            next = now_ms(NULL) + 100;
            djir_client_get_angles(&gimbal, DJIR_ANGLE_QUERY_ATTITUDE, 100, on_angles, NULL);
        }
    }
}

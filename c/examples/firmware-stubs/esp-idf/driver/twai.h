/* Stand-in for ESP-IDF's driver/twai.h (ESP-IDF 4.4..5.x legacy TWAI driver; see
 * ../README.md): not Espressif's header. */
#ifndef TWAI_STUB_H
#define TWAI_STUB_H
#include "esp_err.h"
#include "freertos/FreeRTOS.h"
#include <stdbool.h>
#include <stdint.h>
#ifdef __cplusplus
extern "C" {
#endif
typedef int gpio_num_t;
#define TWAI_IO_UNUSED (-1)
typedef enum { TWAI_MODE_NORMAL, TWAI_MODE_NO_ACK, TWAI_MODE_LISTEN_ONLY } twai_mode_t;
typedef struct {
    twai_mode_t mode;
    gpio_num_t tx_io, rx_io, clkout_io, bus_off_io;
    uint32_t tx_queue_len, rx_queue_len, alerts_enabled, clkout_divider;
    int intr_flags;
} twai_general_config_t;
typedef struct {
    uint32_t brp;
    uint8_t tseg_1, tseg_2, sjw;
    bool triple_sampling;
} twai_timing_config_t;
typedef struct {
    uint32_t acceptance_code, acceptance_mask;
    bool single_filter;
} twai_filter_config_t;
typedef struct {
    union {
        struct {
            uint32_t extd : 1;
            uint32_t rtr : 1;
            uint32_t ss : 1;
            uint32_t self : 1;
            uint32_t dlc_non_comp : 1;
            uint32_t reserved : 27;
        };
        uint32_t flags;
    };
    uint32_t identifier;
    uint8_t data_length_code;
    uint8_t data[8];
} twai_message_t;
#define TWAI_GENERAL_CONFIG_DEFAULT(tx_io_num, rx_io_num, op_mode)                                                     \
    {                                                                                                                  \
        .mode = op_mode, .tx_io = tx_io_num, .rx_io = rx_io_num, .clkout_io = TWAI_IO_UNUSED,                          \
        .bus_off_io = TWAI_IO_UNUSED, .tx_queue_len = 5, .rx_queue_len = 5, .alerts_enabled = 0, .clkout_divider = 0,  \
        .intr_flags = 0                                                                                                \
    }
#define TWAI_TIMING_CONFIG_1MBITS()                                                                                    \
    {                                                                                                                  \
        .brp = 4, .tseg_1 = 15, .tseg_2 = 4, .sjw = 3, .triple_sampling = false                                        \
    }
#define TWAI_FILTER_CONFIG_ACCEPT_ALL()                                                                                \
    {                                                                                                                  \
        .acceptance_code = 0, .acceptance_mask = 0xFFFFFFFF, .single_filter = true                                     \
    }
esp_err_t twai_driver_install(const twai_general_config_t *g_config, const twai_timing_config_t *t_config,
                              const twai_filter_config_t *f_config);
esp_err_t twai_start(void);
esp_err_t twai_transmit(const twai_message_t *message, TickType_t ticks_to_wait);
esp_err_t twai_receive(twai_message_t *message, TickType_t ticks_to_wait);
#ifdef __cplusplus
}
#endif
#endif

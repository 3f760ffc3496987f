/* Stand-in for ESP-IDF's esp_err.h (see ../README.md): not Espressif's header. */
#ifndef ESP_ERR_STUB_H
#define ESP_ERR_STUB_H
#include <stdint.h>
typedef int esp_err_t;
#define ESP_OK 0
#define ESP_FAIL -1
void esp_stub_abort(esp_err_t rc);
#define ESP_ERROR_CHECK(x)                                                                                             \
    do {                                                                                                               \
        esp_err_t rc_ = (x);                                                                                           \
        if (rc_ != ESP_OK) {                                                                                           \
            esp_stub_abort(rc_);                                                                                       \
        }                                                                                                              \
    } while (0)
#endif

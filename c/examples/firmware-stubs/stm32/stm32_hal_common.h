/* Stand-in for the STM32Cube HAL basics (see ../README.md): not ST's header. */
#ifndef STM32_HAL_COMMON_STUB_H
#define STM32_HAL_COMMON_STUB_H
#include <stdint.h>
typedef enum { HAL_OK = 0x00U, HAL_ERROR = 0x01U, HAL_BUSY = 0x02U, HAL_TIMEOUT = 0x03U } HAL_StatusTypeDef;
typedef enum { DISABLE = 0U, ENABLE = !DISABLE } FunctionalState;
uint32_t HAL_GetTick(void);
#endif

/* Stand-in for FreeRTOS task.h (see ../README.md). */
#ifndef FREERTOS_TASK_STUB_H
#define FREERTOS_TASK_STUB_H
#include "FreeRTOS.h"
void vTaskDelay(TickType_t ticks);
#endif

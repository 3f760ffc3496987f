/*
 * STM32 HAL + bxCAN (F0/F1/F3/F4/F7/L4): read a DJI RS gimbal's attitude ten times a second.
 *
 * Add to a CubeMX project with CAN1 at 1 Mbit/s (e.g. F4 at 42 MHz APB1: prescaler 3,
 * BS1 11 tq, BS2 2 tq), RX FIFO 0 interrupt enabled, and libdjir's c/src/ and c/include/
 * in the build (-DDJIR_NO_DOUBLE keeps soft-float out). From main(): gimbal_init(&hcan1)
 * once, then gimbal_step() in the main loop.
 */
#include <string.h>

#include "stm32f4xx_hal.h"

#include "djir.h"

static CAN_HandleTypeDef *can;
static djir_client_t gimbal;
static volatile uint32_t rx_overruns;

/* Frames from the RX interrupt, handed to the client in gimbal_step() (the client is not
 * interrupt-safe: one context only). */
#define RX_RING 32u
static struct {
    uint32_t id;
    unsigned flags;
    uint8_t len;
    uint8_t data[8];
} rx_ring[RX_RING];
static volatile uint32_t rx_head, rx_tail;

static int send_frame(void *ctx, uint32_t can_id, const uint8_t *data, uint8_t len)
{
    CAN_TxHeaderTypeDef h;
    uint32_t mailbox;
    uint32_t t0 = HAL_GetTick();
    (void)ctx;
    memset(&h, 0, sizeof(h));
    h.StdId = can_id;
    h.IDE = CAN_ID_STD;
    h.RTR = CAN_RTR_DATA;
    h.DLC = len;
    while (HAL_CAN_GetTxMailboxesFreeLevel(can) == 0u) { /* the frames of one packet go out in order */
        if (HAL_GetTick() - t0 > 10u) {
            return -1;
        }
    }
    return HAL_CAN_AddTxMessage(can, &h, (uint8_t *)data, &mailbox) == HAL_OK ? 0 : -1;
}

static uint32_t now_ms(void *ctx)
{
    (void)ctx;
    return HAL_GetTick();
}

static void on_angles(void *user, const djir_reply_t *reply)
{
    djir_angles_reply_t a;
    (void)user;
    if (reply->status == DJIR_OK && djir_angles_reply_unpack(reply->body, reply->body_len, &a) == DJIR_OK) {
        /* a.yaw, a.roll, a.pitch: tenths of a degree */
    }
}

void HAL_CAN_RxFifo0MsgPendingCallback(CAN_HandleTypeDef *hcan)
{
    CAN_RxHeaderTypeDef h;
    uint8_t data[8];
    while (HAL_CAN_GetRxMessage(hcan, CAN_RX_FIFO0, &h, data) == HAL_OK) {
        uint32_t next = (rx_head + 1u) % RX_RING;
        if (next == rx_tail) {
            rx_overruns++;
            continue;
        }
        rx_ring[rx_head].id = h.IDE == CAN_ID_STD ? h.StdId : h.ExtId;
        rx_ring[rx_head].flags =
            (h.IDE == CAN_ID_EXT ? DJIR_CAN_FLAG_EXTENDED : 0u) | (h.RTR == CAN_RTR_REMOTE ? DJIR_CAN_FLAG_REMOTE : 0u);
        rx_ring[rx_head].len = (uint8_t)h.DLC;
        memcpy(rx_ring[rx_head].data, data, 8);
        rx_head = next;
    }
}

int gimbal_init(CAN_HandleTypeDef *hcan)
{
    CAN_FilterTypeDef f;
    djir_platform_t platform;
    can = hcan;
    /* Accept standard 0x222 only. 16-bit scale: STDID in bits 15..5, IDE bit 3; the bank holds
     * two ID/mask filters (Low and High), both set so neither accepts everything. */
    memset(&f, 0, sizeof(f));
    f.FilterBank = 0;
    f.FilterMode = CAN_FILTERMODE_IDMASK;
    f.FilterScale = CAN_FILTERSCALE_16BIT;
    f.FilterIdLow = f.FilterIdHigh = DJIR_CAN_ID_GIMBAL_TX << 5;
    f.FilterMaskIdLow = f.FilterMaskIdHigh = (0x7FFu << 5) | (1u << 3);
    f.FilterFIFOAssignment = CAN_RX_FIFO0;
    f.FilterActivation = ENABLE;
    if (HAL_CAN_ConfigFilter(hcan, &f) != HAL_OK || HAL_CAN_Start(hcan) != HAL_OK ||
        HAL_CAN_ActivateNotification(hcan, CAN_IT_RX_FIFO0_MSG_PENDING) != HAL_OK) {
        return -1;
    }
    memset(&platform, 0, sizeof(platform));
    platform.send_frame = send_frame;
    platform.now_ms = now_ms;
    return djir_client_init(&gimbal, &platform, NULL, NULL);
}

void gimbal_step(void)
{
    static uint32_t next_poll;
    while (rx_tail != rx_head) {
        djir_client_on_frame(&gimbal, rx_ring[rx_tail].id, rx_ring[rx_tail].flags, rx_ring[rx_tail].data,
                             rx_ring[rx_tail].len);
        rx_tail = (rx_tail + 1u) % RX_RING;
    }
    djir_client_poll(&gimbal);
    if ((int32_t)(HAL_GetTick() - next_poll) >= 0) {
        next_poll = HAL_GetTick() + 100u;
        (void)djir_client_get_angles(&gimbal, DJIR_ANGLE_QUERY_ATTITUDE, 100, on_angles, NULL);
    }
}

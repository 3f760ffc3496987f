/*
 * STM32 HAL + FDCAN in classic CAN mode (G0/G4/H5/H7/L5/U5): read a DJI RS gimbal's
 * attitude ten times a second.
 *
 * Add to a CubeMX project with FDCAN1 in FDCAN_FRAME_CLASSIC mode at 1 Mbit/s nominal
 * (e.g. G4 at 170 MHz: prescaler 10, seg1 13, seg2 3), the RX FIFO 0 interrupt enabled,
 * and libdjir's c/src/ and c/include/ in the build. From main(): gimbal_init(&hfdcan1)
 * once, then gimbal_step() in the main loop.
 */
#include <string.h>

#include "stm32g4xx_hal.h"

#include "djir.h"

static FDCAN_HandleTypeDef *can;
static djir_client_t gimbal;

#define RX_RING 32u
static struct {
    uint32_t id;
    unsigned flags;
    uint8_t len;
    uint8_t data[8];
} rx_ring[RX_RING];
static volatile uint32_t rx_head, rx_tail, rx_overruns;

/* HAL_FDCAN DLC codes for 0..8 bytes (FDCAN_DLC_BYTES_n). */
static const uint32_t dlc_code[9] = {FDCAN_DLC_BYTES_0, FDCAN_DLC_BYTES_1, FDCAN_DLC_BYTES_2,
                                     FDCAN_DLC_BYTES_3, FDCAN_DLC_BYTES_4, FDCAN_DLC_BYTES_5,
                                     FDCAN_DLC_BYTES_6, FDCAN_DLC_BYTES_7, FDCAN_DLC_BYTES_8};

static int send_frame(void *ctx, uint32_t can_id, const uint8_t *data, uint8_t len)
{
    FDCAN_TxHeaderTypeDef h;
    uint32_t t0 = HAL_GetTick();
    (void)ctx;
    if (len > 8u) {
        return -1;
    }
    memset(&h, 0, sizeof(h));
    h.Identifier = can_id;
    h.IdType = FDCAN_STANDARD_ID;
    h.TxFrameType = FDCAN_DATA_FRAME;
    h.DataLength = dlc_code[len];
    h.ErrorStateIndicator = FDCAN_ESI_ACTIVE;
    h.BitRateSwitch = FDCAN_BRS_OFF;
    h.FDFormat = FDCAN_CLASSIC_CAN;
    h.TxEventFifoControl = FDCAN_NO_TX_EVENTS;
    while (HAL_FDCAN_GetTxFifoFreeLevel(can) == 0u) { /* the TX FIFO keeps the frames in order */
        if (HAL_GetTick() - t0 > 10u) {
            return -1;
        }
    }
    return HAL_FDCAN_AddMessageToTxFifoQ(can, &h, (uint8_t *)data) == HAL_OK ? 0 : -1;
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

void HAL_FDCAN_RxFifo0Callback(FDCAN_HandleTypeDef *hfdcan, uint32_t RxFifo0ITs)
{
    FDCAN_RxHeaderTypeDef h;
    uint8_t data[8];
    if ((RxFifo0ITs & FDCAN_IT_RX_FIFO0_NEW_MESSAGE) == 0u) {
        return;
    }
    while (HAL_FDCAN_GetRxMessage(hfdcan, FDCAN_RX_FIFO0, &h, data) == HAL_OK) {
        uint32_t next = (rx_head + 1u) % RX_RING;
        uint32_t n = 0;
        while (n < 8u && dlc_code[n] != h.DataLength) {
            n++;
        }
        if (next == rx_tail) {
            rx_overruns++;
            continue;
        }
        rx_ring[rx_head].id = h.Identifier;
        rx_ring[rx_head].flags = (h.IdType == FDCAN_EXTENDED_ID ? DJIR_CAN_FLAG_EXTENDED : 0u) |
                                 (h.RxFrameType == FDCAN_REMOTE_FRAME ? DJIR_CAN_FLAG_REMOTE : 0u);
        rx_ring[rx_head].len = (uint8_t)n;
        memcpy(rx_ring[rx_head].data, data, 8);
        rx_head = next;
    }
}

int gimbal_init(FDCAN_HandleTypeDef *hfdcan)
{
    FDCAN_FilterTypeDef f;
    djir_platform_t platform;
    can = hfdcan;
    memset(&f, 0, sizeof(f)); /* 0x222 to FIFO 0, everything else rejected */
    f.IdType = FDCAN_STANDARD_ID;
    f.FilterIndex = 0;
    f.FilterType = FDCAN_FILTER_MASK;
    f.FilterConfig = FDCAN_FILTER_TO_RXFIFO0;
    f.FilterID1 = DJIR_CAN_ID_GIMBAL_TX;
    f.FilterID2 = 0x7FFu;
    if (HAL_FDCAN_ConfigFilter(hfdcan, &f) != HAL_OK ||
        HAL_FDCAN_ConfigGlobalFilter(hfdcan, FDCAN_REJECT, FDCAN_REJECT, FDCAN_REJECT_REMOTE, FDCAN_REJECT_REMOTE) !=
            HAL_OK ||
        HAL_FDCAN_Start(hfdcan) != HAL_OK ||
        HAL_FDCAN_ActivateNotification(hfdcan, FDCAN_IT_RX_FIFO0_NEW_MESSAGE, 0) != HAL_OK) {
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

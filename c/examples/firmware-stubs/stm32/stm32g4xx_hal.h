/* Stand-in for stm32g4xx_hal.h, FDCAN part (HAL_FDCAN of STM32CubeG4; see ../README.md):
 * not ST's header. */
#ifndef STM32G4XX_HAL_STUB_H
#define STM32G4XX_HAL_STUB_H
#include "stm32_hal_common.h"
typedef struct __FDCAN_HandleTypeDef {
    void *Instance;
} FDCAN_HandleTypeDef;
typedef struct {
    uint32_t Identifier, IdType, TxFrameType, DataLength, ErrorStateIndicator, BitRateSwitch, FDFormat,
        TxEventFifoControl, MessageMarker;
} FDCAN_TxHeaderTypeDef;
typedef struct {
    uint32_t Identifier, IdType, RxFrameType, DataLength, ErrorStateIndicator, BitRateSwitch, FDFormat, RxTimestamp,
        FilterIndex, IsFilterMatchingFrame;
} FDCAN_RxHeaderTypeDef;
typedef struct {
    uint32_t IdType, FilterIndex, FilterType, FilterConfig, FilterID1, FilterID2;
} FDCAN_FilterTypeDef;
#define FDCAN_STANDARD_ID ((uint32_t)0x00000000U)
#define FDCAN_EXTENDED_ID ((uint32_t)0x40000000U)
#define FDCAN_DATA_FRAME ((uint32_t)0x00000000U)
#define FDCAN_REMOTE_FRAME ((uint32_t)0x20000000U)
#define FDCAN_DLC_BYTES_0 ((uint32_t)0x00000000U)
#define FDCAN_DLC_BYTES_1 ((uint32_t)0x00000001U)
#define FDCAN_DLC_BYTES_2 ((uint32_t)0x00000002U)
#define FDCAN_DLC_BYTES_3 ((uint32_t)0x00000003U)
#define FDCAN_DLC_BYTES_4 ((uint32_t)0x00000004U)
#define FDCAN_DLC_BYTES_5 ((uint32_t)0x00000005U)
#define FDCAN_DLC_BYTES_6 ((uint32_t)0x00000006U)
#define FDCAN_DLC_BYTES_7 ((uint32_t)0x00000007U)
#define FDCAN_DLC_BYTES_8 ((uint32_t)0x00000008U)
#define FDCAN_ESI_ACTIVE ((uint32_t)0x00000000U)
#define FDCAN_BRS_OFF ((uint32_t)0x00000000U)
#define FDCAN_CLASSIC_CAN ((uint32_t)0x00000000U)
#define FDCAN_NO_TX_EVENTS ((uint32_t)0x00000000U)
#define FDCAN_FILTER_MASK ((uint32_t)0x00000002U)
#define FDCAN_FILTER_TO_RXFIFO0 ((uint32_t)0x00000001U)
#define FDCAN_REJECT ((uint32_t)0x00000002U)
#define FDCAN_REJECT_REMOTE ((uint32_t)0x00000001U)
#define FDCAN_RX_FIFO0 ((uint32_t)0x00000040U)
#define FDCAN_IT_RX_FIFO0_NEW_MESSAGE ((uint32_t)0x00000001U)
HAL_StatusTypeDef HAL_FDCAN_ConfigFilter(FDCAN_HandleTypeDef *hfdcan, const FDCAN_FilterTypeDef *sFilterConfig);
HAL_StatusTypeDef HAL_FDCAN_ConfigGlobalFilter(FDCAN_HandleTypeDef *hfdcan, uint32_t NonMatchingStd,
                                               uint32_t NonMatchingExt, uint32_t RejectRemoteStd,
                                               uint32_t RejectRemoteExt);
HAL_StatusTypeDef HAL_FDCAN_Start(FDCAN_HandleTypeDef *hfdcan);
HAL_StatusTypeDef HAL_FDCAN_ActivateNotification(FDCAN_HandleTypeDef *hfdcan, uint32_t ActiveITs,
                                                 uint32_t BufferIndexes);
HAL_StatusTypeDef HAL_FDCAN_AddMessageToTxFifoQ(FDCAN_HandleTypeDef *hfdcan, const FDCAN_TxHeaderTypeDef *pTxHeader,
                                                const uint8_t *pTxData);
uint32_t HAL_FDCAN_GetTxFifoFreeLevel(const FDCAN_HandleTypeDef *hfdcan);
HAL_StatusTypeDef HAL_FDCAN_GetRxMessage(FDCAN_HandleTypeDef *hfdcan, uint32_t RxLocation,
                                         FDCAN_RxHeaderTypeDef *pRxHeader, uint8_t *pRxData);
void HAL_FDCAN_RxFifo0Callback(FDCAN_HandleTypeDef *hfdcan, uint32_t RxFifo0ITs);
#endif

/* Stand-in for the autowp arduino-mcp2515 library's mcp2515.h and can.h (see ../README.md):
 * only what the example uses, following that library's API. */
#ifndef MCP2515_STUB_H
#define MCP2515_STUB_H
#include "SPI.h"
#include <stdint.h>
typedef uint32_t canid_t;
#define CAN_EFF_FLAG 0x80000000UL
#define CAN_RTR_FLAG 0x40000000UL
#define CAN_EFF_MASK 0x1FFFFFFFUL
struct can_frame {
    canid_t can_id;
    uint8_t can_dlc;
    uint8_t data[8] __attribute__((aligned(8)));
};
enum CAN_CLOCK { MCP_20MHZ, MCP_16MHZ, MCP_8MHZ };
enum CAN_SPEED { CAN_5KBPS, CAN_125KBPS, CAN_250KBPS, CAN_500KBPS, CAN_1000KBPS };
class MCP2515
{
  public:
    enum ERROR {
        ERROR_OK = 0,
        ERROR_FAIL = 1,
        ERROR_ALLTXBUSY = 2,
        ERROR_FAILINIT = 3,
        ERROR_FAILTX = 4,
        ERROR_NOMSG = 5
    };
    MCP2515(const uint8_t cs, const uint32_t spi_clock = 10000000, SPIClass *spi = nullptr);
    ERROR reset(void);
    ERROR setBitrate(const CAN_SPEED speed, const CAN_CLOCK clock);
    ERROR setNormalMode();
    ERROR sendMessage(const struct can_frame *frame);
    ERROR readMessage(struct can_frame *frame);
};
#endif

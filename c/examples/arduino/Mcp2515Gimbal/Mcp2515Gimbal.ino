// Arduino + MCP2515 over SPI: read a DJI RS gimbal's attitude ten times a second.
//
// Any Arduino-core board (AVR Mega, ESP32-C3, RP2040, ...) with an MCP2515 module (8, 16
// or 20 MHz crystal; set MCP_CLOCK) on SPI, CS on CS_PIN. Uses the autowp "mcp2515"
// library (Library Manager: autowp-mcp2515; PlatformIO: autowp/autowp-mcp2515).
// At 1 Mbit/s the MCP2515 needs a 16 or 20 MHz crystal.
#include <Arduino.h>
#include <SPI.h>
#include <mcp2515.h>

#include <djir.h>

static const int CS_PIN = 10;
#define MCP_CLOCK MCP_16MHZ

static MCP2515 mcp(CS_PIN);
static djir_client_t gimbal;
static djir_platform_t platform;
static uint32_t next_poll;

static int send_frame(void *ctx, uint32_t can_id, const uint8_t *data, uint8_t len)
{
    (void)ctx;
    struct can_frame f;
    f.can_id = can_id;
    f.can_dlc = len;
    memcpy(f.data, data, len);
    return mcp.sendMessage(&f) == MCP2515::ERROR_OK ? 0 : -1;
}

static uint32_t now_ms(void *ctx)
{
    (void)ctx;
    return millis();
}

static void print_tenths(const char *name, int32_t t)
{
    int32_t a = t < 0 ? -t : t;
    Serial.print(' ');
    Serial.print(name);
    Serial.print(t < 0 ? " -" : " ");
    Serial.print((long)(a / 10));
    Serial.print('.');
    Serial.print((long)(a % 10));
}

static void on_angles(void *user, const djir_reply_t *reply)
{
    (void)user;
    djir_angles_reply_t a;
    if (reply->status != DJIR_OK) {
        Serial.print("get_angles: ");
        Serial.println(djir_strerror(reply->status));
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
    SPI.begin();
    mcp.reset();
    mcp.setBitrate(CAN_1000KBPS, MCP_CLOCK);
    mcp.setNormalMode();
    memset(&platform, 0, sizeof(platform));
    platform.send_frame = send_frame;
    platform.now_ms = now_ms;
    djir_client_init(&gimbal, &platform, NULL, NULL);
}

void loop()
{
    struct can_frame f;
    if (mcp.readMessage(&f) == MCP2515::ERROR_OK) {
        unsigned flags = 0;
        if (f.can_id & CAN_EFF_FLAG) {
            flags |= DJIR_CAN_FLAG_EXTENDED;
        }
        if (f.can_id & CAN_RTR_FLAG) {
            flags |= DJIR_CAN_FLAG_REMOTE;
        }
        djir_client_on_frame(&gimbal, f.can_id & CAN_EFF_MASK, flags, f.data, f.can_dlc);
    }
    djir_client_poll(&gimbal);
    if ((int32_t)(millis() - next_poll) >= 0) {
        next_poll = millis() + 100;
        djir_client_get_angles(&gimbal, DJIR_ANGLE_QUERY_ATTITUDE, 100, on_angles, NULL);
    }
}

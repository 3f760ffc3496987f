/*
 * libdjir: the DJI R SDK CAN protocol in C99.
 *
 * djir_common.h: error codes, limits and compile-time options shared by every module.
 *
 * Conventions used by every function in this library:
 *  - Functions that can fail return an int: 0 (DJIR_OK) or a positive count on success,
 *    one of the negative DJIR_E_* codes below on failure. Nothing is written to an output
 *    buffer when a function fails (encoders validate everything first).
 *  - No function allocates memory, keeps a pointer to its inputs after it returns (unless
 *    its documentation says so), or touches global mutable state. Every state struct is
 *    owned by the caller, so any number of independent instances can coexist.
 *  - Malformed bytes from the bus are never an error of the caller: they are counted in the
 *    statistics of the module that saw them.
 *  - "Cost" in the function documentation is time in terms of the input size; no function
 *    recurses, and stack use is a few dozen bytes.
 */
#ifndef DJIR_COMMON_H
#define DJIR_COMMON_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DJIR_VERSION_MAJOR 0
#define DJIR_VERSION_MINOR 1
#define DJIR_VERSION_PATCH 0
#define DJIR_VERSION_STRING "0.1.0"

/** Error codes (always negative; DJIR_OK is 0). */
enum djir_error {
    DJIR_OK = 0,
    /** A required pointer was NULL, or an argument is not valid for this function. */
    DJIR_E_ARG = -1,
    /** A field value is outside its range; the field is named through bad_field. */
    DJIR_E_RANGE = -2,
    /** The output buffer is too small for the result. */
    DJIR_E_NOSPACE = -3,
    /** Decoding: the payload has a length this message never has. */
    DJIR_E_LENGTH = -4,
    /** Decoding: a byte holds a value the message does not allow (reserved bits, enum). */
    DJIR_E_VALUE = -5,
    /** Decoding a whole packet: wrong SOF, length field, CRC16 or CRC32. */
    DJIR_E_FRAMING = -6,
    /** CmdSet/CmdID is not in the registry. */
    DJIR_E_UNKNOWN = -7,
    /** Client: every slot of the pending-request table is in use. */
    DJIR_E_FULL = -8,
    /** Client: another packet is being sent (single-sender rule) or re-entrant call. */
    DJIR_E_BUSY = -9,
    /** Client: the platform's send_frame callback reported a failure. */
    DJIR_E_SEND = -10,
    /** Client: no reply arrived before the request's deadline (passed to callbacks). */
    DJIR_E_TIMEOUT = -11,
    /** Client: the request was cancelled (djir_client_cancel_all), passed to callbacks. */
    DJIR_E_CANCELLED = -12,
    /** The packet is encrypted (ENC != 0); djir never guesses at its content. */
    DJIR_E_ENCRYPTED = -13
};

/**
 * A short, static English description of an error code ("field out of range", ...).
 * Never NULL; unknown codes give "unknown error". Cost: O(1).
 */
const char *djir_strerror(int err);

/* --- protocol limits ------------------------------------------------------------------ */

/** Start of frame. */
#define DJIR_SOF 0xAAu
/** Header length: SOF, ver/len, CmdType, ENC, RES[3], SEQ, CRC16. */
#define DJIR_HEADER_LEN 12u
/** Trailing CRC32. */
#define DJIR_CRC32_LEN 4u
/** Shortest packet: header, one data byte, CRC32. */
#define DJIR_MIN_PACKET_LEN 17u
/** Longest packet: the length field has 10 bits. */
#define DJIR_MAX_PACKET_LEN 1023u
/** Most DATA bytes (CmdSet, CmdID and payload) in one packet. */
#define DJIR_MAX_DATA_LEN (DJIR_MAX_PACKET_LEN - DJIR_HEADER_LEN - DJIR_CRC32_LEN)
/** Most payload bytes after CmdSet/CmdID. */
#define DJIR_MAX_PAYLOAD_LEN (DJIR_MAX_DATA_LEN - 2u)

/** CmdType bit 5: reply frame. */
#define DJIR_CMD_TYPE_REPLY_FRAME 0x20u
/** CmdType hosts send for fire-and-forget commands. */
#define DJIR_CMD_TYPE_NO_REPLY 0x00u
/** CmdType hosts send when they want a reply. */
#define DJIR_CMD_TYPE_REPLY_REQUIRED 0x03u
/** CmdType gimbals send in replies. */
#define DJIR_CMD_TYPE_REPLY 0x20u

/** CmdSets. */
#define DJIR_CMD_SET_CAMERA 0x0Du
#define DJIR_CMD_SET_GIMBAL 0x0Eu

/** 0E/0A external control full scale: a joystick axis speed runs -15000..15000, the dial
 *  -2048..2048 (0 is centred; the pack functions refuse anything beyond). Scale a
 *  deflection d in -1..1 as (int16_t)(d * DJIR_JOYSTICK_FULL_SCALE). */
#define DJIR_JOYSTICK_FULL_SCALE 15000
#define DJIR_DIAL_FULL_SCALE 2048

/** CAN IDs: the host transmits on 0x223 and listens on 0x222. */
#define DJIR_CAN_ID_HOST_TX 0x223u
#define DJIR_CAN_ID_GIMBAL_TX 0x222u

#ifdef __cplusplus
}
#endif
#endif /* DJIR_COMMON_H */

/* djir_common.c: error descriptions (see djir_common.h). */
#include "djir_common.h"

const char *djir_strerror(int err)
{
    switch (err) {
    case DJIR_OK: return "ok";
    case DJIR_E_ARG: return "invalid argument";
    case DJIR_E_RANGE: return "field out of range";
    case DJIR_E_NOSPACE: return "output buffer too small";
    case DJIR_E_LENGTH: return "payload has the wrong length";
    case DJIR_E_VALUE: return "payload holds a value the message does not allow";
    case DJIR_E_FRAMING: return "bad packet framing (SOF, length, CRC16 or CRC32)";
    case DJIR_E_UNKNOWN: return "CmdSet/CmdID not in the registry";
    case DJIR_E_FULL: return "pending-request table full";
    case DJIR_E_BUSY: return "another packet is being sent";
    case DJIR_E_SEND: return "the platform failed to send a CAN frame";
    case DJIR_E_TIMEOUT: return "no reply before the deadline";
    case DJIR_E_CANCELLED: return "request cancelled";
    case DJIR_E_ENCRYPTED: return "packet is encrypted";
    default: return "unknown error";
    }
}

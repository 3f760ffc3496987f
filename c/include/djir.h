/* djir.h: everything in libdjir. Include this, or only the module headers you use. */
#ifndef DJIR_H
#define DJIR_H

#include "djir_can.h"
#include "djir_client.h"
#include "djir_commands.h"
#include "djir_common.h"
#include "djir_crc.h"
#include "djir_message.h"
#include "djir_motion.h"
#include "djir_packet.h"
#include "djir_stream.h"

#endif /* DJIR_H */

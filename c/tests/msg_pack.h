/* msg_pack.h: test helper: pack any djir_message_t back to bytes (inverse of djir_decode). */
#ifndef DJIR_MSG_PACK_H
#define DJIR_MSG_PACK_H
#include "djir.h"
int test_pack_message(const djir_message_t *m, uint8_t *out, size_t cap);
#endif

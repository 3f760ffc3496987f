/*
 * fuzz_unpack: every unpack function on arbitrary payloads (SECURITY.md U1-U3).
 * Byte 0 picks the CmdSet/CmdID and whether it is a command or a reply body; the rest is
 * the payload. Whatever decodes must re-encode, and decode again to the same bytes.
 */
#include <string.h>

#include "../tests/msg_pack.c"
#include "djir.h"
#include "fuzz_invariant.h"

static void check_borrowed(const djir_message_t *m, const uint8_t *p, size_t len)
{
    const uint8_t *b = NULL;
    size_t n = 0;
    switch (m->type) {
    case DJIR_MSG_GET_USER_PARAMS:
        b = m->u.get_user_params.ids;
        n = m->u.get_user_params.count;
        break;
    case DJIR_MSG_SET_USER_PARAMS:
        b = m->u.set_user_params.params;
        n = m->u.set_user_params.len;
        break;
    case DJIR_MSG_USER_PARAMS_REPLY:
        b = m->u.user_params_reply.params;
        n = m->u.user_params_reply.len;
        break;
    default: return;
    }
    /* U2: borrowed pointers stay inside the payload */
    INVARIANT(n == 0 || (b >= p && b + n <= p + len));
    if (m->type != DJIR_MSG_GET_USER_PARAMS) {
        size_t off = 0;
        djir_user_param_t prm;
        int rc;
        while ((rc = djir_tlv_next(b, n, &off, &prm)) == 1) {
            INVARIANT(prm.value >= b && prm.value + prm.len <= b + n);
        }
        INVARIANT(rc == 0);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const uint8_t ids[][2] = {
        /* <codegen:ids> generated from protocol/spec.py by python/tools/codegen.py (make gen); do not edit */
        /* clang-format off */
        {0x0E, 0x00}, {0x0E, 0x01}, {0x0E, 0x02}, {0x0E, 0x03}, {0x0E, 0x04}, {0x0E, 0x05}, {0x0E, 0x06},
        {0x0E, 0x07}, {0x0E, 0x08}, {0x0E, 0x09}, {0x0E, 0x0A}, {0x0E, 0x0B}, {0x0E, 0x0C}, {0x0E, 0x0D},
        {0x0E, 0x0E}, {0x0E, 0x0F}, {0x0E, 0x10}, {0x0E, 0x11}, {0x0E, 0x12}, {0x0D, 0x00}, {0x0D, 0x01},
        /* clang-format on */
        /* </codegen:ids> */
        {0x0E, 0x13},
        {0x01, 0x00}}; /* not in the registry */
    djir_message_t m;
    djir_message_t m2;
    uint8_t out[1100];
    uint8_t out2[1100];
    uint8_t *copy;
    const uint8_t *p;
    size_t len;
    unsigned sel;
    int reply;
    int rc;
    if (size < 1) {
        return 0;
    }
    sel = data[0] % (2u * (sizeof(ids) / sizeof(ids[0])));
    reply = (int)(sel & 1u);
    sel >>= 1;
    len = size - 1;
    /* an exact-size heap copy, so ASan catches any read past the payload */
    copy = (uint8_t *)malloc(len ? len : 1);
    memcpy(copy, data + 1, len);
    p = copy;
    rc = reply ? djir_decode_reply(ids[sel][0], ids[sel][1], p, len, &m)
               : djir_decode_command(ids[sel][0], ids[sel][1], p, len, &m);
    /* U1: a result is either a message or a documented negative code */
    INVARIANT(rc == DJIR_OK || rc == DJIR_E_LENGTH || rc == DJIR_E_VALUE || rc == DJIR_E_UNKNOWN);
    INVARIANT((rc == DJIR_OK) == (m.type != DJIR_MSG_NONE));
    if (rc == DJIR_OK) {
        int n;
        int n2;
        check_borrowed(&m, p, len);
        /* U3: what decodes re-encodes (the values are in range), and is stable */
        n = test_pack_message(&m, out, sizeof(out));
        INVARIANT(n >= 0 && (size_t)n <= DJIR_MAX_PAYLOAD_LEN);
        rc = reply ? djir_decode_reply(ids[sel][0], ids[sel][1], out, (size_t)n, &m2)
                   : djir_decode_command(ids[sel][0], ids[sel][1], out, (size_t)n, &m2);
        INVARIANT(rc == DJIR_OK); /* (a cut-short status reply may re-read as the full form) */
        n2 = test_pack_message(&m2, out2, sizeof(out2));
        INVARIANT(n2 == n && memcmp(out, out2, (size_t)n) == 0);
    }
    free(copy);
    return 0;
}

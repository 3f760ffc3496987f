/*
 * fuzz_decode: the decode driver (host tool) on arbitrary text: every line form, every
 * packet through djir_decode and the JSON renderer (SECURITY.md D1).
 */
#include <string.h>

#include "decode_driver.h"
#include "fuzz_invariant.h"

static dd_driver_t driver;
static size_t lines;

static void sink(void *ctx, const char *line, size_t len)
{
    (void)ctx;
    /* D1: every output line is one JSON object, ASCII */
    INVARIANT(len >= 2 && line[0] == '{' && line[len - 1] == '}');
    while (len-- > 0) {
        INVARIANT((unsigned char)line[len] >= 0x20 && (unsigned char)line[len] < 0x7F);
    }
    lines++;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    dd_init(&driver, DJIR_MAX_PACKET_LEN, sink, NULL);
    lines = 0;
    dd_run(&driver, (const char *)data, size, 1);
    INVARIANT(lines >= 1);
    return 0;
}

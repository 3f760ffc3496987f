/*
 * djir-decode: the C conformance driver. Same input and byte-identical output as
 * `djir decode` (vectors/README.md):
 *
 *     djir-decode [--stats] [--max-len N] [FILE|-]
 *
 * Exit status: 0, or 2 for bad arguments and input that cannot be opened or read (a
 * directory, an I/O error), as `djir decode`.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "decode_driver.h"

static dd_driver_t driver;

static void write_line(void *ctx, const char *line, size_t len)
{
    FILE *f = (FILE *)ctx;
    fwrite(line, 1, len, f);
    fputc('\n', f);
}

int main(int argc, char **argv)
{
    const char *path = "-";
    int stats = 0;
    long max_len = DJIR_MAX_PACKET_LEN;
    int i;
    FILE *in;
    char *buf = NULL;
    size_t len = 0;
    size_t cap = 0;
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--stats") == 0) {
            stats = 1;
        } else if (strcmp(argv[i], "--max-len") == 0 && i + 1 < argc) {
            char *end;
            max_len = strtol(argv[++i], &end, 10);
            if (*end != '\0' || max_len < (long)DJIR_MIN_PACKET_LEN || max_len > (long)DJIR_MAX_PACKET_LEN) {
                fprintf(stderr, "djir-decode: --max-len must be an integer 17..1023, got %s\n", argv[i]);
                return 2;
            }
        } else if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            printf("usage: djir-decode [--stats] [--max-len N] [FILE|-]\n"
                   "Decode candump lines, ID#HEX frames or hex packets to JSON lines (vectors/README.md).\n");
            return 0;
        } else if (argv[i][0] == '-' && argv[i][1] != '\0') {
            fprintf(stderr, "djir-decode: unknown option %s (try --help)\n", argv[i]);
            return 2;
        } else {
            path = argv[i];
        }
    }
    in = strcmp(path, "-") == 0 ? stdin : fopen(path, "rb");
    if (in == NULL) {
        fprintf(stderr, "djir-decode: cannot open %s\n", path);
        return 2;
    }
    /* Output goes out line by line, so `candump -L can0 | djir-decode` is live. */
    setvbuf(stdout, NULL, _IOLBF, 0);
    dd_init(&driver, (uint16_t)max_len, write_line, stdout);
    for (;;) {
        int c = getc(in);
        if (c == EOF && ferror(in)) {
            /* e.g. a directory (fopen succeeds, reading fails): exit 2 as `djir decode` does */
            fprintf(stderr, "djir-decode: cannot read %s: %s\n", path, strerror(errno));
            free(buf);
            if (in != stdin) {
                fclose(in);
            }
            return 2;
        }
        if (c == EOF || c == '\n') { /* lines end at LF only; a lone CR is whitespace */
            if (c != EOF || len > 0) {
                dd_feed_line(&driver, buf, len);
            }
            len = 0;
            if (c == EOF) {
                break;
            }
            continue;
        }
        if (len == cap) {
            char *nb = (char *)realloc(buf, cap * 2 + 256);
            if (nb == NULL) {
                fprintf(stderr, "djir-decode: out of memory\n");
                free(buf);
                return 2;
            }
            buf = nb;
            cap = cap * 2 + 256;
        }
        buf[len++] = (char)c;
    }
    if (in != stdin) {
        fclose(in);
    }
    dd_finish(&driver);
    if (stats) {
        dd_stats(&driver);
    }
    free(buf);
    return fflush(stdout) == 0 ? 0 : 1;
}

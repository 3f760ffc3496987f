/*
 * djir-decode: the C conformance driver. Same input and byte-identical output as
 * `djir decode` (vectors/README.md), including the "ts" of candump log lines:
 *
 *     djir-decode [--stats] [--max-len N] [FILE|-]
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "decode_driver.h"

static dd_driver_t driver;

/* The timestamp of the line being decoded when it is a candump log line (not owned). */
static const char *line_ts;
static size_t line_ts_len;

/* Every object a candump line produces starts {"ts":"<its timestamp, as written>",... */
static void write_line(void *ctx, const char *line, size_t len)
{
    FILE *f = (FILE *)ctx;
    if (line_ts != NULL && len > 1 && line[0] == '{') {
        fputs("{\"ts\":\"", f);
        fwrite(line_ts, 1, line_ts_len, f);
        fputs("\",", f);
        line++;
        len--;
    }
    fwrite(line, 1, len, f);
    fputc('\n', f);
}

static int is_ws(char c)
{
    return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r';
}

static int is_digit(char c)
{
    return c >= '0' && c <= '9';
}

/* A candump log line, "(digits[.digits]) iface frame" between optional whitespace, exactly
 * as the decode driver recognises one: sets *ts to its timestamp and returns 1. */
static int candump_ts(const char *s, size_t n, const char **ts, size_t *ts_len)
{
    size_t a = 0;
    size_t b = n;
    size_t i;
    size_t k;
    int part;
    while (a < b && is_ws(s[a])) {
        a++;
    }
    while (b > a && is_ws(s[b - 1])) {
        b--;
    }
    if (a == b || s[a] != '(') {
        return 0;
    }
    for (i = a + 1, k = i; i < b && is_digit(s[i]); i++) {
    }
    if (i == k) {
        return 0;
    }
    if (i < b && s[i] == '.') {
        for (i++, k = i; i < b && is_digit(s[i]); i++) {
        }
        if (i == k) {
            return 0;
        }
    }
    if (i == b || s[i] != ')') {
        return 0;
    }
    *ts = s + a + 1;
    *ts_len = i - a - 1;
    i++;
    for (part = 0; part < 4; part++) { /* spaces, interface, spaces, frame */
        for (k = i; i < b && is_ws(s[i]) == (part % 2 == 0); i++) {
        }
        if (i == k) {
            return 0;
        }
    }
    return i == b;
}

static void feed(const char *text, size_t len)
{
    if (!candump_ts(text, len, &line_ts, &line_ts_len)) {
        line_ts = NULL;
    }
    dd_feed_line(&driver, text, len);
    line_ts = NULL;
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
        if (c == EOF || c == '\n') { /* lines end at LF only; a lone CR is whitespace */
            if (c != EOF || len > 0) {
                feed(buf, len);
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

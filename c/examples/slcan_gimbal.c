/*
 * djir-slcan: drive a DJI RS gimbal through a USB-CAN adapter in slcan (Lawicel) mode
 * (CANable with slcan firmware, many cheap adapters) on a serial port.
 *
 *     djir-slcan /dev/ttyACM0 [yaw roll pitch seconds]
 *
 * Also works against the emulator: `djir sim --pty` prints the pseudo-terminal to use.
 * Exit status: 0 success, 1 gimbal/adapter error, 2 bad arguments.
 */
#ifndef _DEFAULT_SOURCE
#define _DEFAULT_SOURCE
#endif
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include "djir.h"
#include "gimbal_session.h"

typedef struct {
    int fd;
    char line[64];
    size_t len;
} slcan_t;

static uint32_t now_ms(void *ctx)
{
    struct timespec ts;
    (void)ctx;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint32_t)((uint64_t)ts.tv_sec * 1000u + (uint64_t)ts.tv_nsec / 1000000u);
}

static int write_all(int fd, const char *s, size_t n)
{
    while (n > 0) {
        ssize_t w = write(fd, s, n);
        if (w < 0) {
            if (errno == EINTR || errno == EAGAIN) {
                continue;
            }
            return -1;
        }
        s += w;
        n -= (size_t)w;
    }
    return 0;
}

static int slcan_send(void *ctx, uint32_t id, const uint8_t *data, uint8_t len)
{
    slcan_t *s = (slcan_t *)ctx;
    char buf[32];
    int n = snprintf(buf, sizeof(buf), "t%03X%u", (unsigned)id, (unsigned)len);
    uint8_t i;
    for (i = 0; i < len; i++) {
        n += snprintf(buf + n, sizeof(buf) - (size_t)n, "%02X", data[i]);
    }
    buf[n++] = '\r';
    return write_all(s->fd, buf, (size_t)n);
}

static int hexval(char c)
{
    if (c >= '0' && c <= '9')
        return c - '0';
    if (c >= 'a' && c <= 'f')
        return c - 'a' + 10;
    if (c >= 'A' && c <= 'F')
        return c - 'A' + 10;
    return -1;
}

/* Parse one slcan line (without CR) into a frame; 1 = a frame. */
static int parse_line(const char *l, size_t n, uint32_t *id, unsigned *flags, uint8_t *data, size_t *dlc)
{
    size_t idlen;
    size_t i;
    int len;
    if (n < 1 || (l[0] != 't' && l[0] != 'T' && l[0] != 'r' && l[0] != 'R')) {
        return 0; /* z/Z transmit acks, version answers, ... */
    }
    idlen = (l[0] == 't' || l[0] == 'r') ? 3u : 8u;
    if (n < 1 + idlen + 1) {
        return 0;
    }
    *id = 0;
    for (i = 0; i < idlen; i++) {
        int v = hexval(l[1 + i]);
        if (v < 0)
            return 0;
        *id = *id * 16u + (uint32_t)v;
    }
    len = hexval(l[1 + idlen]);
    if (len < 0 || len > 8)
        return 0;
    *flags = (idlen == 8 ? DJIR_CAN_FLAG_EXTENDED : 0u) | ((l[0] == 'r' || l[0] == 'R') ? DJIR_CAN_FLAG_REMOTE : 0u);
    *dlc = (size_t)len;
    if ((*flags & DJIR_CAN_FLAG_REMOTE) != 0u) {
        return 1;
    }
    if (n < 2 + idlen + 2u * (size_t)len)
        return 0;
    for (i = 0; i < (size_t)len; i++) {
        int hi = hexval(l[2 + idlen + 2 * i]);
        int lo = hexval(l[3 + idlen + 2 * i]);
        if (hi < 0 || lo < 0)
            return 0;
        data[i] = (uint8_t)(hi * 16 + lo);
    }
    return 1;
}

static int slcan_recv(void *ctx, uint32_t *id, unsigned *flags, uint8_t *data, size_t *dlc, int timeout_ms)
{
    slcan_t *s = (slcan_t *)ctx;
    struct pollfd p;
    p.fd = s->fd;
    p.events = POLLIN;
    for (;;) {
        char c;
        ssize_t r;
        int pr = poll(&p, 1, timeout_ms);
        if (pr < 0) {
            return errno == EINTR ? 0 : -1;
        }
        if (pr == 0) {
            return 0;
        }
        if ((p.revents & (POLLERR | POLLHUP)) != 0 && (p.revents & POLLIN) == 0) {
            return -1;
        }
        r = read(s->fd, &c, 1);
        if (r <= 0) {
            return r == 0 ? -1 : (errno == EAGAIN || errno == EINTR ? 0 : -1);
        }
        if (c == '\r' || c == '\a') {
            int got = c == '\r' && parse_line(s->line, s->len, id, flags, data, dlc);
            s->len = 0;
            if (got) {
                return 1;
            }
            timeout_ms = 0;
            continue;
        }
        if (s->len < sizeof(s->line)) {
            s->line[s->len++] = c;
        }
        timeout_ms = 5;
    }
}

/* Send an adapter command and wait for CR (OK) or BEL (error). */
static int command(slcan_t *s, const char *cmd)
{
    uint32_t start = now_ms(NULL);
    if (write_all(s->fd, cmd, strlen(cmd)) != 0) {
        return -1;
    }
    while ((uint32_t)(now_ms(NULL) - start) < 1000u) {
        struct pollfd p;
        char c;
        p.fd = s->fd;
        p.events = POLLIN;
        if (poll(&p, 1, 50) > 0 && read(s->fd, &c, 1) == 1) {
            if (c == '\r')
                return 0;
            if (c == '\a')
                return -1;
        }
    }
    return -1;
}

int main(int argc, char **argv)
{
    slcan_t s;
    struct termios tio;
    djir_platform_t plat;
    djir_client_t client;
    double args[4] = {30.0, 0.0, -10.0, 1.0};
    int i;
    int rc;
    if (argc != 2 && argc != 6) {
        fprintf(stderr, "usage: %s SERIAL_PORT [yaw roll pitch seconds]\n", argv[0]);
        return 2;
    }
    for (i = 0; i < 4 && argc == 6; i++) {
        char *end;
        args[i] = strtod(argv[2 + i], &end);
        if (*end != '\0') {
            fprintf(stderr, "error: not a number: %s\n", argv[2 + i]);
            return 2;
        }
    }
    memset(&s, 0, sizeof(s));
    s.fd = open(argv[1], O_RDWR | O_NOCTTY);
    if (s.fd < 0) {
        fprintf(stderr, "error: cannot open %s: %s\n", argv[1], strerror(errno));
        return 1;
    }
    if (tcgetattr(s.fd, &tio) == 0) {
        tio.c_iflag &= (tcflag_t) ~(IGNBRK | BRKINT | PARMRK | ISTRIP | INLCR | IGNCR | ICRNL | IXON);
        tio.c_oflag &= (tcflag_t)~OPOST;
        tio.c_lflag &= (tcflag_t) ~(ECHO | ECHONL | ICANON | ISIG | IEXTEN);
        tio.c_cflag &= (tcflag_t) ~(CSIZE | PARENB);
        tio.c_cflag |= CS8 | CLOCAL | CREAD;
        tio.c_cc[VMIN] = 1;
        tio.c_cc[VTIME] = 0;
        cfsetispeed(&tio, B115200);
        cfsetospeed(&tio, B115200);
        tcsetattr(s.fd, TCSANOW, &tio);
    }
    /* close (defensively), 1 Mbit/s, open */
    (void)command(&s, "C\r");
    if (command(&s, "S8\r") != 0 || command(&s, "O\r") != 0) {
        fprintf(stderr, "error: %s does not answer slcan commands (is it an slcan adapter?)\n", argv[1]);
        close(s.fd);
        return 1;
    }
    memset(&plat, 0, sizeof(plat));
    plat.send_frame = slcan_send;
    plat.now_ms = now_ms;
    plat.ctx = &s;
    plat.first_seq = session_first_seq();
    djir_client_init(&client, &plat, NULL, NULL);
    rc = run_session(&client, slcan_recv, &s, args[0], args[1], args[2], args[3]);
    (void)write_all(s.fd, "C\r", 2);
    close(s.fd);
    return rc;
}

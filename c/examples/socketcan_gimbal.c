/*
 * djir-socketcan: drive a DJI RS gimbal on a Linux SocketCAN interface (candleLight/gs_usb,
 * PEAK, Kvaser, MCP2515 on a Raspberry Pi, or vcan for testing).
 *
 *     ip link set can0 up type can bitrate 1000000
 *     djir-socketcan can0 [yaw roll pitch seconds]
 *
 * The kernel filters on 0x222 (the gimbal's ID), so RS 5's 0x426 broadcast never wakes us.
 * Exit status: 0 success, 1 gimbal/bus error, 2 bad arguments, 77 AF_CAN not available
 * (no SocketCAN in this kernel, e.g. in a container).
 */
#ifndef _DEFAULT_SOURCE
#define _DEFAULT_SOURCE
#endif
#include <errno.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "djir.h"
#include "gimbal_session.h"

static uint32_t now_ms(void *ctx)
{
    struct timespec ts;
    (void)ctx;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint32_t)((uint64_t)ts.tv_sec * 1000u + (uint64_t)ts.tv_nsec / 1000000u);
}

static int can_send(void *ctx, uint32_t id, const uint8_t *data, uint8_t len)
{
    int fd = *(int *)ctx;
    struct can_frame f;
    memset(&f, 0, sizeof(f));
    f.can_id = id;
    f.can_dlc = len;
    memcpy(f.data, data, len);
    return write(fd, &f, sizeof(f)) == (ssize_t)sizeof(f) ? 0 : -1;
}

static int can_recv(void *ctx, uint32_t *id, unsigned *flags, uint8_t *data, size_t *dlc, int timeout_ms)
{
    int fd = *(int *)ctx;
    struct pollfd p;
    struct can_frame f;
    int pr;
    p.fd = fd;
    p.events = POLLIN;
    pr = poll(&p, 1, timeout_ms);
    if (pr <= 0) {
        return pr < 0 && errno != EINTR ? -1 : 0;
    }
    if (read(fd, &f, sizeof(f)) != (ssize_t)sizeof(f)) {
        return -1;
    }
    *flags = ((f.can_id & CAN_EFF_FLAG) ? DJIR_CAN_FLAG_EXTENDED : 0u) |
             ((f.can_id & CAN_RTR_FLAG) ? DJIR_CAN_FLAG_REMOTE : 0u) |
             ((f.can_id & CAN_ERR_FLAG) ? DJIR_CAN_FLAG_ERROR : 0u);
    *id = f.can_id & ((f.can_id & CAN_EFF_FLAG) ? CAN_EFF_MASK : CAN_SFF_MASK);
    *dlc = f.can_dlc > 8 ? 8u : f.can_dlc;
    memcpy(data, f.data, *dlc);
    return 1;
}

int main(int argc, char **argv)
{
    int fd;
    struct ifreq ifr;
    struct sockaddr_can addr;
    struct can_filter filter;
    djir_platform_t plat;
    djir_client_t client;
    double args[4] = {30.0, 0.0, -10.0, 1.0};
    int i;
    int rc;
    if (argc != 2 && argc != 6) {
        fprintf(stderr, "usage: %s CAN_INTERFACE [yaw roll pitch seconds]\n", argv[0]);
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
    fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (fd < 0) {
        if (errno == EAFNOSUPPORT || errno == EPROTONOSUPPORT || errno == EPERM || errno == EACCES) {
            fprintf(stderr,
                    "skip: AF_CAN is not available here (%s); SocketCAN needs a Linux kernel with can/can-raw\n",
                    strerror(errno));
            return 77;
        }
        fprintf(stderr, "error: socket(PF_CAN): %s\n", strerror(errno));
        return 1;
    }
    memset(&ifr, 0, sizeof(ifr));
    strncpy(ifr.ifr_name, argv[1], IFNAMSIZ - 1);
    if (ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
        fprintf(stderr, "error: no CAN interface %s: %s (try: ip link set %s up type can bitrate 1000000)\n", argv[1],
                strerror(errno), argv[1]);
        close(fd);
        return 1;
    }
    filter.can_id = DJIR_CAN_ID_GIMBAL_TX;
    filter.can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
    setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, &filter, sizeof(filter));
    memset(&addr, 0, sizeof(addr));
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifr.ifr_ifindex;
    if (bind(fd, (struct sockaddr *)&addr, sizeof(addr)) < 0) {
        fprintf(stderr, "error: bind %s: %s\n", argv[1], strerror(errno));
        close(fd);
        return 1;
    }
    memset(&plat, 0, sizeof(plat));
    plat.send_frame = can_send;
    plat.now_ms = now_ms;
    plat.ctx = &fd;
    plat.first_seq = session_first_seq();
    djir_client_init(&client, &plat, NULL, NULL);
    rc = run_session(&client, can_recv, &fd, args[0], args[1], args[2], args[3]);
    close(fd);
    return rc;
}

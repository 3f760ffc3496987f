/*
 * gimbal_session.h: the session both examples run, independent of the CAN adapter.
 * The adapter-specific program provides a djir_platform_t and a receive function.
 *
 *   1. read the gimbal's version (0E/09)
 *   2. read the attitude (0E/02)
 *   3. move to yaw/roll/pitch in time_for_action (0E/00, absolute) and wait for the reply
 *   4. wait for the move, read the attitude again
 */
#ifndef DJIR_GIMBAL_SESSION_H
#define DJIR_GIMBAL_SESSION_H

#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "djir.h"

/* The first SEQ of this session (djir_platform_t.first_seq), so that a late reply meant
   for the previous run cannot match this one: a free-running clock mixed with the process
   ID. On a microcontroller: a hardware RNG, a free-running timer or the unique ID. */
static uint16_t session_first_seq(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint16_t)((uint32_t)ts.tv_nsec ^ ((uint32_t)ts.tv_sec << 7) ^ ((uint32_t)getpid() * 40503u));
}

/* Wait up to timeout_ms for one frame; 1 = got one, 0 = timeout, <0 = adapter error. */
typedef int (*session_recv_fn)(void *ctx, uint32_t *id, unsigned *flags, uint8_t *data, size_t *dlc, int timeout_ms);

typedef struct {
    int done;
    djir_reply_t reply;
    uint8_t body[64];
} session_wait_t;

static void session_on_reply(void *user, const djir_reply_t *r)
{
    session_wait_t *w = (session_wait_t *)user;
    w->done = 1;
    w->reply = *r;
    if (r->body != NULL && r->body_len <= sizeof(w->body)) {
        memcpy(w->body, r->body, r->body_len);
        w->reply.body = w->body;
    } else {
        w->reply.body = NULL;
    }
}

/* Pump frames into the client until `w` completes or the adapter fails. */
static int session_wait(djir_client_t *c, session_recv_fn recv, void *ctx, session_wait_t *w)
{
    while (!w->done) {
        uint32_t id = 0;
        unsigned flags = 0;
        uint8_t data[8];
        size_t dlc = 0;
        int rc = recv(ctx, &id, &flags, data, &dlc, 5);
        if (rc < 0) {
            fprintf(stderr, "error: the CAN adapter failed while waiting for a reply\n");
            return -1;
        }
        if (rc > 0) {
            djir_client_on_frame(c, id, flags, data, dlc);
        }
        djir_client_poll(c);
    }
    if (w->reply.status != DJIR_OK) {
        fprintf(stderr, "error: 0x%02X/0x%02X: %s (is the gimbal on the bus, at 1 Mbit/s?)\n", w->reply.cmd_set,
                w->reply.cmd_id, djir_strerror(w->reply.status));
        return -1;
    }
    return 0;
}

static void session_pump_for(djir_client_t *c, session_recv_fn recv, void *ctx, uint32_t ms)
{
    uint32_t start = c->platform.now_ms(c->platform.ctx);
    while ((uint32_t)(c->platform.now_ms(c->platform.ctx) - start) < ms) {
        uint32_t id = 0;
        unsigned flags = 0;
        uint8_t data[8];
        size_t dlc = 0;
        if (recv(ctx, &id, &flags, data, &dlc, 5) > 0) {
            djir_client_on_frame(c, id, flags, data, dlc);
        }
        djir_client_poll(c);
    }
}

static int session_read_angles(djir_client_t *c, session_recv_fn recv, void *ctx, const char *label)
{
    session_wait_t w;
    djir_angles_reply_t a;
    int rc;
    memset(&w, 0, sizeof(w));
    rc = djir_client_get_angles(c, DJIR_ANGLE_QUERY_ATTITUDE, 500, session_on_reply, &w);
    if (rc < 0) {
        fprintf(stderr, "error: get_angles not sent: %s\n", djir_strerror(rc));
        return -1;
    }
    if (session_wait(c, recv, ctx, &w) != 0) {
        return -1;
    }
    if (djir_angles_reply_unpack(w.reply.body, w.reply.body_len, &a) != DJIR_OK || a.return_code != 0) {
        fprintf(stderr, "error: get_angles failed (return code 0x%02X)\n", w.reply.return_code);
        return -1;
    }
    printf("%s: yaw %.1f roll %.1f pitch %.1f degrees\n", label, djir_tenths_to_deg(a.yaw), djir_tenths_to_deg(a.roll),
           djir_tenths_to_deg(a.pitch));
    return 0;
}

static int run_session(djir_client_t *c, session_recv_fn recv, void *ctx, double yaw, double roll, double pitch,
                       double seconds)
{
    session_wait_t w;
    djir_module_version_reply_t v;
    djir_position_control_t move;
    uint8_t payload[8]; /* 0E/09: 4 bytes, 8 with has_version */
    djir_module_version_t q;
    int rc;

    /* 1. version */
    memset(&q, 0, sizeof(q));
    q.device_id = DJIR_DEVICE_ID_SDK;
    memset(&w, 0, sizeof(w));
    rc = DJIR_CLIENT_REQUEST(c, payload, module_version, DJIR_CMD_SET_GIMBAL, DJIR_CMD_MODULE_VERSION, &q, 500,
                             session_on_reply, &w);
    if (rc < 0 || session_wait(c, recv, ctx, &w) != 0) {
        return 1;
    }
    if (djir_module_version_reply_unpack(w.reply.body, w.reply.body_len, &v) != DJIR_OK) {
        fprintf(stderr, "error: module_version reply has %u bytes\n", (unsigned)w.reply.body_len);
        return 1;
    }
    printf("gimbal: device %lu version %02u.%02u.%02u.%02u (%s layout)\n", (unsigned long)v.device_id,
           (unsigned)(v.version >> 24), (unsigned)((v.version >> 16) & 255u), (unsigned)((v.version >> 8) & 255u),
           (unsigned)(v.version & 255u), w.reply.legacy ? "legacy" : "latest");

    /* 2. attitude */
    if (session_read_angles(c, recv, ctx, "before") != 0) {
        return 1;
    }

    /* 3. move (real units in, validated by the conversion helpers) */
    memset(&move, 0, sizeof(move));
    move.absolute = true;
    if (djir_deg_to_tenths(yaw, &move.yaw) != DJIR_OK || djir_deg_to_tenths(roll, &move.roll) != DJIR_OK ||
        djir_deg_to_tenths(pitch, &move.pitch) != DJIR_OK ||
        djir_seconds_to_tenths(seconds, &move.time_for_action) != DJIR_OK) {
        fprintf(stderr, "error: angles must be within -180..180 degrees and the time within 0..25.5 s\n");
        return 2;
    }
    memset(&w, 0, sizeof(w));
    rc = djir_client_position_control(c, &move, 500, session_on_reply, &w);
    if (rc < 0 || session_wait(c, recv, ctx, &w) != 0) {
        return 1;
    }
    printf("move to yaw %.1f roll %.1f pitch %.1f in %.1f s: %s\n", djir_tenths_to_deg(move.yaw),
           djir_tenths_to_deg(move.roll), djir_tenths_to_deg(move.pitch), djir_tenths_to_deg(move.time_for_action),
           w.reply.return_code == 0 ? "accepted" : "refused");
    if (w.reply.return_code != 0) {
        return 1;
    }

    /* 4. let it get there, then read again */
    session_pump_for(c, recv, ctx, (uint32_t)(move.time_for_action * 100u + 300u));
    if (session_read_angles(c, recv, ctx, "after") != 0) {
        return 1;
    }
    printf("stats: %lu replies, %lu timeouts, %lu frames of other traffic, %lu bad CRCs\n",
           (unsigned long)c->stats.replies, (unsigned long)c->stats.timeouts, (unsigned long)c->rx.foreign_frames,
           (unsigned long)(c->rx.stream.stats.bad_crc16 + c->rx.stream.stats.bad_crc32));
    return 0;
}

#endif

/*
 * djir_client.h: a gimbal client. Sequence numbers, a fixed table of pending requests with
 * timeouts against the caller's clock, callbacks for replies, timeouts and pushes, and the
 * single-sender rule (the CAN frames of two packets never interleave).
 *
 * The platform is three function pointers and a context: send one CAN frame, read a
 * monotonic millisecond clock, and (optionally) lock/unlock the bus for other threads.
 * The client never blocks, never allocates and keeps no global state.
 *
 * Typical loop (bare metal or RTOS task):
 *
 *     djir_client_t gimbal;                    // ~0.5 KiB with the defaults
 *     platform.first_seq = (uint16_t)hardware_random();   // see djir_platform_t.first_seq
 *     djir_client_init(&gimbal, &platform, on_push, NULL);
 *     djir_position_control_t move = {0, 0, 300, true, false, false, false, 20};
 *     uint8_t buf[DJIR_POSITION_CONTROL_LEN];
 *     DJIR_CLIENT_REQUEST(&gimbal, buf, position_control, DJIR_CMD_SET_GIMBAL, DJIR_CMD_POSITION_CONTROL,
 *                         &move, 500, on_reply, NULL);
 *     for (;;) {
 *         if (can_receive(&id, data, &dlc)) djir_client_on_frame(&gimbal, id, 0, data, dlc);
 *         djir_client_poll(&gimbal);           // fires timeouts
 *     }
 *
 * Threads: all calls on one client must come from one thread (or be serialised by the
 * caller), except that platform.lock/unlock, when given, are held around every packet sent
 * so that several clients (or other code) sharing one bus never interleave frames.
 * Callbacks run inside djir_client_on_frame / djir_client_poll; they may send new requests
 * (a slot is freed before its callback runs) but must not call djir_client_on_frame.
 */
#ifndef DJIR_CLIENT_H
#define DJIR_CLIENT_H

#include "djir_can.h"
#include "djir_commands.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Pending-request slots (compile-time; default 8). */
#ifndef DJIR_CLIENT_PENDING
#define DJIR_CLIENT_PENDING 8
#endif

/** Longest packet the client accepts (compile-time; default 256, enough for every reply:
 *  the longest fixed one is 23 bytes, TLV replies carry what was asked for). */
#ifndef DJIR_CLIENT_MAX_PACKET_LEN
#define DJIR_CLIENT_MAX_PACKET_LEN 256
#endif

/** Longest packet the client sends (compile-time; default 64). */
#ifndef DJIR_CLIENT_TX_MAX
#define DJIR_CLIENT_TX_MAX 64
#endif

typedef struct djir_platform {
    /** Send one classic CAN frame (11-bit id, 1..8 bytes). Return 0 on success, negative
     *  on failure. Required. */
    int (*send_frame)(void *ctx, uint32_t can_id, const uint8_t *data, uint8_t len);
    /** Monotonic milliseconds (wraps at 2^32; the client handles the wrap). Required. */
    uint32_t (*now_ms)(void *ctx);
    /** Optional (NULL): take/release the bus around the frames of one packet. */
    void (*lock)(void *ctx);
    void (*unlock)(void *ctx);
    void *ctx;
    /** CAN IDs (11-bit, 0..0x7FF); 0 means the defaults (tx 0x223, rx 0x222). */
    uint32_t tx_id;
    uint32_t rx_id;
    /** SEQ of the first request, clamped into DJIR_CLIENT_SEQ_FIRST..DJIR_CLIENT_SEQ_LAST
     *  (so 0 means 0x0003, the sequence DJI's demo starts with). Every session that starts
     *  at the same SEQ can be handed a late reply meant for the session before it (a
     *  reset, a reboot, a second program on the bus): seed it per session from a hardware
     *  RNG, a free-running timer or counter read at start-up, or the MCU's unique ID mixed
     *  with a boot counter. */
    uint16_t first_seq;
} djir_platform_t;

/** SEQ range the client uses, as DJI's demo does: first_seq is clamped into it and the
 *  counter wraps from DJIR_CLIENT_SEQ_LAST back to DJIR_CLIENT_SEQ_FIRST. */
#define DJIR_CLIENT_SEQ_FIRST 0x0003u
#define DJIR_CLIENT_SEQ_LAST 0xFFFDu

/** What a reply callback receives. */
typedef struct djir_reply {
    int status; /**< DJIR_OK (a reply), DJIR_E_TIMEOUT or DJIR_E_CANCELLED */
    uint16_t seq;
    uint8_t cmd_set; /**< of the request */
    uint8_t cmd_id;
    uint8_t legacy;      /**< 1: the reply used the legacy layout (body only) */
    uint8_t return_code; /**< body[0] (0 when status is not DJIR_OK) */
    const uint8_t *body; /**< reply body starting with the return code; NULL unless DJIR_OK */
    size_t body_len;     /**< unpack it with the matching djir_*_reply_unpack */
} djir_reply_t;

typedef void (*djir_reply_fn)(void *user, const djir_reply_t *reply);

/** A push or command frame from the gimbal side (0E/08 parameter push, 0E/10 auto-tune
 *  status, ...): CmdSet/CmdID and the payload after them (borrowed for the call). */
typedef void (*djir_push_fn)(void *user, uint8_t cmd_set, uint8_t cmd_id, const uint8_t *payload, size_t len);

typedef struct djir_client_stats {
    uint32_t replies;     /**< replies matched to a pending request */
    uint32_t unmatched;   /**< replies with no pending request (late, duplicate, foreign) */
    uint32_t pushes;      /**< pushes / gimbal-side commands delivered */
    uint32_t timeouts;    /**< requests that timed out */
    uint32_t send_errors; /**< sends refused by the platform */
    uint32_t undecodable; /**< well-framed packets too short or encrypted */
} djir_client_stats_t;

typedef struct djir_pending {
    djir_reply_fn cb;
    void *user;
    uint32_t deadline;
    uint16_t seq;
    uint8_t cmd_set;
    uint8_t cmd_id;
    uint8_t used;
} djir_pending_t;

/** One gimbal connection. Caller-owned; treat the members as read-only, and do not copy
 *  it after djir_client_init (its reassembler points into rx_buf). The receive side is a
 *  djir_can_rx_t: rx.foreign_frames counts frames of other traffic (other IDs, extended,
 *  remote, error frames, DLC above 8), rx.stream.stats the reassembler's counters. */
typedef struct djir_client {
    djir_platform_t platform;
    djir_push_fn on_push;
    void *push_user;
    djir_can_rx_t rx;
    djir_client_stats_t stats;
    djir_pending_t pending[DJIR_CLIENT_PENDING];
    uint16_t next_seq;
    uint8_t sending; /**< single-sender guard */
    uint8_t rx_buf[DJIR_CLIENT_MAX_PACKET_LEN];
} djir_client_t;

/**
 * Initialise `c` with a copy of *platform and the optional push callback (on_push may be
 * NULL); the first request gets platform->first_seq (clamped). Returns DJIR_OK,
 * DJIR_E_ARG (NULL c/platform, or send_frame/now_ms missing) or DJIR_E_RANGE (tx_id or
 * rx_id above 0x7FF). Cost: O(DJIR_CLIENT_PENDING).
 */
int djir_client_init(djir_client_t *c, const djir_platform_t *platform, djir_push_fn on_push, void *push_user);

/**
 * Send a command: frame CmdSet, CmdID, payload with the next SEQ and send it as CAN frames,
 * all under the single-sender rule. cmd_type: DJIR_CMD_TYPE_REPLY_REQUIRED (a pending slot
 * is taken, and on_reply is called exactly once: with the reply, or DJIR_E_TIMEOUT after
 * timeout_ms) or DJIR_CMD_TYPE_NO_REPLY (fire and forget; on_reply must be NULL).
 * Returns the SEQ used (0..65535) or: DJIR_E_ARG (NULL c, payload NULL with len > 0, a
 * reply frame type, on_reply missing/present against cmd_type), DJIR_E_NOSPACE (packet
 * longer than DJIR_CLIENT_TX_MAX), DJIR_E_FULL (no free slot; nothing sent), DJIR_E_BUSY
 * (called while another packet is being sent, e.g. from send_frame), DJIR_E_SEND (the
 * platform refused a frame: if it was not the first, the gimbal sees a truncated packet,
 * which its CRCs reject; no slot is kept). Cost: O(len + DJIR_CLIENT_PENDING).
 */
int djir_client_send(djir_client_t *c, uint8_t cmd_set, uint8_t cmd_id, const uint8_t *payload, size_t len,
                     uint8_t cmd_type, uint32_t timeout_ms, djir_reply_fn on_reply, void *user);

/**
 * Send a typed command that wants a reply (DJIR_CMD_TYPE_REPLY_REQUIRED): `packed` is what
 * the command's djir_*_pack function returned for payload, i.e. its length or a negative
 * error code, which is returned as is (nothing sent). Packing and sending thus chain in one
 * expression; DJIR_CLIENT_REQUEST writes it for you. Otherwise exactly djir_client_send.
 * Returns the SEQ or an error. Cost: as djir_client_send.
 */
int djir_client_request(djir_client_t *c, uint8_t cmd_set, uint8_t cmd_id, const uint8_t *payload, int packed,
                        uint32_t timeout_ms, djir_reply_fn on_reply, void *user);

/**
 * Pack *m with djir_<name>_pack into the caller's array `buf` (sized with the command's
 * DJIR_*_LEN) and send it with a reply required; evaluates to the SEQ or an error code:
 *
 *     uint8_t buf[DJIR_SET_ANGLE_LIMITS_LEN];
 *     int seq = DJIR_CLIENT_REQUEST(&gimbal, buf, set_angle_limits, DJIR_CMD_SET_GIMBAL,
 *                                   DJIR_CMD_SET_ANGLE_LIMITS, &limits, 500, on_reply, NULL);
 *
 * The pack function's parameter type checks m's type. `buf` must be an array (sizeof).
 */
#define DJIR_CLIENT_REQUEST(c, buf, name, cmd_set, cmd_id, m, timeout_ms, on_reply, user)                              \
    djir_client_request((c), (cmd_set), (cmd_id), (buf), djir_##name##_pack((m), (buf), sizeof(buf), NULL),            \
                        (timeout_ms), (on_reply), (user))

/* Shorthands for the four most common requests (kept for source compatibility; each is
   DJIR_CLIENT_REQUEST with its command). */
/** 0E/00 (the reply body is a return code: djir_status_reply_unpack). */
int djir_client_position_control(djir_client_t *c, const djir_position_control_t *m, uint32_t timeout_ms,
                                 djir_reply_fn on_reply, void *user);
/** 0E/01. */
int djir_client_speed_control(djir_client_t *c, const djir_speed_control_t *m, uint32_t timeout_ms,
                              djir_reply_fn on_reply, void *user);
/** 0E/02 (unpack the body with djir_angles_reply_unpack). */
int djir_client_get_angles(djir_client_t *c, uint8_t query, uint32_t timeout_ms, djir_reply_fn on_reply, void *user);
/** 0E/07. */
int djir_client_set_push(djir_client_t *c, uint8_t action, uint32_t timeout_ms, djir_reply_fn on_reply, void *user);

/**
 * Feed one received CAN frame (through c->rx, djir_can_rx_feed: frames that are not ours
 * are counted in c->rx.foreign_frames).
 * Completed packets are dispatched: a reply (CmdType bit 5) to the pending request with
 * its SEQ (and, in the latest layout, the same CmdSet/CmdID), others counted as unmatched;
 * a command frame from the gimbal to on_push. Never fails on bus input.
 * Cost: O(dlc + DJIR_CLIENT_PENDING) plus a CRC32 pass per completed packet.
 */
void djir_client_on_frame(djir_client_t *c, uint32_t can_id, unsigned flags, const uint8_t *data, size_t dlc);

/** Fire DJIR_E_TIMEOUT callbacks for requests past their deadline. Call it regularly (e.g.
 *  every millisecond or every loop). Cost: O(DJIR_CLIENT_PENDING). */
void djir_client_poll(djir_client_t *c);

/** Call every pending callback with DJIR_E_CANCELLED and free all slots. */
void djir_client_cancel_all(djir_client_t *c);

/** Requests in flight. Cost: O(DJIR_CLIENT_PENDING). */
size_t djir_client_pending(const djir_client_t *c);

#ifdef __cplusplus
}
#endif
#endif /* DJIR_CLIENT_H */

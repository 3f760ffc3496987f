/* djir_client.c: the gimbal client (see djir_client.h). */
#include "djir_client.h"

#include <string.h>

#include "djir_can.h"
#include "djir_message.h"
#include "djir_packet.h"

/* DJI's demo keeps SEQ in 0x0003..0xFFFD. */
#define SEQ_FIRST DJIR_CLIENT_SEQ_FIRST
#define SEQ_LAST DJIR_CLIENT_SEQ_LAST

int djir_client_init(djir_client_t *c, const djir_platform_t *platform, djir_push_fn on_push, void *push_user)
{
    if (c == NULL || platform == NULL || platform->send_frame == NULL || platform->now_ms == NULL) {
        return DJIR_E_ARG;
    }
    if (platform->tx_id > 0x7FFu || platform->rx_id > 0x7FFu) {
        return DJIR_E_RANGE;
    }
    memset(c, 0, sizeof(*c));
    c->platform = *platform;
    if (c->platform.tx_id == 0u) {
        c->platform.tx_id = DJIR_CAN_ID_HOST_TX;
    }
    if (c->platform.rx_id == 0u) {
        c->platform.rx_id = DJIR_CAN_ID_GIMBAL_TX;
    }
    c->on_push = on_push;
    c->push_user = push_user;
    c->next_seq = platform->first_seq < SEQ_FIRST  ? (uint16_t)SEQ_FIRST
                  : platform->first_seq > SEQ_LAST ? (uint16_t)SEQ_LAST
                                                   : platform->first_seq;
    return djir_can_rx_init(&c->rx, c->platform.rx_id, c->rx_buf, (uint16_t)DJIR_CLIENT_MAX_PACKET_LEN);
}

static int seq_in_use(const djir_client_t *c, uint16_t seq)
{
    size_t i;
    for (i = 0; i < DJIR_CLIENT_PENDING; i++) {
        if (c->pending[i].used && c->pending[i].seq == seq) {
            return 1;
        }
    }
    return 0;
}

static uint16_t take_seq(djir_client_t *c)
{
    uint16_t seq;
    do {
        seq = c->next_seq;
        c->next_seq = (uint16_t)(seq >= SEQ_LAST ? SEQ_FIRST : seq + 1u);
    } while (seq_in_use(c, seq));
    return seq;
}

int djir_client_send(djir_client_t *c, uint8_t cmd_set, uint8_t cmd_id, const uint8_t *payload, size_t len,
                     uint8_t cmd_type, uint32_t timeout_ms, djir_reply_fn on_reply, void *user)
{
    uint8_t pkt[DJIR_CLIENT_TX_MAX];
    djir_packet_t p;
    djir_pending_t *slot = NULL;
    size_t i;
    int total;
    int rc = DJIR_OK;
    int wants_reply;
    if (c == NULL || (payload == NULL && len > 0u) || (cmd_type & DJIR_CMD_TYPE_REPLY_FRAME) != 0u) {
        return DJIR_E_ARG;
    }
    wants_reply = (cmd_type & 0x1Fu) != 0u;
    if ((wants_reply && on_reply == NULL) || (!wants_reply && on_reply != NULL)) {
        return DJIR_E_ARG;
    }
    if (DJIR_PACKET_SIZE(len + 2u) > sizeof(pkt)) {
        return DJIR_E_NOSPACE;
    }
    if (c->sending) {
        return DJIR_E_BUSY;
    }
    if (wants_reply) {
        for (i = 0; i < DJIR_CLIENT_PENDING; i++) {
            if (!c->pending[i].used) {
                slot = &c->pending[i];
                break;
            }
        }
        if (slot == NULL) {
            return DJIR_E_FULL;
        }
    }
    memset(&p, 0, sizeof(p));
    p.seq = take_seq(c);
    p.cmd_type = cmd_type;
    pkt[DJIR_HEADER_LEN] = cmd_set;
    pkt[DJIR_HEADER_LEN + 1u] = cmd_id;
    if (len > 0u) {
        memcpy(pkt + DJIR_HEADER_LEN + 2u, payload, len);
    }
    total = djir_packet_encode_in_place(&p, (uint16_t)(len + 2u), pkt, sizeof(pkt));
    if (total < 0) {
        return total;
    }
    c->sending = 1;
    if (c->platform.lock != NULL) {
        c->platform.lock(c->platform.ctx);
    }
    for (i = 0; i < DJIR_CAN_FRAME_COUNT(total); i++) {
        const uint8_t *frame = NULL;
        uint8_t n = djir_can_frame(pkt, (size_t)total, i, &frame);
        if (c->platform.send_frame(c->platform.ctx, c->platform.tx_id, frame, n) < 0) {
            rc = DJIR_E_SEND;
            break;
        }
    }
    if (c->platform.unlock != NULL) {
        c->platform.unlock(c->platform.ctx);
    }
    c->sending = 0;
    if (rc != DJIR_OK) {
        c->stats.send_errors++;
        return rc;
    }
    if (slot != NULL) {
        slot->used = 1;
        slot->seq = p.seq;
        slot->cmd_set = cmd_set;
        slot->cmd_id = cmd_id;
        slot->cb = on_reply;
        slot->user = user;
        slot->deadline = c->platform.now_ms(c->platform.ctx) + timeout_ms;
    }
    return (int)p.seq;
}

int djir_client_request(djir_client_t *c, uint8_t cmd_set, uint8_t cmd_id, const uint8_t *payload, int packed,
                        uint32_t timeout_ms, djir_reply_fn on_reply, void *user)
{
    if (packed < 0) {
        return packed; /* the pack function's error: nothing to send */
    }
    return djir_client_send(c, cmd_set, cmd_id, payload, (size_t)packed, DJIR_CMD_TYPE_REPLY_REQUIRED, timeout_ms,
                            on_reply, user);
}

int djir_client_position_control(djir_client_t *c, const djir_position_control_t *m, uint32_t timeout_ms,
                                 djir_reply_fn on_reply, void *user)
{
    uint8_t buf[DJIR_POSITION_CONTROL_LEN];
    return DJIR_CLIENT_REQUEST(c, buf, position_control, DJIR_CMD_SET_GIMBAL, DJIR_CMD_POSITION_CONTROL, m, timeout_ms,
                               on_reply, user);
}

int djir_client_speed_control(djir_client_t *c, const djir_speed_control_t *m, uint32_t timeout_ms,
                              djir_reply_fn on_reply, void *user)
{
    uint8_t buf[DJIR_SPEED_CONTROL_LEN];
    return DJIR_CLIENT_REQUEST(c, buf, speed_control, DJIR_CMD_SET_GIMBAL, DJIR_CMD_SPEED_CONTROL, m, timeout_ms,
                               on_reply, user);
}

int djir_client_get_angles(djir_client_t *c, uint8_t query, uint32_t timeout_ms, djir_reply_fn on_reply, void *user)
{
    uint8_t buf[DJIR_GET_ANGLES_LEN];
    djir_get_angles_t m;
    m.query = query;
    return DJIR_CLIENT_REQUEST(c, buf, get_angles, DJIR_CMD_SET_GIMBAL, DJIR_CMD_GET_ANGLES, &m, timeout_ms, on_reply,
                               user);
}

int djir_client_set_push(djir_client_t *c, uint8_t action, uint32_t timeout_ms, djir_reply_fn on_reply, void *user)
{
    uint8_t buf[DJIR_SET_PUSH_LEN];
    djir_set_push_t m;
    m.action = action;
    return DJIR_CLIENT_REQUEST(c, buf, set_push, DJIR_CMD_SET_GIMBAL, DJIR_CMD_SET_PUSH, &m, timeout_ms, on_reply,
                               user);
}

static void finish(djir_pending_t *slot, djir_reply_t *r)
{
    djir_reply_fn cb = slot->cb;
    void *user = slot->user;
    r->seq = slot->seq;
    r->cmd_set = slot->cmd_set;
    r->cmd_id = slot->cmd_id;
    slot->used = 0; /* freed before the callback, which may send again */
    cb(user, r);
}

static void dispatch(djir_client_t *c, const djir_packet_t *p)
{
    size_t i;
    if (p->enc != 0u) {
        c->stats.undecodable++;
        return;
    }
    if (DJIR_PACKET_IS_REPLY(p)) {
        int latest = djir_reply_layout(p->data, p->data_len) == DJIR_LAYOUT_LATEST;
        for (i = 0; i < DJIR_CLIENT_PENDING; i++) {
            djir_pending_t *slot = &c->pending[i];
            if (slot->used && slot->seq == p->seq &&
                (!latest || (p->data[0] == slot->cmd_set && p->data[1] == slot->cmd_id))) {
                djir_reply_t r;
                memset(&r, 0, sizeof(r));
                r.status = DJIR_OK;
                r.legacy = (uint8_t)(latest ? 0u : 1u);
                r.body = latest ? p->data + 2 : p->data;
                r.body_len = latest ? (size_t)p->data_len - 2u : p->data_len;
                r.return_code = r.body_len > 0u ? r.body[0] : 0u;
                c->stats.replies++;
                finish(slot, &r);
                return;
            }
        }
        c->stats.unmatched++;
        return;
    }
    if (p->data_len < 2u) {
        c->stats.undecodable++;
        return;
    }
    c->stats.pushes++;
    if (c->on_push != NULL) {
        c->on_push(c->push_user, p->data[0], p->data[1], p->data + 2, (size_t)p->data_len - 2u);
    }
}

void djir_client_on_frame(djir_client_t *c, uint32_t can_id, unsigned flags, const uint8_t *data, size_t dlc)
{
    djir_stream_event_t ev;
    if (c == NULL) {
        return;
    }
    for (;;) {
        /* djir_can_rx_feed decides what is ours (and counts the rest), then reassembles;
           it is called again with the rest of the frame after each event. */
        size_t n = djir_can_rx_feed(&c->rx, can_id, flags, data, dlc, &ev);
        if (ev.kind == DJIR_EV_NONE) {
            break; /* all consumed (or not ours) */
        }
        if (n > 0u) {
            data += n;
            dlc -= n;
        }
        if (ev.kind == DJIR_EV_PACKET) {
            dispatch(c, &ev.packet);
        }
    }
}

void djir_client_poll(djir_client_t *c)
{
    uint32_t now;
    size_t i;
    if (c == NULL) {
        return;
    }
    now = c->platform.now_ms(c->platform.ctx);
    for (i = 0; i < DJIR_CLIENT_PENDING; i++) {
        djir_pending_t *slot = &c->pending[i];
        if (slot->used && (int32_t)(now - slot->deadline) >= 0) {
            djir_reply_t r;
            memset(&r, 0, sizeof(r));
            r.status = DJIR_E_TIMEOUT;
            c->stats.timeouts++;
            finish(slot, &r);
        }
    }
}

void djir_client_cancel_all(djir_client_t *c)
{
    size_t i;
    if (c == NULL) {
        return;
    }
    for (i = 0; i < DJIR_CLIENT_PENDING; i++) {
        if (c->pending[i].used) {
            djir_reply_t r;
            memset(&r, 0, sizeof(r));
            r.status = DJIR_E_CANCELLED;
            finish(&c->pending[i], &r);
        }
    }
}

size_t djir_client_pending(const djir_client_t *c)
{
    size_t i;
    size_t n = 0;
    if (c == NULL) {
        return 0;
    }
    for (i = 0; i < DJIR_CLIENT_PENDING; i++) {
        n += c->pending[i].used ? 1u : 0u;
    }
    return n;
}

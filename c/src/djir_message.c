/* djir_message.c: registry and packet-to-message decoding (see djir_message.h). */
#include "djir_message.h"

#include <string.h>

#define R DJIR_REG_HAS_REPLY
#define P DJIR_REG_PUSH

/* <codegen:registry> generated from protocol/spec.py by python/tools/codegen.py (make gen); do not edit */
/* clang-format off */
static const djir_registry_entry_t gimbal_entries[] = {
    {0x0E, 0x00, R, "position_control"},
    {0x0E, 0x01, R, "speed_control"},
    {0x0E, 0x02, R, "get_angles"},
    {0x0E, 0x03, R, "set_angle_limits"},
    {0x0E, 0x04, R, "get_angle_limits"},
    {0x0E, 0x05, R, "set_motor_stiffness"},
    {0x0E, 0x06, R, "get_motor_stiffness"},
    {0x0E, 0x07, R, "set_push"},
    {0x0E, 0x08, P, "parameter_push"},
    {0x0E, 0x09, R, "module_version"},
    {0x0E, 0x0A, 0, "external_control"},
    {0x0E, 0x0B, R, "get_user_params"},
    {0x0E, 0x0C, R, "set_user_params"},
    {0x0E, 0x0D, R, "set_operating_mode"},
    {0x0E, 0x0E, R, "recenter_selfie_follow"},
    {0x0E, 0x0F, R, "auto_tune"},
    {0x0E, 0x10, P, "auto_tune_status"},
    {0x0E, 0x11, R, "active_track"},
    {0x0E, 0x12, R, "focus_motor"},
};

static const djir_registry_entry_t camera_entries[] = {
    {0x0D, 0x00, R, "camera_control"},
    {0x0D, 0x01, R, "camera_status"},
};
/* clang-format on */
/* </codegen:registry> */

#undef R
#undef P

const djir_registry_entry_t *djir_registry_lookup(uint8_t cmd_set, uint8_t cmd_id)
{
    if (cmd_set == DJIR_CMD_SET_GIMBAL && cmd_id < sizeof(gimbal_entries) / sizeof(gimbal_entries[0])) {
        return &gimbal_entries[cmd_id];
    }
    if (cmd_set == DJIR_CMD_SET_CAMERA && cmd_id < sizeof(camera_entries) / sizeof(camera_entries[0])) {
        return &camera_entries[cmd_id];
    }
    return NULL;
}

int djir_is_cmd_set(uint8_t b)
{
    return b == DJIR_CMD_SET_GIMBAL || b == DJIR_CMD_SET_CAMERA;
}

djir_layout_t djir_reply_layout(const uint8_t *data, size_t len)
{
    return (data != NULL && len >= 2u && djir_is_cmd_set(data[0])) ? DJIR_LAYOUT_LATEST : DJIR_LAYOUT_LEGACY;
}

/* <codegen:switches> generated from protocol/spec.py by python/tools/codegen.py (make gen); do not edit */
/* clang-format off */
/* (CmdSet << 8 | CmdID) of a command to its unpack function and union member. */
static int decode_command_switch(unsigned key, const uint8_t *p, size_t len, djir_message_t *msg)
{
    switch (key) {
    case 0x0E00u:
        msg->type = DJIR_MSG_POSITION_CONTROL;
        return djir_position_control_unpack(p, len, &msg->u.position_control);
    case 0x0E01u:
        msg->type = DJIR_MSG_SPEED_CONTROL;
        return djir_speed_control_unpack(p, len, &msg->u.speed_control);
    case 0x0E02u:
        msg->type = DJIR_MSG_GET_ANGLES;
        return djir_get_angles_unpack(p, len, &msg->u.get_angles);
    case 0x0E03u:
        msg->type = DJIR_MSG_SET_ANGLE_LIMITS;
        return djir_set_angle_limits_unpack(p, len, &msg->u.set_angle_limits);
    case 0x0E04u:
        msg->type = DJIR_MSG_GET_ANGLE_LIMITS;
        return djir_get_angle_limits_unpack(p, len, &msg->u.get_angle_limits);
    case 0x0E05u:
        msg->type = DJIR_MSG_SET_MOTOR_STIFFNESS;
        return djir_set_motor_stiffness_unpack(p, len, &msg->u.set_motor_stiffness);
    case 0x0E06u:
        msg->type = DJIR_MSG_GET_MOTOR_STIFFNESS;
        return djir_get_motor_stiffness_unpack(p, len, &msg->u.get_motor_stiffness);
    case 0x0E07u:
        msg->type = DJIR_MSG_SET_PUSH;
        return djir_set_push_unpack(p, len, &msg->u.set_push);
    case 0x0E08u:
        msg->type = DJIR_MSG_PARAMETER_PUSH;
        return djir_parameter_push_unpack(p, len, &msg->u.parameter_push);
    case 0x0E09u:
        msg->type = DJIR_MSG_MODULE_VERSION;
        return djir_module_version_unpack(p, len, &msg->u.module_version);
    case 0x0E0Au:
        msg->type = DJIR_MSG_EXTERNAL_CONTROL;
        return djir_external_control_unpack(p, len, &msg->u.external_control);
    case 0x0E0Bu:
        msg->type = DJIR_MSG_GET_USER_PARAMS;
        return djir_get_user_params_unpack(p, len, &msg->u.get_user_params);
    case 0x0E0Cu:
        msg->type = DJIR_MSG_SET_USER_PARAMS;
        return djir_set_user_params_unpack(p, len, &msg->u.set_user_params);
    case 0x0E0Du:
        msg->type = DJIR_MSG_SET_OPERATING_MODE;
        return djir_set_operating_mode_unpack(p, len, &msg->u.set_operating_mode);
    case 0x0E0Eu:
        msg->type = DJIR_MSG_RECENTER_SELFIE_FOLLOW;
        return djir_recenter_selfie_follow_unpack(p, len, &msg->u.recenter_selfie_follow);
    case 0x0E0Fu:
        msg->type = DJIR_MSG_AUTO_TUNE;
        return djir_auto_tune_unpack(p, len, &msg->u.auto_tune);
    case 0x0E10u:
        msg->type = DJIR_MSG_AUTO_TUNE_STATUS;
        return djir_auto_tune_status_unpack(p, len, &msg->u.auto_tune_status);
    case 0x0E11u:
        msg->type = DJIR_MSG_ACTIVE_TRACK;
        return djir_active_track_unpack(p, len, &msg->u.active_track);
    case 0x0E12u:
        msg->type = DJIR_MSG_FOCUS_MOTOR;
        return djir_focus_motor_unpack(p, len, &msg->u.focus_motor);
    case 0x0D00u:
        msg->type = DJIR_MSG_CAMERA_CONTROL;
        return djir_camera_control_unpack(p, len, &msg->u.camera_control);
    case 0x0D01u:
        msg->type = DJIR_MSG_GET_CAMERA_STATUS;
        return djir_get_camera_status_unpack(p, len, &msg->u.get_camera_status);
    default: return DJIR_E_UNKNOWN;
    }
}

/* A reply body to its unpack function and union member (registered commands only). */
static int decode_reply_switch(unsigned key, const uint8_t *p, size_t len, djir_message_t *msg)
{
    switch (key) {
    case 0x0E02u:
        msg->type = DJIR_MSG_ANGLES_REPLY;
        return djir_angles_reply_unpack(p, len, &msg->u.angles_reply);
    case 0x0E04u:
        msg->type = DJIR_MSG_ANGLE_LIMITS_REPLY;
        return djir_angle_limits_reply_unpack(p, len, &msg->u.angle_limits_reply);
    case 0x0E06u:
        msg->type = DJIR_MSG_MOTOR_STIFFNESS_REPLY;
        return djir_motor_stiffness_reply_unpack(p, len, &msg->u.motor_stiffness_reply);
    case 0x0E09u:
        msg->type = DJIR_MSG_MODULE_VERSION_REPLY;
        return djir_module_version_reply_unpack(p, len, &msg->u.module_version_reply);
    case 0x0E0Bu:
        msg->type = DJIR_MSG_USER_PARAMS_REPLY;
        return djir_user_params_reply_unpack(p, len, &msg->u.user_params_reply);
    case 0x0E0Cu:
        msg->type = DJIR_MSG_USER_PARAMS_REPLY;
        return djir_user_params_reply_unpack(p, len, &msg->u.user_params_reply);
    case 0x0E12u:
        msg->type = DJIR_MSG_FOCUS_REPLY;
        return djir_focus_reply_unpack(p, len, &msg->u.focus_reply);
    case 0x0D01u:
        msg->type = DJIR_MSG_CAMERA_STATUS_REPLY;
        return djir_camera_status_reply_unpack(p, len, &msg->u.camera_status_reply);
    default:
        msg->type = DJIR_MSG_STATUS_REPLY;
        return djir_status_reply_unpack(p, len, &msg->u.status_reply);
    }
}
/* clang-format on */
/* </codegen:switches> */

int djir_decode_command(uint8_t cmd_set, uint8_t cmd_id, const uint8_t *p, size_t len, djir_message_t *msg)
{
    int rc;
    if (msg == NULL || (p == NULL && len > 0u)) {
        return DJIR_E_ARG;
    }
    msg->type = DJIR_MSG_NONE;
    rc = decode_command_switch((unsigned)cmd_set << 8 | cmd_id, p, len, msg);
    if (rc != DJIR_OK) {
        msg->type = DJIR_MSG_NONE;
    }
    return rc;
}

int djir_decode_reply(uint8_t cmd_set, uint8_t cmd_id, const uint8_t *p, size_t len, djir_message_t *msg)
{
    const djir_registry_entry_t *e;
    int rc;
    if (msg == NULL || (p == NULL && len > 0u)) {
        return DJIR_E_ARG;
    }
    msg->type = DJIR_MSG_NONE;
    e = djir_registry_lookup(cmd_set, cmd_id);
    if (e == NULL) {
        return DJIR_E_UNKNOWN;
    }
    if ((e->flags & DJIR_REG_HAS_REPLY) == 0u) {
        return DJIR_E_VALUE;
    }
    rc = decode_reply_switch((unsigned)cmd_set << 8 | cmd_id, p, len, msg);
    if (rc != DJIR_OK && len > 0u && p[0] != DJIR_RETURN_SUCCESS) {
        /* A failed reply may be cut short: only its return code counts. */
        msg->type = DJIR_MSG_STATUS_REPLY;
        msg->u.status_reply.return_code = p[0];
        return DJIR_OK;
    }
    if (rc != DJIR_OK) {
        msg->type = DJIR_MSG_NONE;
    }
    return rc;
}

int djir_decode(const djir_packet_t *p, const djir_request_t *request, djir_decoded_t *out)
{
    const uint8_t *data;
    size_t len;
    int rc;
    if (p == NULL || out == NULL || (p->data == NULL && p->data_len > 0u)) {
        return DJIR_E_ARG;
    }
    memset(out, 0, sizeof(*out));
    data = p->data;
    len = p->data_len;
    out->payload = data;
    out->payload_len = len;
    if (p->enc != 0u) {
        out->status = DJIR_DECODE_ENCRYPTED;
        return DJIR_OK;
    }
    if (DJIR_PACKET_IS_REPLY(p)) {
        out->layout = djir_reply_layout(data, len);
        if (out->layout == DJIR_LAYOUT_LATEST) {
            out->cmd_set = data[0];
            out->cmd_id = data[1];
            out->payload = data + 2;
            out->payload_len = len - 2u;
        } else if (request != NULL && request->known) {
            out->cmd_set = request->cmd_set;
            out->cmd_id = request->cmd_id;
        } else {
            out->status = DJIR_DECODE_UNPAIRED_REPLY;
            return DJIR_OK;
        }
    } else {
        if (len < 2u) {
            out->status = DJIR_DECODE_BAD_PAYLOAD;
            return DJIR_OK;
        }
        out->cmd_set = data[0];
        out->cmd_id = data[1];
        out->payload = data + 2;
        out->payload_len = len - 2u;
    }
    out->has_cmd = 1;
    out->entry = djir_registry_lookup(out->cmd_set, out->cmd_id);
    if (out->entry == NULL) {
        out->status = DJIR_DECODE_UNKNOWN_COMMAND;
        return DJIR_OK;
    }
    if (DJIR_PACKET_IS_REPLY(p)) {
        rc = djir_decode_reply(out->cmd_set, out->cmd_id, out->payload, out->payload_len, &out->msg);
    } else {
        rc = djir_decode_command(out->cmd_set, out->cmd_id, out->payload, out->payload_len, &out->msg);
    }
    out->status = rc == DJIR_OK ? DJIR_DECODE_OK : DJIR_DECODE_BAD_PAYLOAD;
    return DJIR_OK;
}

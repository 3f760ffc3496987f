/* djir_message.c: registry and packet-to-message decoding (see djir_message.h). */
#include "djir_message.h"

#include <string.h>

#define R DJIR_REG_HAS_REPLY
#define P DJIR_REG_PUSH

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

int djir_decode_command(uint8_t cmd_set, uint8_t cmd_id, const uint8_t *p, size_t len, djir_message_t *msg)
{
    int rc;
    if (msg == NULL || (p == NULL && len > 0u)) {
        return DJIR_E_ARG;
    }
    msg->type = DJIR_MSG_NONE;
    if (cmd_set == DJIR_CMD_SET_CAMERA) {
        switch (cmd_id) {
        case DJIR_CMD_CAMERA_CONTROL:
            rc = djir_camera_control_unpack(p, len, &msg->u.camera_control);
            msg->type = DJIR_MSG_CAMERA_CONTROL;
            break;
        case DJIR_CMD_CAMERA_STATUS:
            rc = djir_get_camera_status_unpack(p, len, &msg->u.get_camera_status);
            msg->type = DJIR_MSG_GET_CAMERA_STATUS;
            break;
        default:
            return DJIR_E_UNKNOWN;
        }
    } else if (cmd_set == DJIR_CMD_SET_GIMBAL) {
        switch (cmd_id) {
#define CASE(ID, T, FN, MEMBER)                                                                                \
    case ID:                                                                                                   \
        rc = FN(p, len, &msg->u.MEMBER);                                                                       \
        msg->type = T;                                                                                         \
        break;
            CASE(DJIR_CMD_POSITION_CONTROL, DJIR_MSG_POSITION_CONTROL, djir_position_control_unpack, position_control)
            CASE(DJIR_CMD_SPEED_CONTROL, DJIR_MSG_SPEED_CONTROL, djir_speed_control_unpack, speed_control)
            CASE(DJIR_CMD_GET_ANGLES, DJIR_MSG_GET_ANGLES, djir_get_angles_unpack, get_angles)
            CASE(DJIR_CMD_SET_ANGLE_LIMITS, DJIR_MSG_SET_ANGLE_LIMITS, djir_set_angle_limits_unpack, set_angle_limits)
            CASE(DJIR_CMD_GET_ANGLE_LIMITS, DJIR_MSG_GET_ANGLE_LIMITS, djir_get_angle_limits_unpack, get_angle_limits)
            CASE(DJIR_CMD_SET_MOTOR_STIFFNESS, DJIR_MSG_SET_MOTOR_STIFFNESS, djir_set_motor_stiffness_unpack,
                 set_motor_stiffness)
            CASE(DJIR_CMD_GET_MOTOR_STIFFNESS, DJIR_MSG_GET_MOTOR_STIFFNESS, djir_get_motor_stiffness_unpack,
                 get_motor_stiffness)
            CASE(DJIR_CMD_SET_PUSH, DJIR_MSG_SET_PUSH, djir_set_push_unpack, set_push)
            CASE(DJIR_CMD_PARAMETER_PUSH, DJIR_MSG_PARAMETER_PUSH, djir_parameter_push_unpack, parameter_push)
            CASE(DJIR_CMD_MODULE_VERSION, DJIR_MSG_MODULE_VERSION, djir_module_version_unpack, module_version)
            CASE(DJIR_CMD_EXTERNAL_CONTROL, DJIR_MSG_EXTERNAL_CONTROL, djir_external_control_unpack, external_control)
            CASE(DJIR_CMD_GET_USER_PARAMS, DJIR_MSG_GET_USER_PARAMS, djir_get_user_params_unpack, get_user_params)
            CASE(DJIR_CMD_SET_USER_PARAMS, DJIR_MSG_SET_USER_PARAMS, djir_set_user_params_unpack, set_user_params)
            CASE(DJIR_CMD_SET_OPERATING_MODE, DJIR_MSG_SET_OPERATING_MODE, djir_set_operating_mode_unpack,
                 set_operating_mode)
            CASE(DJIR_CMD_RECENTER_SELFIE_FOLLOW, DJIR_MSG_RECENTER_SELFIE_FOLLOW, djir_recenter_selfie_follow_unpack,
                 recenter_selfie_follow)
            CASE(DJIR_CMD_AUTO_TUNE, DJIR_MSG_AUTO_TUNE, djir_auto_tune_unpack, auto_tune)
            CASE(DJIR_CMD_AUTO_TUNE_STATUS, DJIR_MSG_AUTO_TUNE_STATUS, djir_auto_tune_status_unpack, auto_tune_status)
            CASE(DJIR_CMD_ACTIVE_TRACK, DJIR_MSG_ACTIVE_TRACK, djir_active_track_unpack, active_track)
            CASE(DJIR_CMD_FOCUS_MOTOR, DJIR_MSG_FOCUS_MOTOR, djir_focus_motor_unpack, focus_motor)
        default:
            return DJIR_E_UNKNOWN;
        }
    } else {
        return DJIR_E_UNKNOWN;
    }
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
    if (cmd_set == DJIR_CMD_SET_CAMERA && cmd_id == DJIR_CMD_CAMERA_STATUS) {
        rc = djir_camera_status_reply_unpack(p, len, &msg->u.camera_status_reply);
        msg->type = DJIR_MSG_CAMERA_STATUS_REPLY;
    } else if (cmd_set == DJIR_CMD_SET_CAMERA) {
        rc = djir_status_reply_unpack(p, len, &msg->u.status_reply);
        msg->type = DJIR_MSG_STATUS_REPLY;
    } else {
        switch (cmd_id) {
        case DJIR_CMD_GET_ANGLES:
            rc = djir_angles_reply_unpack(p, len, &msg->u.angles_reply);
            msg->type = DJIR_MSG_ANGLES_REPLY;
            break;
        case DJIR_CMD_GET_ANGLE_LIMITS:
            rc = djir_angle_limits_reply_unpack(p, len, &msg->u.angle_limits_reply);
            msg->type = DJIR_MSG_ANGLE_LIMITS_REPLY;
            break;
        case DJIR_CMD_GET_MOTOR_STIFFNESS:
            rc = djir_motor_stiffness_reply_unpack(p, len, &msg->u.motor_stiffness_reply);
            msg->type = DJIR_MSG_MOTOR_STIFFNESS_REPLY;
            break;
        case DJIR_CMD_MODULE_VERSION:
            rc = djir_module_version_reply_unpack(p, len, &msg->u.module_version_reply);
            msg->type = DJIR_MSG_MODULE_VERSION_REPLY;
            break;
        case DJIR_CMD_GET_USER_PARAMS:
        case DJIR_CMD_SET_USER_PARAMS:
            rc = djir_user_params_reply_unpack(p, len, &msg->u.user_params_reply);
            msg->type = DJIR_MSG_USER_PARAMS_REPLY;
            break;
        case DJIR_CMD_FOCUS_MOTOR:
            rc = djir_focus_reply_unpack(p, len, &msg->u.focus_reply);
            msg->type = DJIR_MSG_FOCUS_REPLY;
            break;
        default:
            rc = djir_status_reply_unpack(p, len, &msg->u.status_reply);
            msg->type = DJIR_MSG_STATUS_REPLY;
            break;
        }
    }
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

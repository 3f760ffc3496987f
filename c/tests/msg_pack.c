/* msg_pack.c: test helper (see msg_pack.h). */
#include "msg_pack.h"

int test_pack_message(const djir_message_t *m, uint8_t *out, size_t cap)
{
    const char *bad = NULL;
    switch (m->type) {
        /* <codegen:cases> generated from protocol/spec.py by python/tools/codegen.py (make gen); do not edit */
        /* clang-format off */
    case DJIR_MSG_POSITION_CONTROL: return djir_position_control_pack(&m->u.position_control, out, cap, &bad);
    case DJIR_MSG_SPEED_CONTROL: return djir_speed_control_pack(&m->u.speed_control, out, cap, &bad);
    case DJIR_MSG_GET_ANGLES: return djir_get_angles_pack(&m->u.get_angles, out, cap, &bad);
    case DJIR_MSG_SET_ANGLE_LIMITS: return djir_set_angle_limits_pack(&m->u.set_angle_limits, out, cap, &bad);
    case DJIR_MSG_GET_ANGLE_LIMITS: return djir_get_angle_limits_pack(&m->u.get_angle_limits, out, cap, &bad);
    case DJIR_MSG_SET_MOTOR_STIFFNESS: return djir_set_motor_stiffness_pack(&m->u.set_motor_stiffness, out, cap, &bad);
    case DJIR_MSG_GET_MOTOR_STIFFNESS: return djir_get_motor_stiffness_pack(&m->u.get_motor_stiffness, out, cap, &bad);
    case DJIR_MSG_SET_PUSH: return djir_set_push_pack(&m->u.set_push, out, cap, &bad);
    case DJIR_MSG_PARAMETER_PUSH: return djir_parameter_push_pack(&m->u.parameter_push, out, cap, &bad);
    case DJIR_MSG_MODULE_VERSION: return djir_module_version_pack(&m->u.module_version, out, cap, &bad);
    case DJIR_MSG_GET_USER_PARAMS: return djir_get_user_params_pack(&m->u.get_user_params, out, cap, &bad);
    case DJIR_MSG_SET_USER_PARAMS: return djir_set_user_params_pack(&m->u.set_user_params, out, cap, &bad);
    case DJIR_MSG_SET_OPERATING_MODE: return djir_set_operating_mode_pack(&m->u.set_operating_mode, out, cap, &bad);
    case DJIR_MSG_RECENTER_SELFIE_FOLLOW: return djir_recenter_selfie_follow_pack(&m->u.recenter_selfie_follow, out, cap, &bad);
    case DJIR_MSG_AUTO_TUNE: return djir_auto_tune_pack(&m->u.auto_tune, out, cap, &bad);
    case DJIR_MSG_AUTO_TUNE_STATUS: return djir_auto_tune_status_pack(&m->u.auto_tune_status, out, cap, &bad);
    case DJIR_MSG_ACTIVE_TRACK: return djir_active_track_pack(&m->u.active_track, out, cap, &bad);
    case DJIR_MSG_CAMERA_CONTROL: return djir_camera_control_pack(&m->u.camera_control, out, cap, &bad);
    case DJIR_MSG_GET_CAMERA_STATUS: return djir_get_camera_status_pack(&m->u.get_camera_status, out, cap, &bad);
    case DJIR_MSG_STATUS_REPLY: return djir_status_reply_pack(&m->u.status_reply, out, cap, &bad);
    case DJIR_MSG_ANGLES_REPLY: return djir_angles_reply_pack(&m->u.angles_reply, out, cap, &bad);
    case DJIR_MSG_ANGLE_LIMITS_REPLY: return djir_angle_limits_reply_pack(&m->u.angle_limits_reply, out, cap, &bad);
    case DJIR_MSG_MOTOR_STIFFNESS_REPLY: return djir_motor_stiffness_reply_pack(&m->u.motor_stiffness_reply, out, cap, &bad);
    case DJIR_MSG_MODULE_VERSION_REPLY: return djir_module_version_reply_pack(&m->u.module_version_reply, out, cap, &bad);
    case DJIR_MSG_USER_PARAMS_REPLY: return djir_user_params_reply_pack(&m->u.user_params_reply, out, cap, &bad);
    case DJIR_MSG_CAMERA_STATUS_REPLY: return djir_camera_status_reply_pack(&m->u.camera_status_reply, out, cap, &bad);
        /* clang-format on */
        /* </codegen:cases> */
    /* several layouts (hand-written) */
    case DJIR_MSG_EXTERNAL_CONTROL:
        if (m->u.external_control.device_type == DJIR_CONTROLLER_JOYSTICK) {
            return djir_joystick_control_pack(&m->u.external_control.joystick, out, cap, &bad);
        }
        return djir_dial_control_pack(&m->u.external_control.dial, out, cap, &bad);
    case DJIR_MSG_FOCUS_MOTOR:
        if (m->u.focus_motor.sub_command == DJIR_FOCUS_SET_POSITION) {
            return djir_focus_set_position_pack(&m->u.focus_motor.set_position, out, cap, &bad);
        }
        if (m->u.focus_motor.sub_command == DJIR_FOCUS_CALIBRATE) {
            return djir_focus_calibrate_pack(&m->u.focus_motor.calibrate, out, cap, &bad);
        }
        return djir_focus_get_position_pack(out, cap);
    case DJIR_MSG_FOCUS_REPLY:
        if (m->u.focus_reply.sub_command == DJIR_FOCUS_CALIBRATE) {
            return djir_focus_calibrate_reply_pack(&m->u.focus_reply.calibrate, out, cap, &bad);
        }
        if (m->u.focus_reply.sub_command == DJIR_FOCUS_GET_POSITION) {
            return djir_focus_position_reply_pack(&m->u.focus_reply.position, out, cap, &bad);
        }
        {
            djir_status_reply_t s;
            s.return_code = m->u.focus_reply.return_code;
            return djir_status_reply_pack(&s, out, cap, &bad);
        }
    default: return DJIR_E_ARG;
    }
}

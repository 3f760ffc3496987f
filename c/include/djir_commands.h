/*
 * djir_commands.h: pack/unpack for every command, reply and push (CmdSet 0x0E gimbal,
 * 0x0D camera). Names follow the Python package: Python's PositionControl is
 * djir_position_control_t here, with the same field names.
 *
 * Units: values are in the protocol's integer units, not real units:
 *   angles  int16 tenths of a degree   (djir_deg_to_tenths / djir_tenths_to_deg)
 *   speeds  int16 tenths of a degree/s (same helpers)
 *   times   uint8 tenths of a second   (djir_seconds_to_tenths)
 *
 * Pack functions: `int djir_X_pack(const djir_X_t *m, uint8_t *out, size_t cap,
 * const char **bad_field)` validate every field, then write the payload (the bytes after
 * CmdSet/CmdID; for replies the body starting with the return code) and return its length.
 * Errors: DJIR_E_ARG (NULL m or out), DJIR_E_RANGE (a field is out of range: *bad_field,
 * when bad_field is not NULL, is set to the field's name, e.g. "yaw", a static string),
 * DJIR_E_NOSPACE (cap too small; DJIR_X_LEN gives the size of fixed-size messages).
 * Nothing is written to out on failure. Cost: O(payload length).
 *
 * Unpack functions: `int djir_X_unpack(const uint8_t *payload, size_t len, djir_X_t *out)`
 * parse a payload/body, returning DJIR_OK, DJIR_E_ARG (NULL pointer), DJIR_E_LENGTH (a
 * length the message never has) or DJIR_E_VALUE (reserved bits set, a value outside its
 * field's range, or an enumeration value a command never carries; replies and pushes accept
 * unknown enumeration values, since gimbals may be newer than this library). *out is only
 * written on success. Unpacked pointers (TLV lists, ID lists) borrow from `payload`.
 * Cost: O(len).
 *
 * The macros and the structs of the plain messages are generated from the declaration
 * (python/src/djir/protocol/spec.py) by python/tools/codegen.py between the codegen
 * markers; the rest (0E/09's optional version, the 0E/0A and 0E/12 layout unions, the
 * TLV lists of 0E/0B and 0E/0C, unit conversions) is hand-written.
 */
#ifndef DJIR_COMMANDS_H
#define DJIR_COMMANDS_H

#include <stdbool.h>

#include "djir_common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* <codegen:macros> generated from protocol/spec.py by python/tools/codegen.py (make gen); do not edit */
/* clang-format off */
/* --- CmdIDs ---------------------------------------------------------------------------- */
#define DJIR_CMD_POSITION_CONTROL 0x00u
#define DJIR_CMD_SPEED_CONTROL 0x01u
#define DJIR_CMD_GET_ANGLES 0x02u
#define DJIR_CMD_SET_ANGLE_LIMITS 0x03u
#define DJIR_CMD_GET_ANGLE_LIMITS 0x04u
#define DJIR_CMD_SET_MOTOR_STIFFNESS 0x05u
#define DJIR_CMD_GET_MOTOR_STIFFNESS 0x06u
#define DJIR_CMD_SET_PUSH 0x07u
#define DJIR_CMD_PARAMETER_PUSH 0x08u
#define DJIR_CMD_MODULE_VERSION 0x09u
#define DJIR_CMD_EXTERNAL_CONTROL 0x0Au
#define DJIR_CMD_GET_USER_PARAMS 0x0Bu
#define DJIR_CMD_SET_USER_PARAMS 0x0Cu
#define DJIR_CMD_SET_OPERATING_MODE 0x0Du
#define DJIR_CMD_RECENTER_SELFIE_FOLLOW 0x0Eu
#define DJIR_CMD_AUTO_TUNE 0x0Fu
#define DJIR_CMD_AUTO_TUNE_STATUS 0x10u
#define DJIR_CMD_ACTIVE_TRACK 0x11u
#define DJIR_CMD_FOCUS_MOTOR 0x12u
/* CmdSet 0x0D */
#define DJIR_CMD_CAMERA_CONTROL 0x00u
#define DJIR_CMD_CAMERA_STATUS 0x01u

/* --- enumerations (lower-case JSON names in the comments) ----------------------------- */
/* ReturnCode (camera_status.return_code, focus_motor.return_code, get_angle_limits.return_code, ...) */
#define DJIR_RETURN_SUCCESS 0x00u /* success */
#define DJIR_RETURN_PARSE_ERROR 0x01u /* parse_error */
#define DJIR_RETURN_EXECUTION_FAILED 0x02u /* execution_failed */
#define DJIR_RETURN_UNDEFINED_ERROR 0xFFu /* undefined_error */
/* AngleQuery (get_angles.query) */
#define DJIR_ANGLE_QUERY_NONE 0x00u /* none */
#define DJIR_ANGLE_QUERY_ATTITUDE 0x01u /* attitude */
#define DJIR_ANGLE_QUERY_JOINT 0x02u /* joint */
/* AngleType (get_angles.data_type) */
#define DJIR_ANGLE_TYPE_NOT_READY 0x00u /* not_ready */
#define DJIR_ANGLE_TYPE_ATTITUDE 0x01u /* attitude */
#define DJIR_ANGLE_TYPE_JOINT 0x02u /* joint */
/* PushAction (set_push.action) */
#define DJIR_PUSH_ACTION_NONE 0x00u /* none */
#define DJIR_PUSH_ACTION_ENABLE 0x01u /* enable */
#define DJIR_PUSH_ACTION_DISABLE 0x02u /* disable */
/* ControllerType (external_control.device_type) */
#define DJIR_CONTROLLER_UNKNOWN 0x00u /* unknown */
#define DJIR_CONTROLLER_JOYSTICK 0x01u /* joystick */
#define DJIR_CONTROLLER_DIAL 0x02u /* dial */
/* Orientation (set_operating_mode.orientation) */
#define DJIR_ORIENTATION_NONE 0x00u /* none */
#define DJIR_ORIENTATION_LANDSCAPE 0x01u /* landscape */
#define DJIR_ORIENTATION_LANDSCAPE_180 0x02u /* landscape_180 */
#define DJIR_ORIENTATION_PORTRAIT_90 0x03u /* portrait_90 */
#define DJIR_ORIENTATION_PORTRAIT_MINUS_90 0x04u /* portrait_minus_90 */
#define DJIR_ORIENTATION_TOGGLE 0x05u /* toggle */
#define DJIR_ORIENTATION_DEFAULT 0xFFu /* default */
/* FollowMode (recenter_selfie_follow.mode) */
#define DJIR_FOLLOW_MODE_LOCK 0x00u /* lock */
#define DJIR_FOLLOW_MODE_YAW_FOLLOW 0x02u /* yaw_follow */
#define DJIR_FOLLOW_MODE_SPORT 0x03u /* sport */
#define DJIR_FOLLOW_MODE_UNCHANGED 0xFEu /* unchanged */
/* ModeAction (recenter_selfie_follow.action) */
#define DJIR_MODE_ACTION_NONE 0x00u /* none */
#define DJIR_MODE_ACTION_RECENTER 0x01u /* recenter */
#define DJIR_MODE_ACTION_SELFIE 0x02u /* selfie */
/* AutoTuneType (auto_tune.tune_type) */
#define DJIR_AUTO_TUNE_TYPE_DEFAULT 0x00u /* default */
#define DJIR_AUTO_TUNE_TYPE_SINGLE_ATTITUDE 0x01u /* single_attitude */
/* AutoTuneState (auto_tune_status.status) */
#define DJIR_AUTO_TUNE_STATE_NONE 0x00u /* none */
#define DJIR_AUTO_TUNE_STATE_RUNNING 0x01u /* running */
#define DJIR_AUTO_TUNE_STATE_DONE 0x02u /* done */
#define DJIR_AUTO_TUNE_STATE_ERROR 0x03u /* error */
/* TrackAction (active_track.action) */
#define DJIR_TRACK_ACTION_TOGGLE 0x03u /* toggle */
/* FocusSubCommand (focus_motor.sub_command) */
#define DJIR_FOCUS_SET_POSITION 0x01u /* set_position */
#define DJIR_FOCUS_CALIBRATE 0x02u /* calibrate */
#define DJIR_FOCUS_GET_POSITION 0x15u /* get_position */
/* FocusCalibration (focus_motor.operation) */
#define DJIR_FOCUS_CALIBRATION_NONE 0x00u /* none */
#define DJIR_FOCUS_CALIBRATION_AUTO 0x01u /* auto */
#define DJIR_FOCUS_CALIBRATION_MANUAL 0x02u /* manual */
#define DJIR_FOCUS_CALIBRATION_SET_MIN 0x04u /* set_min */
#define DJIR_FOCUS_CALIBRATION_SET_MAX 0x05u /* set_max */
#define DJIR_FOCUS_CALIBRATION_STOP 0x06u /* stop */
/* FocusResult (focus_motor.result) */
#define DJIR_FOCUS_RESULT_OK 0x00u /* ok */
#define DJIR_FOCUS_RESULT_FAILED 0x01u /* failed */
/* FocusCalibrationState (focus_motor.calibration) */
#define DJIR_FOCUS_CALIBRATION_STATE_NONE 0x01u /* none */
#define DJIR_FOCUS_CALIBRATION_STATE_CALIBRATING 0x02u /* calibrating */
#define DJIR_FOCUS_CALIBRATION_STATE_DONE 0x03u /* done */
/* CameraCommand (camera_control.command) */
#define DJIR_CAMERA_SHUTTER 0x0001u /* shutter */
#define DJIR_CAMERA_STOP_SHUTTER 0x0002u /* stop_shutter */
#define DJIR_CAMERA_START_RECORDING 0x0003u /* start_recording */
#define DJIR_CAMERA_STOP_RECORDING 0x0004u /* stop_recording */
#define DJIR_CAMERA_CENTER_FOCUS 0x0005u /* center_focus */
#define DJIR_CAMERA_END_CENTER_FOCUS 0x000Bu /* end_center_focus */
/* CameraStatusQuery (camera_status.query) */
#define DJIR_CAMERA_STATUS_QUERY_RECORDING_STATE 0x01u /* recording_state */
/* RecordingState (camera_status.status) */
#define DJIR_RECORDING_STATE_NOT_RECORDING 0x00u /* not_recording */
#define DJIR_RECORDING_STATE_RECORDING 0x02u /* recording */
/* RollMode */
#define DJIR_ROLL_MODE_THREE_AXIS 0x00u /* three_axis */
#define DJIR_ROLL_MODE_TWO_AXIS 0x01u /* two_axis */
#define DJIR_ROLL_MODE_ROLL_360 0x02u /* roll_360 */
#define DJIR_ROLL_MODE_ROLL_360_3D 0x03u /* roll_360_3d */
/* clang-format on */
/* </codegen:macros> */

/* Constants that are not enumerations (hand-written). */
/* Device IDs (module_version.device_id; any value is accepted) */
#define DJIR_DEVICE_ID_SDK 0x00000001uL
#define DJIR_DEVICE_ID_REMOTE_CONTROLLER 0x00000002uL
/* set_operating_mode.operating_mode and recenter_selfie_follow.mode "unchanged" */
#define DJIR_MODE_UNCHANGED 0xFEu
#define DJIR_FOCUS_MAX 4095u
/* User parameter (TLV) IDs */
#define DJIR_PARAM_TABLE 0x00u
#define DJIR_PARAM_FOLLOW_FUNCTION 0x22u
#define DJIR_PARAM_MOTOR_FUNCTION 0x23u
#define DJIR_POSITION_LIMIT 1800 /* ±180.0° in tenths */
#define DJIR_SPEED_LIMIT 3600    /* ±360.0°/s in tenths */

/* --- unit conversions ------------------------------------------------------------------- */

/**
 * Degrees (or degrees/s, or seconds) to the wire's tenths, rounded to the nearest tenth
 * (halves away from zero, like the Python package), checked against lo..hi (in tenths).
 * Returns DJIR_OK and sets *out, or DJIR_E_RANGE (also for NaN/infinity) or DJIR_E_ARG.
 * Cost: O(1), no libm.
 */
int djir_to_tenths(double value, int32_t lo, int32_t hi, int32_t *out);
/** Degrees to int16 tenths within ±180.0 (position_control angles). */
int djir_deg_to_tenths(double degrees, int16_t *out);
/** Degrees/s to int16 tenths within ±360.0 (speed_control speeds). */
int djir_dps_to_tenths(double degrees_per_s, int16_t *out);
/** Seconds to uint8 tenths within 0.0..25.5 (position_control.time_for_action). */
int djir_seconds_to_tenths(double seconds, uint8_t *out);
/** Tenths (of a degree, degree/s or second) to the real value: tenths / 10.0. O(1). */
double djir_tenths_to_deg(int32_t tenths);

/* --- plain messages: struct, length, pack and unpack --------------------------------- */
/* <codegen:structs> generated from protocol/spec.py by python/tools/codegen.py (make gen); do not edit */
/* clang-format off */
/* --- position_control -------------------------------------------------------------------- */
#define DJIR_POSITION_CONTROL_LEN 8u
/** 0E/00 command: 0E/00. ``yaw, roll, pitch: int16 0.1° | ctrl | time_for_action: uint8 0.1 s``. Wire: yaw (i16 LE) | roll (i16 LE) | pitch (i16 LE) | ctrl | time_for_action (u8). */
typedef struct djir_position_control {
    int16_t yaw; /**< tenths of a degree, -1800..1800 */
    int16_t roll; /**< tenths of a degree, -1800..1800 */
    int16_t pitch; /**< tenths of a degree, -1800..1800 */
    bool absolute; /**< bit0: absolute (else incremental) */
    bool ignore_yaw; /**< bit1 */
    bool ignore_roll; /**< bit2 */
    bool ignore_pitch; /**< bit3 */
    uint8_t time_for_action; /**< tenths of a second, 0..255 */
} djir_position_control_t;
int djir_position_control_pack(const djir_position_control_t *m, uint8_t *out, size_t cap, const char **bad_field);
int djir_position_control_unpack(const uint8_t *payload, size_t len, djir_position_control_t *out);

/* --- speed_control ----------------------------------------------------------------------- */
#define DJIR_SPEED_CONTROL_LEN 7u
/** 0E/01 command: 0E/01. ``yaw_speed, roll_speed, pitch_speed: int16 0.1 °/s | ctrl``. Wire: yaw_speed (i16 LE) | roll_speed (i16 LE) | pitch_speed (i16 LE) | ctrl. */
typedef struct djir_speed_control {
    int16_t yaw_speed; /**< tenths of a degree/s, -3600..3600 */
    int16_t roll_speed; /**< tenths of a degree/s, -3600..3600 */
    int16_t pitch_speed; /**< tenths of a degree/s, -3600..3600 */
    bool take_control; /**< bit7: take over (1) or release (0) */
    bool ignore_focal_length; /**< bit3 */
} djir_speed_control_t;
int djir_speed_control_pack(const djir_speed_control_t *m, uint8_t *out, size_t cap, const char **bad_field);
int djir_speed_control_unpack(const uint8_t *payload, size_t len, djir_speed_control_t *out);

/* --- get_angles -------------------------------------------------------------------------- */
#define DJIR_GET_ANGLES_LEN 1u
/** 0E/02 command: 0E/02. ``query: uint8`` (1 attitude, 2 joint). Wire: query (u8). */
typedef struct djir_get_angles {
    uint8_t query; /**< DJIR_ANGLE_QUERY_* */
} djir_get_angles_t;
int djir_get_angles_pack(const djir_get_angles_t *m, uint8_t *out, size_t cap, const char **bad_field);
int djir_get_angles_unpack(const uint8_t *payload, size_t len, djir_get_angles_t *out);

/* --- angles_reply ------------------------------------------------------------------------ */
#define DJIR_ANGLES_REPLY_LEN 8u
/** 0E/02 reply body: Reply to 0E/02. ``return_code | data_type | yaw, roll, pitch: int16 0.1°``. Wire: return_code (u8) | data_type (u8) | yaw (i16 LE) | roll (i16 LE) | pitch (i16 LE). */
typedef struct djir_angles_reply {
    uint8_t return_code; /**< DJIR_RETURN_* */
    uint8_t data_type; /**< DJIR_ANGLE_TYPE_* (unknown values kept) */
    int16_t yaw; /**< tenths of a degree */
    int16_t roll; /**< tenths of a degree */
    int16_t pitch; /**< tenths of a degree */
} djir_angles_reply_t;
int djir_angles_reply_pack(const djir_angles_reply_t *m, uint8_t *out, size_t cap, const char **bad_field);
int djir_angles_reply_unpack(const uint8_t *body, size_t len, djir_angles_reply_t *out);

/* --- set_angle_limits -------------------------------------------------------------------- */
#define DJIR_SET_ANGLE_LIMITS_LEN 7u
/** 0E/03 command: 0E/03. ``ctrl (1 = set) | pitch_max, pitch_min, yaw_max, yaw_min, roll_max, roll_min: uint8 °``. Wire: ctrl | pitch_max (u8) | pitch_min (u8) | yaw_max (u8) | yaw_min (u8) | roll_max (u8) | roll_min (u8). */
typedef struct djir_set_angle_limits {
    bool apply; /**< bit0: 1 = set */
    uint8_t pitch_max; /**< degrees, 0..179 */
    uint8_t pitch_min; /**< degrees, 0..179 */
    uint8_t yaw_max; /**< degrees, 0..179 */
    uint8_t yaw_min; /**< degrees, 0..179 */
    uint8_t roll_max; /**< degrees, 0..179 */
    uint8_t roll_min; /**< degrees, 0..179 */
} djir_set_angle_limits_t;
int djir_set_angle_limits_pack(const djir_set_angle_limits_t *m, uint8_t *out, size_t cap, const char **bad_field);
int djir_set_angle_limits_unpack(const uint8_t *payload, size_t len, djir_set_angle_limits_t *out);

/* --- get_angle_limits -------------------------------------------------------------------- */
#define DJIR_GET_ANGLE_LIMITS_LEN 1u
/** 0E/04 command: 0E/04. ``ctrl (1 = get)``. Wire: ctrl. */
typedef struct djir_get_angle_limits {
    bool query; /**< bit0 */
} djir_get_angle_limits_t;
int djir_get_angle_limits_pack(const djir_get_angle_limits_t *m, uint8_t *out, size_t cap, const char **bad_field);
int djir_get_angle_limits_unpack(const uint8_t *payload, size_t len, djir_get_angle_limits_t *out);

/* --- angle_limits_reply ------------------------------------------------------------------ */
#define DJIR_ANGLE_LIMITS_REPLY_LEN 7u
/** 0E/04 reply body: Reply to 0E/04. ``return_code | pitch_max, pitch_min, yaw_max, yaw_min, roll_max, roll_min``. Wire: return_code (u8) | pitch_max (u8) | pitch_min (u8) | yaw_max (u8) | yaw_min (u8) | roll_max (u8) | roll_min (u8). */
typedef struct djir_angle_limits_reply {
    uint8_t return_code; /**< DJIR_RETURN_* */
    uint8_t pitch_max; /**< degrees, 0..255 */
    uint8_t pitch_min; /**< degrees, 0..255 */
    uint8_t yaw_max; /**< degrees, 0..255 */
    uint8_t yaw_min; /**< degrees, 0..255 */
    uint8_t roll_max; /**< degrees, 0..255 */
    uint8_t roll_min; /**< degrees, 0..255 */
} djir_angle_limits_reply_t;
int djir_angle_limits_reply_pack(const djir_angle_limits_reply_t *m, uint8_t *out, size_t cap, const char **bad_field);
int djir_angle_limits_reply_unpack(const uint8_t *body, size_t len, djir_angle_limits_reply_t *out);

/* --- set_motor_stiffness ----------------------------------------------------------------- */
#define DJIR_SET_MOTOR_STIFFNESS_LEN 4u
/** 0E/05 command: 0E/05. ``ctrl (1 = set) | pitch, roll, yaw: uint8 0..100``. Wire: ctrl | pitch (u8) | roll (u8) | yaw (u8). */
typedef struct djir_set_motor_stiffness {
    bool apply; /**< bit0: 1 = set */
    uint8_t pitch; /**< 0..100 */
    uint8_t roll; /**< 0..100 */
    uint8_t yaw; /**< 0..100 */
} djir_set_motor_stiffness_t;
int djir_set_motor_stiffness_pack(const djir_set_motor_stiffness_t *m, uint8_t *out, size_t cap, const char **bad_field);
int djir_set_motor_stiffness_unpack(const uint8_t *payload, size_t len, djir_set_motor_stiffness_t *out);

/* --- get_motor_stiffness ----------------------------------------------------------------- */
#define DJIR_GET_MOTOR_STIFFNESS_LEN 1u
/** 0E/06 command: 0E/06. ``ctrl (1 = get)``. Wire: ctrl. */
typedef struct djir_get_motor_stiffness {
    bool query; /**< bit0 */
} djir_get_motor_stiffness_t;
int djir_get_motor_stiffness_pack(const djir_get_motor_stiffness_t *m, uint8_t *out, size_t cap, const char **bad_field);
int djir_get_motor_stiffness_unpack(const uint8_t *payload, size_t len, djir_get_motor_stiffness_t *out);

/* --- motor_stiffness_reply --------------------------------------------------------------- */
#define DJIR_MOTOR_STIFFNESS_REPLY_LEN 4u
/** 0E/06 reply body: Reply to 0E/06. ``return_code | pitch, yaw, roll: uint8``. Wire: return_code (u8) | pitch (u8) | yaw (u8) | roll (u8). */
typedef struct djir_motor_stiffness_reply {
    uint8_t return_code; /**< DJIR_RETURN_* */
    uint8_t pitch; /**< 0..255 */
    uint8_t yaw; /**< 0..255 */
    uint8_t roll; /**< 0..255 */
} djir_motor_stiffness_reply_t;
int djir_motor_stiffness_reply_pack(const djir_motor_stiffness_reply_t *m, uint8_t *out, size_t cap, const char **bad_field);
int djir_motor_stiffness_reply_unpack(const uint8_t *body, size_t len, djir_motor_stiffness_reply_t *out);

/* --- set_push ---------------------------------------------------------------------------- */
#define DJIR_SET_PUSH_LEN 1u
/** 0E/07 command: 0E/07. ``ctrl``: 1 enable, 2 disable the 0E/08 parameter push. Wire: action (u8). */
typedef struct djir_set_push {
    uint8_t action; /**< DJIR_PUSH_ACTION_* */
} djir_set_push_t;
int djir_set_push_pack(const djir_set_push_t *m, uint8_t *out, size_t cap, const char **bad_field);
int djir_set_push_unpack(const uint8_t *payload, size_t len, djir_set_push_t *out);

/* --- parameter_push ---------------------------------------------------------------------- */
#define DJIR_PARAMETER_PUSH_LEN 22u
/** 0E/08 push, gimbal to host: 0E/08, gimbal to host. 22 bytes:. Wire: flags | yaw (i16 LE) | roll (i16 LE) | pitch (i16 LE) | joint_yaw (i16 LE) | joint_roll (i16 LE) | joint_pitch (i16 LE) | pitch_max (u8) | pitch_min (u8) | yaw_max (u8) | yaw_min (u8) | roll_max (u8) | roll_min (u8) | pitch_stiffness (u8) | yaw_stiffness (u8) | roll_stiffness (u8). */
typedef struct djir_parameter_push {
    bool angles_valid; /**< bit0 */
    bool limits_valid; /**< bit1 */
    bool stiffness_valid; /**< bit2 */
    int16_t yaw; /**< tenths of a degree */
    int16_t roll; /**< tenths of a degree */
    int16_t pitch; /**< tenths of a degree */
    int16_t joint_yaw; /**< tenths of a degree */
    int16_t joint_roll; /**< tenths of a degree */
    int16_t joint_pitch; /**< tenths of a degree */
    uint8_t pitch_max; /**< degrees, 0..255 */
    uint8_t pitch_min; /**< degrees, 0..255 */
    uint8_t yaw_max; /**< degrees, 0..255 */
    uint8_t yaw_min; /**< degrees, 0..255 */
    uint8_t roll_max; /**< degrees, 0..255 */
    uint8_t roll_min; /**< degrees, 0..255 */
    uint8_t pitch_stiffness; /**< 0..255 */
    uint8_t yaw_stiffness; /**< 0..255 */
    uint8_t roll_stiffness; /**< 0..255 */
} djir_parameter_push_t;
int djir_parameter_push_pack(const djir_parameter_push_t *m, uint8_t *out, size_t cap, const char **bad_field);
int djir_parameter_push_unpack(const uint8_t *payload, size_t len, djir_parameter_push_t *out);

/* --- module_version_reply ---------------------------------------------------------------- */
#define DJIR_MODULE_VERSION_REPLY_LEN 9u
/** 0E/09 reply body: Reply to 0E/09. ``return_code | device_id: uint32 | version: uint32 (0xAABBCCDD)``. Wire: return_code (u8) | device_id (u32 LE) | version (u32 LE). */
typedef struct djir_module_version_reply {
    uint8_t return_code; /**< DJIR_RETURN_* */
    uint32_t device_id;
    uint32_t version; /**< 0xAABBCCDD = AA.BB.CC.DD */
} djir_module_version_reply_t;
int djir_module_version_reply_pack(const djir_module_version_reply_t *m, uint8_t *out, size_t cap, const char **bad_field);
int djir_module_version_reply_unpack(const uint8_t *body, size_t len, djir_module_version_reply_t *out);

/* --- joystick_control -------------------------------------------------------------------- */
#define DJIR_JOYSTICK_CONTROL_LEN 7u
/** 0E/0A command: 0E/0A, joystick. ``device_type = 0x01 | pitch_speed, roll_speed, yaw_speed: int16 ±15000``. Wire: 01 | pitch_speed (i16 LE) | roll_speed (i16 LE) | yaw_speed (i16 LE). */
typedef struct djir_joystick_control {
    int16_t pitch_speed; /**< -15000..15000 */
    int16_t roll_speed; /**< -15000..15000 */
    int16_t yaw_speed; /**< -15000..15000 */
} djir_joystick_control_t;
int djir_joystick_control_pack(const djir_joystick_control_t *m, uint8_t *out, size_t cap, const char **bad_field);

/* --- dial_control ------------------------------------------------------------------------ */
#define DJIR_DIAL_CONTROL_LEN 3u
/** 0E/0A command: 0E/0A, dial. ``device_type = 0x02 | dial_speed: int16 ±2048``. No reply. Wire: 02 | dial_speed (i16 LE). */
typedef struct djir_dial_control {
    int16_t dial_speed; /**< -2048..2048 */
} djir_dial_control_t;
int djir_dial_control_pack(const djir_dial_control_t *m, uint8_t *out, size_t cap, const char **bad_field);

/* --- set_operating_mode ------------------------------------------------------------------ */
#define DJIR_SET_OPERATING_MODE_LEN 2u
/** 0E/0D command: 0E/0D. ``operating_mode = 0xFE (unchanged) | orientation``. Wire: operating_mode (u8) | orientation (u8). */
typedef struct djir_set_operating_mode {
    uint8_t operating_mode; /**< 254..254 */
    uint8_t orientation; /**< DJIR_ORIENTATION_* */
} djir_set_operating_mode_t;
int djir_set_operating_mode_pack(const djir_set_operating_mode_t *m, uint8_t *out, size_t cap, const char **bad_field);
int djir_set_operating_mode_unpack(const uint8_t *payload, size_t len, djir_set_operating_mode_t *out);

/* --- recenter_selfie_follow -------------------------------------------------------------- */
#define DJIR_RECENTER_SELFIE_FOLLOW_LEN 2u
/** 0E/0E command: 0E/0E. ``mode | action``: ``FE 01`` recenter, ``FE 02`` selfie, or a follow mode. Wire: mode (u8) | action (u8). */
typedef struct djir_recenter_selfie_follow {
    uint8_t mode; /**< DJIR_FOLLOW_MODE_* */
    uint8_t action; /**< DJIR_MODE_ACTION_* */
} djir_recenter_selfie_follow_t;
int djir_recenter_selfie_follow_pack(const djir_recenter_selfie_follow_t *m, uint8_t *out, size_t cap, const char **bad_field);
int djir_recenter_selfie_follow_unpack(const uint8_t *payload, size_t len, djir_recenter_selfie_follow_t *out);

/* --- auto_tune --------------------------------------------------------------------------- */
#define DJIR_AUTO_TUNE_LEN 3u
/** 0E/0F command: 0E/0F. TLV ``00 01 <v>``: v bit0 start (1) / stop (0), bits 7..1 tune type. Wire: 00 01 | value. */
typedef struct djir_auto_tune {
    bool start; /**< bit0: start (1) / stop (0) */
    uint8_t tune_type; /**< bits 7..1: DJIR_AUTO_TUNE_TYPE_* */
} djir_auto_tune_t;
int djir_auto_tune_pack(const djir_auto_tune_t *m, uint8_t *out, size_t cap, const char **bad_field);
int djir_auto_tune_unpack(const uint8_t *payload, size_t len, djir_auto_tune_t *out);

/* --- auto_tune_status -------------------------------------------------------------------- */
#define DJIR_AUTO_TUNE_STATUS_LEN 8u
/** 0E/10 push, gimbal to host: 0E/10, gimbal to host. TLV ``00 06 | status | progress 0..100 | error: uint32``. Wire: 00 06 | status (u8) | progress (u8) | error_code (u32 LE). */
typedef struct djir_auto_tune_status {
    uint8_t status; /**< DJIR_AUTO_TUNE_STATE_* (unknown values kept) */
    uint8_t progress; /**< percent, 0..100 */
    uint32_t error_code;
} djir_auto_tune_status_t;
int djir_auto_tune_status_pack(const djir_auto_tune_status_t *m, uint8_t *out, size_t cap, const char **bad_field);
int djir_auto_tune_status_unpack(const uint8_t *payload, size_t len, djir_auto_tune_status_t *out);

/* --- active_track ------------------------------------------------------------------------ */
#define DJIR_ACTIVE_TRACK_LEN 1u
/** 0E/11 command: 0E/11. ``03`` toggles ActiveTrack. Wire: action (u8). */
typedef struct djir_active_track {
    uint8_t action; /**< DJIR_TRACK_ACTION_* */
} djir_active_track_t;
int djir_active_track_pack(const djir_active_track_t *m, uint8_t *out, size_t cap, const char **bad_field);
int djir_active_track_unpack(const uint8_t *payload, size_t len, djir_active_track_t *out);

/* --- focus_set_position ------------------------------------------------------------------ */
#define DJIR_FOCUS_SET_POSITION_LEN 5u
/** 0E/12 command: 0E/12 sub 0x01. ``01 00 02 | position: uint16 0..4095``. No reply; may be streamed. Wire: 01 | 00 02 | position (u16 LE). */
typedef struct djir_focus_set_position {
    uint16_t position; /**< 0..4095 */
} djir_focus_set_position_t;
int djir_focus_set_position_pack(const djir_focus_set_position_t *m, uint8_t *out, size_t cap, const char **bad_field);

/* --- focus_calibrate --------------------------------------------------------------------- */
#define DJIR_FOCUS_CALIBRATE_LEN 3u
/** 0E/12 command: 0E/12 sub 0x02. ``02 00 | operation``. Wire: 02 | 00 | operation (u8). */
typedef struct djir_focus_calibrate {
    uint8_t operation; /**< DJIR_FOCUS_CALIBRATION_* */
} djir_focus_calibrate_t;
int djir_focus_calibrate_pack(const djir_focus_calibrate_t *m, uint8_t *out, size_t cap, const char **bad_field);

/* --- focus_calibrate_reply --------------------------------------------------------------- */
#define DJIR_FOCUS_CALIBRATE_REPLY_LEN 4u
/** 0E/12 reply body: Reply to 0E/12 calibrate. ``return_code | sub_command | motor_type | result``. Wire: return_code (u8) | sub_command (u8) | motor_type (u8) | result (u8). */
typedef struct djir_focus_calibrate_reply {
    uint8_t return_code; /**< DJIR_RETURN_* */
    uint8_t sub_command; /**< DJIR_FOCUS_* (unknown values kept) */
    uint8_t motor_type; /**< 0..255 */
    uint8_t result; /**< DJIR_FOCUS_RESULT_* (unknown values kept) */
} djir_focus_calibrate_reply_t;
int djir_focus_calibrate_reply_pack(const djir_focus_calibrate_reply_t *m, uint8_t *out, size_t cap, const char **bad_field);

/* --- focus_position_reply ---------------------------------------------------------------- */
#define DJIR_FOCUS_POSITION_REPLY_LEN 8u
/** 0E/12 reply body: Reply to 0E/12 get_position. Wire: return_code (u8) | sub_command (u8) | motor_type (u8) | calibration (u8) | position (u32 LE). */
typedef struct djir_focus_position_reply {
    uint8_t return_code; /**< DJIR_RETURN_* */
    uint8_t sub_command; /**< DJIR_FOCUS_* (unknown values kept) */
    uint8_t motor_type; /**< 0..255 */
    uint8_t calibration; /**< DJIR_FOCUS_CALIBRATION_STATE_* (unknown values kept) */
    uint32_t position;
} djir_focus_position_reply_t;
int djir_focus_position_reply_pack(const djir_focus_position_reply_t *m, uint8_t *out, size_t cap, const char **bad_field);

/* --- camera_control ---------------------------------------------------------------------- */
#define DJIR_CAMERA_CONTROL_LEN 2u
/** 0D/00 command: 0D/00. ``command: uint16 LE``. Wire: command (u16 LE). */
typedef struct djir_camera_control {
    uint16_t command; /**< DJIR_CAMERA_* */
} djir_camera_control_t;
int djir_camera_control_pack(const djir_camera_control_t *m, uint8_t *out, size_t cap, const char **bad_field);
int djir_camera_control_unpack(const uint8_t *payload, size_t len, djir_camera_control_t *out);

/* --- get_camera_status ------------------------------------------------------------------- */
#define DJIR_GET_CAMERA_STATUS_LEN 1u
/** 0D/01 command: 0D/01. ``01`` asks for the recording state. Wire: query (u8). */
typedef struct djir_get_camera_status {
    uint8_t query; /**< DJIR_CAMERA_STATUS_QUERY_* */
} djir_get_camera_status_t;
int djir_get_camera_status_pack(const djir_get_camera_status_t *m, uint8_t *out, size_t cap, const char **bad_field);
int djir_get_camera_status_unpack(const uint8_t *payload, size_t len, djir_get_camera_status_t *out);

/* --- camera_status_reply ----------------------------------------------------------------- */
#define DJIR_CAMERA_STATUS_REPLY_LEN 2u
/** 0D/01 reply body: Reply to 0D/01. ``return_code | status`` (0x00 not recording, 0x02 recording). Wire: return_code (u8) | status (u8). */
typedef struct djir_camera_status_reply {
    uint8_t return_code; /**< DJIR_RETURN_* */
    uint8_t status; /**< DJIR_RECORDING_STATE_* (unknown values kept) */
} djir_camera_status_reply_t;
int djir_camera_status_reply_pack(const djir_camera_status_reply_t *m, uint8_t *out, size_t cap, const char **bad_field);
int djir_camera_status_reply_unpack(const uint8_t *body, size_t len, djir_camera_status_reply_t *out);

/* --- status_reply ------------------------------------------------------------------------ */
#define DJIR_STATUS_REPLY_LEN 1u
/** any reply body: A reply that is only a return code (and the form any failed reply may take). Wire: return_code (u8). */
typedef struct djir_status_reply {
    uint8_t return_code; /**< DJIR_RETURN_* */
} djir_status_reply_t;
int djir_status_reply_pack(const djir_status_reply_t *m, uint8_t *out, size_t cap, const char **bad_field);
int djir_status_reply_unpack(const uint8_t *body, size_t len, djir_status_reply_t *out);
/* clang-format on */
/* </codegen:structs> */

/* --- hand-written: messages with several layouts, optional or variable-length parts --- */

/* --- 0E/09 module version ----------------------------------------------------------------- */
/** 0E/09 command. Wire: device_id (uint32 LE) [| version (uint32 LE), the v2.5 host
 *  announcement, never answered]. Reply to the query: djir_module_version_reply_t. */
typedef struct djir_module_version {
    uint32_t device_id; /**< DJIR_DEVICE_ID_*, any value */
    bool has_version;   /**< true: the 8-byte v2.5 host announcement (no reply) */
    uint32_t version;   /**< 0xAABBCCDD = AA.BB.CC.DD, when has_version */
} djir_module_version_t;
int djir_module_version_pack(const djir_module_version_t *m, uint8_t *out, size_t cap, const char **bad_field);
int djir_module_version_unpack(const uint8_t *payload, size_t len, djir_module_version_t *out);

/** Either layout of 0E/0A, told apart by device_type (DJIR_CONTROLLER_*). */
typedef struct djir_external_control {
    uint8_t device_type;
    djir_joystick_control_t joystick; /**< when device_type is DJIR_CONTROLLER_JOYSTICK */
    djir_dial_control_t dial;         /**< when device_type is DJIR_CONTROLLER_DIAL */
} djir_external_control_t;
int djir_external_control_unpack(const uint8_t *payload, size_t len, djir_external_control_t *out);

/* --- 0E/0B, 0E/0C user parameters (TLV lists) ------------------------------------------- */

/** One TLV. value borrows from the list it was read from. Known IDs with LENGTH 1 are also
 *  decoded: kind says which of table / roll_mode+reserved / motor_off+reserved is valid. */
typedef enum djir_param_kind {
    DJIR_PARAM_KIND_RAW = 0,
    DJIR_PARAM_KIND_PARAMETER_TABLE, /**< id 0x00, value 0..2: `table` */
    DJIR_PARAM_KIND_FOLLOW_FUNCTION, /**< id 0x22: `roll_mode` (bits 5..3), `reserved` (others) */
    DJIR_PARAM_KIND_MOTOR_FUNCTION   /**< id 0x23: `motor_off` (bit0), `reserved` (bits 7..1) */
} djir_param_kind_t;

typedef struct djir_user_param {
    uint8_t id;
    uint8_t len;
    const uint8_t *value;
    djir_param_kind_t kind;
    uint8_t table;
    uint8_t roll_mode;
    bool motor_off;
    uint8_t reserved;
} djir_user_param_t;

/**
 * Read the TLV at *offset of tlvs[0..len) into *out and advance *offset past it.
 * Returns 1 when a parameter was read, 0 at the end of the list, DJIR_E_LENGTH when the
 * TLV is cut short (need ID and LENGTH, or LENGTH says more than is left), DJIR_E_ARG.
 * Cost: O(1).
 */
int djir_tlv_next(const uint8_t *tlvs, size_t len, size_t *offset, djir_user_param_t *out);

/** Count the TLVs of a list; DJIR_E_LENGTH if any is cut short. Cost: O(len). */
int djir_tlv_count(const uint8_t *tlvs, size_t len, size_t *count);

/**
 * Append TLV (id, vlen, value[0..vlen)) to buf[*len..cap) and advance *len. Returns DJIR_OK,
 * DJIR_E_NOSPACE or DJIR_E_ARG. Cost: O(vlen).
 */
int djir_tlv_append(uint8_t *buf, size_t cap, size_t *len, uint8_t id, const uint8_t *value, uint8_t vlen);

/**
 * Typed TLV builders (append to buf[*len..cap), advance *len): parameter table (0x00,
 * table 0..2), follow function (0x22, roll_mode 0..7 in bits 5..3, reserved bits must not
 * touch 5..3), motor function (0x23, motor_off in bit0, reserved 0..0x7F in bits 7..1).
 * Return DJIR_OK, DJIR_E_RANGE (*bad_field = "table", "roll_mode" or "reserved"),
 * DJIR_E_NOSPACE or DJIR_E_ARG. Cost: O(1).
 */
int djir_tlv_append_parameter_table(uint8_t *buf, size_t cap, size_t *len, uint8_t table, const char **bad_field);
int djir_tlv_append_follow_function(uint8_t *buf, size_t cap, size_t *len, uint8_t roll_mode, uint8_t reserved,
                                    const char **bad_field);
int djir_tlv_append_motor_function(uint8_t *buf, size_t cap, size_t *len, bool motor_off, uint8_t reserved,
                                   const char **bad_field);

/** 0E/0B command. Wire: the parameter IDs. Reply: djir_user_params_reply_t. */
typedef struct djir_get_user_params {
    const uint8_t *ids; /**< parameter IDs to read, 1..DJIR_MAX_PAYLOAD_LEN of them */
    size_t count;
} djir_get_user_params_t;
int djir_get_user_params_pack(const djir_get_user_params_t *m, uint8_t *out, size_t cap, const char **bad_field);
int djir_get_user_params_unpack(const uint8_t *payload, size_t len, djir_get_user_params_t *out);

/** 0E/0C command. Wire: TLVs (ID, LENGTH, VALUE). Reply: djir_user_params_reply_t. */
typedef struct djir_set_user_params {
    const uint8_t *params; /**< TLV list (build it with djir_tlv_append), at least one TLV */
    size_t len;
} djir_set_user_params_t;
int djir_set_user_params_pack(const djir_set_user_params_t *m, uint8_t *out, size_t cap, const char **bad_field);
int djir_set_user_params_unpack(const uint8_t *payload, size_t len, djir_set_user_params_t *out);

/** 0E/0B and 0E/0C reply body. Wire: return_code | TLVs. */
typedef struct djir_user_params_reply {
    uint8_t return_code;
    const uint8_t *params; /**< TLV list, may be empty */
    size_t len;
} djir_user_params_reply_t;
int djir_user_params_reply_pack(const djir_user_params_reply_t *m, uint8_t *out, size_t cap, const char **bad_field);
int djir_user_params_reply_unpack(const uint8_t *body, size_t len, djir_user_params_reply_t *out);

/* --- 0E/12 focus motor (several layouts) ------------------------------------------------ */
#define DJIR_FOCUS_GET_POSITION_LEN 2u
/** 0E/12 get_position (wire: 15 00). Returns 2, DJIR_E_ARG or DJIR_E_NOSPACE. Cost: O(1). */
int djir_focus_get_position_pack(uint8_t *out, size_t cap);

/** Any 0E/12 command, told apart by sub_command (DJIR_FOCUS_SET_POSITION, ...). */
typedef struct djir_focus_motor {
    uint8_t sub_command;
    djir_focus_set_position_t set_position;
    djir_focus_calibrate_t calibrate;
} djir_focus_motor_t;
int djir_focus_motor_unpack(const uint8_t *payload, size_t len, djir_focus_motor_t *out);

/** Any 0E/12 reply: sub_command DJIR_FOCUS_CALIBRATE or DJIR_FOCUS_GET_POSITION, or 0 for a
 *  bare 1-byte status reply (only return_code valid). */
typedef struct djir_focus_reply {
    uint8_t return_code;
    uint8_t sub_command;
    djir_focus_calibrate_reply_t calibrate;
    djir_focus_position_reply_t position;
} djir_focus_reply_t;
int djir_focus_reply_unpack(const uint8_t *body, size_t len, djir_focus_reply_t *out);

#ifdef __cplusplus
}
#endif
#endif /* DJIR_COMMANDS_H */

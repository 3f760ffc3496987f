/*
 * djir_message.h: messages in packets. The registry (CmdSet/CmdID to name), the two reply
 * layouts, and reading a whole packet as a typed command, reply or push (what the decode
 * driver, a logger or a gateway needs; a gimbal client normally calls one unpack function
 * from djir_commands.h directly).
 *
 * Reply layouts: "latest" (firmware since protocol 2.2.0.5): DATA = CmdSet, CmdID, body;
 * "legacy" (older firmware): DATA = body. A reply is latest when its first data byte is a
 * known CmdSet (0x0D, 0x0E) and it has at least 2 data bytes; a legacy body starts with a
 * return code (0x00, 0x01, 0x02, 0xFF), never a CmdSet.
 */
#ifndef DJIR_MESSAGE_H
#define DJIR_MESSAGE_H

#include "djir_commands.h"
#include "djir_packet.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Registry entry flags. */
#define DJIR_REG_HAS_REPLY 0x01u /**< the gimbal answers (some form of) this command */
#define DJIR_REG_PUSH 0x02u      /**< a gimbal-to-host push (0E/08, 0E/10) */

typedef struct djir_registry_entry {
    uint8_t cmd_set;
    uint8_t cmd_id;
    uint8_t flags;
    const char *name; /**< the registry name, e.g. "position_control" (static) */
} djir_registry_entry_t;

/** The entry for CmdSet/CmdID, or NULL when it is not in the registry. Cost: O(1). */
const djir_registry_entry_t *djir_registry_lookup(uint8_t cmd_set, uint8_t cmd_id);

/** Whether b is a CmdSet of this protocol (0x0D or 0x0E). Cost: O(1). */
int djir_is_cmd_set(uint8_t b);

typedef enum djir_layout {
    DJIR_LAYOUT_NONE = 0, /**< commands */
    DJIR_LAYOUT_LATEST,
    DJIR_LAYOUT_LEGACY
} djir_layout_t;

/** The layout of a reply's DATA (see above). Cost: O(1). */
djir_layout_t djir_reply_layout(const uint8_t *data, size_t len);

/** Which member of djir_message_t.u is valid. */
typedef enum djir_msg_type {
    /* <codegen:msg_type> generated from protocol/spec.py by python/tools/codegen.py (make gen); do not edit */
    /* clang-format off */
    DJIR_MSG_NONE = 0,
    /* commands and pushes */
    DJIR_MSG_POSITION_CONTROL,
    DJIR_MSG_SPEED_CONTROL,
    DJIR_MSG_GET_ANGLES,
    DJIR_MSG_SET_ANGLE_LIMITS,
    DJIR_MSG_GET_ANGLE_LIMITS,
    DJIR_MSG_SET_MOTOR_STIFFNESS,
    DJIR_MSG_GET_MOTOR_STIFFNESS,
    DJIR_MSG_SET_PUSH,
    DJIR_MSG_PARAMETER_PUSH,
    DJIR_MSG_MODULE_VERSION,
    DJIR_MSG_EXTERNAL_CONTROL,
    DJIR_MSG_GET_USER_PARAMS,
    DJIR_MSG_SET_USER_PARAMS,
    DJIR_MSG_SET_OPERATING_MODE,
    DJIR_MSG_RECENTER_SELFIE_FOLLOW,
    DJIR_MSG_AUTO_TUNE,
    DJIR_MSG_AUTO_TUNE_STATUS,
    DJIR_MSG_ACTIVE_TRACK,
    DJIR_MSG_FOCUS_MOTOR,
    DJIR_MSG_CAMERA_CONTROL,
    DJIR_MSG_GET_CAMERA_STATUS,
    /* replies */
    DJIR_MSG_STATUS_REPLY,
    DJIR_MSG_ANGLES_REPLY,
    DJIR_MSG_ANGLE_LIMITS_REPLY,
    DJIR_MSG_MOTOR_STIFFNESS_REPLY,
    DJIR_MSG_MODULE_VERSION_REPLY,
    DJIR_MSG_USER_PARAMS_REPLY,
    DJIR_MSG_FOCUS_REPLY,
    DJIR_MSG_CAMERA_STATUS_REPLY
    /* clang-format on */
    /* </codegen:msg_type> */
} djir_msg_type_t;

typedef struct djir_message {
    djir_msg_type_t type;
    union {
        /* <codegen:msg_union> generated from protocol/spec.py by python/tools/codegen.py (make gen); do not edit */
        /* clang-format off */
        djir_position_control_t position_control;
        djir_speed_control_t speed_control;
        djir_get_angles_t get_angles;
        djir_set_angle_limits_t set_angle_limits;
        djir_get_angle_limits_t get_angle_limits;
        djir_set_motor_stiffness_t set_motor_stiffness;
        djir_get_motor_stiffness_t get_motor_stiffness;
        djir_set_push_t set_push;
        djir_parameter_push_t parameter_push;
        djir_module_version_t module_version;
        djir_external_control_t external_control;
        djir_get_user_params_t get_user_params;
        djir_set_user_params_t set_user_params;
        djir_set_operating_mode_t set_operating_mode;
        djir_recenter_selfie_follow_t recenter_selfie_follow;
        djir_auto_tune_t auto_tune;
        djir_auto_tune_status_t auto_tune_status;
        djir_active_track_t active_track;
        djir_focus_motor_t focus_motor;
        djir_camera_control_t camera_control;
        djir_get_camera_status_t get_camera_status;
        djir_status_reply_t status_reply;
        djir_angles_reply_t angles_reply;
        djir_angle_limits_reply_t angle_limits_reply;
        djir_motor_stiffness_reply_t motor_stiffness_reply;
        djir_module_version_reply_t module_version_reply;
        djir_user_params_reply_t user_params_reply;
        djir_focus_reply_t focus_reply;
        djir_camera_status_reply_t camera_status_reply;
        /* clang-format on */
        /* </codegen:msg_union> */
    } u;
} djir_message_t;

/** Why a packet could not be read as a message (names as in the decode-driver JSON). */
typedef enum djir_decode_status {
    DJIR_DECODE_OK = 0,
    DJIR_DECODE_ENCRYPTED,       /**< "encrypted": ENC != 0, nothing decoded */
    DJIR_DECODE_UNKNOWN_COMMAND, /**< "unknown_command": CmdSet/CmdID not in the registry */
    DJIR_DECODE_UNPAIRED_REPLY,  /**< "unpaired_reply": legacy reply, no command known */
    DJIR_DECODE_BAD_PAYLOAD      /**< "bad_payload": wrong length or a value out of range */
} djir_decode_status_t;

typedef struct djir_decoded {
    djir_decode_status_t status;
    int has_cmd; /**< cmd_set/cmd_id known */
    uint8_t cmd_set;
    uint8_t cmd_id;
    const djir_registry_entry_t *entry; /**< NULL when unknown */
    djir_layout_t layout;               /**< replies only */
    const uint8_t *payload;             /**< command payload / reply body (borrowed) */
    size_t payload_len;
    djir_message_t msg; /**< valid when status is DJIR_DECODE_OK */
} djir_decoded_t;

/** A reply's pairing: the command (CmdSet, CmdID) sent with its SEQ, if known. */
typedef struct djir_request {
    int known;
    uint8_t cmd_set;
    uint8_t cmd_id;
} djir_request_t;

/**
 * Read packet `p` as a message. For a reply, `request` (may be NULL) says which command has
 * the same SEQ; a legacy reply cannot be decoded without it. A reply whose decode fails but
 * whose first body byte is a return code other than success is a cut-short failure reply:
 * it decodes as DJIR_MSG_STATUS_REPLY. Always fills *out (pointers borrow from p->data) and
 * returns DJIR_OK, or DJIR_E_ARG for NULL p/out. Cost: O(p->data_len).
 */
int djir_decode(const djir_packet_t *p, const djir_request_t *request, djir_decoded_t *out);

/**
 * Decode a command/push payload for CmdSet/CmdID into *msg. Returns DJIR_OK,
 * DJIR_E_UNKNOWN, or the unpack function's error. Cost: O(len).
 */
int djir_decode_command(uint8_t cmd_set, uint8_t cmd_id, const uint8_t *payload, size_t len, djir_message_t *msg);

/**
 * Decode a reply body to CmdSet/CmdID into *msg, with the cut-short rule above. Returns
 * DJIR_OK, DJIR_E_UNKNOWN, DJIR_E_VALUE (the command is never answered) or the unpack
 * function's error. Cost: O(len).
 */
int djir_decode_reply(uint8_t cmd_set, uint8_t cmd_id, const uint8_t *body, size_t len, djir_message_t *msg);

#ifdef __cplusplus
}
#endif
#endif /* DJIR_MESSAGE_H */

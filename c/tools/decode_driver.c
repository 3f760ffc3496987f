/* decode_driver.c: the decode driver (see decode_driver.h and vectors/README.md). */
#include "decode_driver.h"

#include <stdio.h>
#include <string.h>

/* --- output buffer ------------------------------------------------------------------------- */

static void put(dd_driver_t *d, const char *s, size_t n)
{
    if (d->pos + n >= DD_LINE_CAP) {
        d->overflow = 1;
        return;
    }
    memcpy(d->line + d->pos, s, n);
    d->pos += n;
}

static void puts_(dd_driver_t *d, const char *s)
{
    put(d, s, strlen(s));
}

static void put_int(dd_driver_t *d, long v)
{
    char tmp[32];
    int n = snprintf(tmp, sizeof(tmp), "%ld", v);
    put(d, tmp, (size_t)n);
}

static void put_tenths(dd_driver_t *d, long v)
{
    char tmp[32];
    unsigned long a = (unsigned long)(v < 0 ? -v : v);
    int n = snprintf(tmp, sizeof(tmp), "%s%lu.%lu", v < 0 ? "-" : "", a / 10u, a % 10u);
    put(d, tmp, (size_t)n);
}

static void put_hex(dd_driver_t *d, const uint8_t *b, size_t n)
{
    static const char digits[] = "0123456789abcdef";
    size_t i;
    for (i = 0; i < n; i++) {
        char two[2];
        two[0] = digits[b[i] >> 4];
        two[1] = digits[b[i] & 15u];
        put(d, two, 2);
    }
}

static void put_str(dd_driver_t *d, const char *s)
{
    put(d, "\"", 1);
    puts_(d, s);
    put(d, "\"", 1);
}

static void key(dd_driver_t *d, const char *k)
{
    if (d->line[d->pos - 1] != '{' && d->line[d->pos - 1] != '[') {
        put(d, ",", 1);
    }
    put_str(d, k);
    put(d, ":", 1);
}

static void emit(dd_driver_t *d)
{
    if (d->overflow) {
        static const char msg[] = "{\"error\":\"driver_line_overflow\"}";
        d->out(d->ctx, msg, sizeof(msg) - 1);
    } else {
        d->out(d->ctx, d->line, d->pos);
    }
    d->pos = 0;
    d->overflow = 0;
}

/* --- enumeration names ------------------------------------------------------------------------ */

typedef struct {
    unsigned value;
    const char *name;
} enum_name_t;

/* <codegen:names> generated from protocol/spec.py by python/tools/codegen.py (make gen); do not edit */
/* clang-format off */
static const enum_name_t E_RETURN_CODE[] = {{0x00, "success"}, {0x01, "parse_error"}, {0x02, "execution_failed"}, {0xFF, "undefined_error"}, {0, NULL}};
static const enum_name_t E_ANGLE_QUERY[] = {{0x00, "none"}, {0x01, "attitude"}, {0x02, "joint"}, {0, NULL}};
static const enum_name_t E_ANGLE_TYPE[] = {{0x00, "not_ready"}, {0x01, "attitude"}, {0x02, "joint"}, {0, NULL}};
static const enum_name_t E_PUSH_ACTION[] = {{0x00, "none"}, {0x01, "enable"}, {0x02, "disable"}, {0, NULL}};
static const enum_name_t E_CONTROLLER_TYPE[] = {{0x00, "unknown"}, {0x01, "joystick"}, {0x02, "dial"}, {0, NULL}};
static const enum_name_t E_ORIENTATION[] = {{0x00, "none"}, {0x01, "landscape"}, {0x02, "landscape_180"}, {0x03, "portrait_90"}, {0x04, "portrait_minus_90"}, {0x05, "toggle"}, {0xFF, "default"}, {0, NULL}};
static const enum_name_t E_FOLLOW_MODE[] = {{0x00, "lock"}, {0x02, "yaw_follow"}, {0x03, "sport"}, {0xFE, "unchanged"}, {0, NULL}};
static const enum_name_t E_MODE_ACTION[] = {{0x00, "none"}, {0x01, "recenter"}, {0x02, "selfie"}, {0, NULL}};
static const enum_name_t E_AUTO_TUNE_TYPE[] = {{0x00, "default"}, {0x01, "single_attitude"}, {0, NULL}};
static const enum_name_t E_AUTO_TUNE_STATE[] = {{0x00, "none"}, {0x01, "running"}, {0x02, "done"}, {0x03, "error"}, {0, NULL}};
static const enum_name_t E_TRACK_ACTION[] = {{0x03, "toggle"}, {0, NULL}};
static const enum_name_t E_FOCUS_SUB_COMMAND[] = {{0x01, "set_position"}, {0x02, "calibrate"}, {0x15, "get_position"}, {0, NULL}};
static const enum_name_t E_FOCUS_CALIBRATION[] = {{0x00, "none"}, {0x01, "auto"}, {0x02, "manual"}, {0x04, "set_min"}, {0x05, "set_max"}, {0x06, "stop"}, {0, NULL}};
static const enum_name_t E_FOCUS_RESULT[] = {{0x00, "ok"}, {0x01, "failed"}, {0, NULL}};
static const enum_name_t E_FOCUS_CALIBRATION_STATE[] = {{0x01, "none"}, {0x02, "calibrating"}, {0x03, "done"}, {0, NULL}};
static const enum_name_t E_CAMERA_COMMAND[] = {{0x01, "shutter"}, {0x02, "stop_shutter"}, {0x03, "start_recording"}, {0x04, "stop_recording"}, {0x05, "center_focus"}, {0x0B, "end_center_focus"}, {0, NULL}};
static const enum_name_t E_CAMERA_STATUS_QUERY[] = {{0x01, "recording_state"}, {0, NULL}};
static const enum_name_t E_RECORDING_STATE[] = {{0x00, "not_recording"}, {0x02, "recording"}, {0, NULL}};
static const enum_name_t E_ROLL_MODE[] = {{0x00, "three_axis"}, {0x01, "two_axis"}, {0x02, "roll_360"}, {0x03, "roll_360_3d"}, {0, NULL}};
/* clang-format on */
/* </codegen:names> */

static void f_enum(dd_driver_t *d, const char *k, const enum_name_t *t, unsigned v)
{
    key(d, k);
    for (; t->name != NULL; t++) {
        if (t->value == v) {
            put_str(d, t->name);
            return;
        }
    }
    {
        char tmp[32];
        int n = snprintf(tmp, sizeof(tmp), "\"unknown_0x%02x\"", v);
        put(d, tmp, (size_t)n);
    }
}

static void f_int(dd_driver_t *d, const char *k, long v)
{
    key(d, k);
    put_int(d, v);
}

static void f_tenths(dd_driver_t *d, const char *k, long v)
{
    key(d, k);
    put_tenths(d, v);
}

static void f_bool(dd_driver_t *d, const char *k, int v)
{
    key(d, k);
    puts_(d, v ? "true" : "false");
}

static void f_version(dd_driver_t *d, const char *k, uint32_t v)
{
    char tmp[40];
    int n = snprintf(tmp, sizeof(tmp), "\"%02u.%02u.%02u.%02u\"", (unsigned)(v >> 24), (unsigned)((v >> 16) & 255u),
                     (unsigned)((v >> 8) & 255u), (unsigned)(v & 255u));
    key(d, k);
    put(d, tmp, (size_t)n);
}

static void f_params(dd_driver_t *d, const char *k, const uint8_t *tlvs, size_t len)
{
    size_t off = 0;
    djir_user_param_t prm;
    int first = 1;
    key(d, k);
    put(d, "[", 1);
    while (djir_tlv_next(tlvs, len, &off, &prm) == 1) {
        if (!first) {
            put(d, ",", 1);
        }
        first = 0;
        put(d, "{", 1);
        f_int(d, "id", prm.id);
        key(d, "name");
        switch (prm.kind) {
        case DJIR_PARAM_KIND_PARAMETER_TABLE: put_str(d, "parameter_table"); break;
        case DJIR_PARAM_KIND_FOLLOW_FUNCTION: put_str(d, "follow_function"); break;
        case DJIR_PARAM_KIND_MOTOR_FUNCTION: put_str(d, "motor_function"); break;
        default: puts_(d, "null"); break;
        }
        key(d, "raw");
        put(d, "\"", 1);
        put_hex(d, prm.value, prm.len);
        put(d, "\"", 1);
        switch (prm.kind) {
        case DJIR_PARAM_KIND_PARAMETER_TABLE: f_int(d, "table", prm.table); break;
        case DJIR_PARAM_KIND_FOLLOW_FUNCTION:
            f_enum(d, "roll_mode", E_ROLL_MODE, prm.roll_mode);
            f_int(d, "reserved", prm.reserved);
            break;
        case DJIR_PARAM_KIND_MOTOR_FUNCTION:
            f_bool(d, "motor_off", prm.motor_off);
            f_int(d, "reserved", prm.reserved);
            break;
        default: break;
        }
        put(d, "}", 1);
    }
    put(d, "]", 1);
}

static void render_fields(dd_driver_t *d, const djir_message_t *m)
{
    put(d, "{", 1);
    switch (m->type) {
        /* <codegen:render> generated from protocol/spec.py by python/tools/codegen.py (make gen); do not edit */
        /* clang-format off */
    case DJIR_MSG_POSITION_CONTROL: {
        const djir_position_control_t *x = &m->u.position_control;
        f_tenths(d, "yaw", x->yaw);
        f_tenths(d, "roll", x->roll);
        f_tenths(d, "pitch", x->pitch);
        f_bool(d, "absolute", x->absolute);
        f_bool(d, "ignore_yaw", x->ignore_yaw);
        f_bool(d, "ignore_roll", x->ignore_roll);
        f_bool(d, "ignore_pitch", x->ignore_pitch);
        f_tenths(d, "time_for_action", x->time_for_action);
        break;
    }
    case DJIR_MSG_SPEED_CONTROL: {
        const djir_speed_control_t *x = &m->u.speed_control;
        f_tenths(d, "yaw_speed", x->yaw_speed);
        f_tenths(d, "roll_speed", x->roll_speed);
        f_tenths(d, "pitch_speed", x->pitch_speed);
        f_bool(d, "take_control", x->take_control);
        f_bool(d, "ignore_focal_length", x->ignore_focal_length);
        break;
    }
    case DJIR_MSG_GET_ANGLES: {
        const djir_get_angles_t *x = &m->u.get_angles;
        f_enum(d, "query", E_ANGLE_QUERY, x->query);
        break;
    }
    case DJIR_MSG_SET_ANGLE_LIMITS: {
        const djir_set_angle_limits_t *x = &m->u.set_angle_limits;
        f_bool(d, "apply", x->apply);
        f_int(d, "pitch_max", x->pitch_max);
        f_int(d, "pitch_min", x->pitch_min);
        f_int(d, "yaw_max", x->yaw_max);
        f_int(d, "yaw_min", x->yaw_min);
        f_int(d, "roll_max", x->roll_max);
        f_int(d, "roll_min", x->roll_min);
        break;
    }
    case DJIR_MSG_GET_ANGLE_LIMITS: {
        const djir_get_angle_limits_t *x = &m->u.get_angle_limits;
        f_bool(d, "query", x->query);
        break;
    }
    case DJIR_MSG_SET_MOTOR_STIFFNESS: {
        const djir_set_motor_stiffness_t *x = &m->u.set_motor_stiffness;
        f_bool(d, "apply", x->apply);
        f_int(d, "pitch", x->pitch);
        f_int(d, "roll", x->roll);
        f_int(d, "yaw", x->yaw);
        break;
    }
    case DJIR_MSG_GET_MOTOR_STIFFNESS: {
        const djir_get_motor_stiffness_t *x = &m->u.get_motor_stiffness;
        f_bool(d, "query", x->query);
        break;
    }
    case DJIR_MSG_SET_PUSH: {
        const djir_set_push_t *x = &m->u.set_push;
        f_enum(d, "action", E_PUSH_ACTION, x->action);
        break;
    }
    case DJIR_MSG_PARAMETER_PUSH: {
        const djir_parameter_push_t *x = &m->u.parameter_push;
        f_bool(d, "angles_valid", x->angles_valid);
        f_bool(d, "limits_valid", x->limits_valid);
        f_bool(d, "stiffness_valid", x->stiffness_valid);
        f_tenths(d, "yaw", x->yaw);
        f_tenths(d, "roll", x->roll);
        f_tenths(d, "pitch", x->pitch);
        f_tenths(d, "joint_yaw", x->joint_yaw);
        f_tenths(d, "joint_roll", x->joint_roll);
        f_tenths(d, "joint_pitch", x->joint_pitch);
        f_int(d, "pitch_max", x->pitch_max);
        f_int(d, "pitch_min", x->pitch_min);
        f_int(d, "yaw_max", x->yaw_max);
        f_int(d, "yaw_min", x->yaw_min);
        f_int(d, "roll_max", x->roll_max);
        f_int(d, "roll_min", x->roll_min);
        f_int(d, "pitch_stiffness", x->pitch_stiffness);
        f_int(d, "yaw_stiffness", x->yaw_stiffness);
        f_int(d, "roll_stiffness", x->roll_stiffness);
        break;
    }
    case DJIR_MSG_SET_OPERATING_MODE: {
        const djir_set_operating_mode_t *x = &m->u.set_operating_mode;
        f_int(d, "operating_mode", x->operating_mode);
        f_enum(d, "orientation", E_ORIENTATION, x->orientation);
        break;
    }
    case DJIR_MSG_RECENTER_SELFIE_FOLLOW: {
        const djir_recenter_selfie_follow_t *x = &m->u.recenter_selfie_follow;
        f_enum(d, "mode", E_FOLLOW_MODE, x->mode);
        f_enum(d, "action", E_MODE_ACTION, x->action);
        break;
    }
    case DJIR_MSG_AUTO_TUNE: {
        const djir_auto_tune_t *x = &m->u.auto_tune;
        f_bool(d, "start", x->start);
        f_enum(d, "tune_type", E_AUTO_TUNE_TYPE, x->tune_type);
        break;
    }
    case DJIR_MSG_AUTO_TUNE_STATUS: {
        const djir_auto_tune_status_t *x = &m->u.auto_tune_status;
        f_enum(d, "status", E_AUTO_TUNE_STATE, x->status);
        f_int(d, "progress", x->progress);
        f_int(d, "error_code", (long)x->error_code);
        break;
    }
    case DJIR_MSG_ACTIVE_TRACK: {
        const djir_active_track_t *x = &m->u.active_track;
        f_enum(d, "action", E_TRACK_ACTION, x->action);
        break;
    }
    case DJIR_MSG_CAMERA_CONTROL: {
        const djir_camera_control_t *x = &m->u.camera_control;
        f_enum(d, "command", E_CAMERA_COMMAND, x->command);
        break;
    }
    case DJIR_MSG_GET_CAMERA_STATUS: {
        const djir_get_camera_status_t *x = &m->u.get_camera_status;
        f_enum(d, "query", E_CAMERA_STATUS_QUERY, x->query);
        break;
    }
    case DJIR_MSG_STATUS_REPLY: {
        const djir_status_reply_t *x = &m->u.status_reply;
        f_enum(d, "return_code", E_RETURN_CODE, x->return_code);
        break;
    }
    case DJIR_MSG_ANGLES_REPLY: {
        const djir_angles_reply_t *x = &m->u.angles_reply;
        f_enum(d, "return_code", E_RETURN_CODE, x->return_code);
        f_enum(d, "data_type", E_ANGLE_TYPE, x->data_type);
        f_tenths(d, "yaw", x->yaw);
        f_tenths(d, "roll", x->roll);
        f_tenths(d, "pitch", x->pitch);
        break;
    }
    case DJIR_MSG_ANGLE_LIMITS_REPLY: {
        const djir_angle_limits_reply_t *x = &m->u.angle_limits_reply;
        f_enum(d, "return_code", E_RETURN_CODE, x->return_code);
        f_int(d, "pitch_max", x->pitch_max);
        f_int(d, "pitch_min", x->pitch_min);
        f_int(d, "yaw_max", x->yaw_max);
        f_int(d, "yaw_min", x->yaw_min);
        f_int(d, "roll_max", x->roll_max);
        f_int(d, "roll_min", x->roll_min);
        break;
    }
    case DJIR_MSG_MOTOR_STIFFNESS_REPLY: {
        const djir_motor_stiffness_reply_t *x = &m->u.motor_stiffness_reply;
        f_enum(d, "return_code", E_RETURN_CODE, x->return_code);
        f_int(d, "pitch", x->pitch);
        f_int(d, "yaw", x->yaw);
        f_int(d, "roll", x->roll);
        break;
    }
    case DJIR_MSG_MODULE_VERSION_REPLY: {
        const djir_module_version_reply_t *x = &m->u.module_version_reply;
        f_enum(d, "return_code", E_RETURN_CODE, x->return_code);
        f_int(d, "device_id", (long)x->device_id);
        f_version(d, "version", x->version);
        break;
    }
    case DJIR_MSG_CAMERA_STATUS_REPLY: {
        const djir_camera_status_reply_t *x = &m->u.camera_status_reply;
        f_enum(d, "return_code", E_RETURN_CODE, x->return_code);
        f_enum(d, "status", E_RECORDING_STATE, x->status);
        break;
    }
        /* clang-format on */
        /* </codegen:render> */
    case DJIR_MSG_MODULE_VERSION: {
        const djir_module_version_t *x = &m->u.module_version;
        f_int(d, "device_id", (long)x->device_id);
        if (x->has_version) {
            f_version(d, "version", x->version);
        } else {
            key(d, "version");
            puts_(d, "null");
        }
        break;
    }
    case DJIR_MSG_EXTERNAL_CONTROL: {
        const djir_external_control_t *x = &m->u.external_control;
        f_enum(d, "device_type", E_CONTROLLER_TYPE, x->device_type);
        if (x->device_type == DJIR_CONTROLLER_JOYSTICK) {
            f_int(d, "pitch_speed", x->joystick.pitch_speed);
            f_int(d, "roll_speed", x->joystick.roll_speed);
            f_int(d, "yaw_speed", x->joystick.yaw_speed);
        } else {
            f_int(d, "dial_speed", x->dial.dial_speed);
        }
        break;
    }
    case DJIR_MSG_GET_USER_PARAMS: {
        size_t i;
        key(d, "ids");
        put(d, "[", 1);
        for (i = 0; i < m->u.get_user_params.count; i++) {
            if (i > 0) {
                put(d, ",", 1);
            }
            put_int(d, m->u.get_user_params.ids[i]);
        }
        put(d, "]", 1);
        break;
    }
    case DJIR_MSG_SET_USER_PARAMS: f_params(d, "params", m->u.set_user_params.params, m->u.set_user_params.len); break;
    case DJIR_MSG_FOCUS_MOTOR: {
        const djir_focus_motor_t *x = &m->u.focus_motor;
        f_enum(d, "sub_command", E_FOCUS_SUB_COMMAND, x->sub_command);
        if (x->sub_command == DJIR_FOCUS_SET_POSITION) {
            f_int(d, "position", x->set_position.position);
        } else if (x->sub_command == DJIR_FOCUS_CALIBRATE) {
            f_enum(d, "operation", E_FOCUS_CALIBRATION, x->calibrate.operation);
        }
        break;
    }
    case DJIR_MSG_USER_PARAMS_REPLY:
        f_enum(d, "return_code", E_RETURN_CODE, m->u.user_params_reply.return_code);
        f_params(d, "params", m->u.user_params_reply.params, m->u.user_params_reply.len);
        break;
    case DJIR_MSG_FOCUS_REPLY: {
        const djir_focus_reply_t *x = &m->u.focus_reply;
        f_enum(d, "return_code", E_RETURN_CODE, x->return_code);
        if (x->sub_command == DJIR_FOCUS_CALIBRATE) {
            f_enum(d, "sub_command", E_FOCUS_SUB_COMMAND, x->sub_command);
            f_int(d, "motor_type", x->calibrate.motor_type);
            f_enum(d, "result", E_FOCUS_RESULT, x->calibrate.result);
        } else if (x->sub_command == DJIR_FOCUS_GET_POSITION) {
            f_enum(d, "sub_command", E_FOCUS_SUB_COMMAND, x->sub_command);
            f_int(d, "motor_type", x->position.motor_type);
            f_enum(d, "calibration", E_FOCUS_CALIBRATION_STATE, x->position.calibration);
            f_int(d, "position", (long)x->position.position);
        }
        break;
    }
    default: break;
    }
    put(d, "}", 1);
}

/* --- packets and events ------------------------------------------------------------------- */

static void put_can_id(dd_driver_t *d, int can_id)
{
    key(d, "can_id");
    if (can_id < 0) {
        puts_(d, "null");
    } else {
        put_int(d, can_id);
    }
}

static void render_packet(dd_driver_t *d, int can_id, const djir_packet_t *p)
{
    djir_request_t req;
    djir_decoded_t dec;
    static const char *const errors[] = {NULL, "encrypted", "unknown_command", "unpaired_reply", "bad_payload"};
    req.known = 0;
    req.cmd_set = 0;
    req.cmd_id = 0;
    if (DJIR_PACKET_IS_REPLY(p) && d->req_known[p->seq]) {
        req.known = 1;
        req.cmd_set = d->req_set[p->seq];
        req.cmd_id = d->req_id[p->seq];
    }
    (void)djir_decode(p, &req, &dec);
    if (!DJIR_PACKET_IS_REPLY(p) && dec.has_cmd) {
        d->req_known[p->seq] = 1;
        d->req_set[p->seq] = dec.cmd_set;
        d->req_id[p->seq] = dec.cmd_id;
    }
    d->pos = 0;
    put(d, "{", 1);
    put_can_id(d, can_id);
    f_int(d, "seq", p->seq);
    f_int(d, "cmd_type", p->cmd_type);
    f_bool(d, "is_reply", DJIR_PACKET_IS_REPLY(p));
    f_int(d, "enc", p->enc);
    key(d, "cmd_set");
    if (dec.has_cmd) {
        put_int(d, dec.cmd_set);
    } else {
        puts_(d, "null");
    }
    key(d, "cmd_id");
    if (dec.has_cmd) {
        put_int(d, dec.cmd_id);
    } else {
        puts_(d, "null");
    }
    key(d, "name");
    if (dec.entry != NULL) {
        put_str(d, dec.entry->name);
    } else {
        puts_(d, "null");
    }
    key(d, "layout");
    if (dec.layout == DJIR_LAYOUT_LATEST) {
        put_str(d, "latest");
    } else if (dec.layout == DJIR_LAYOUT_LEGACY) {
        put_str(d, "legacy");
    } else {
        puts_(d, "null");
    }
    key(d, "payload");
    put(d, "\"", 1);
    put_hex(d, dec.payload, dec.payload_len);
    put(d, "\"", 1);
    key(d, "fields");
    if (dec.status == DJIR_DECODE_OK) {
        render_fields(d, &dec.msg);
    } else {
        puts_(d, "null");
        key(d, "error");
        put_str(d, errors[dec.status]);
    }
    put(d, "}", 1);
    emit(d);
}

static void render_event(dd_driver_t *d, int can_id, const djir_stream_event_t *ev)
{
    const char *kind;
    if (ev->kind == DJIR_EV_PACKET) {
        render_packet(d, can_id, &ev->packet);
        return;
    }
    switch (ev->kind) {
    case DJIR_EV_SKIPPED: kind = "skipped"; break;
    case DJIR_EV_BAD_LENGTH: kind = "bad_length"; break;
    case DJIR_EV_BAD_CRC16: kind = "bad_crc16"; break;
    case DJIR_EV_BAD_CRC32: kind = "bad_crc32"; break;
    case DJIR_EV_TRUNCATED: kind = "truncated"; break;
    default: return;
    }
    d->pos = 0;
    put(d, "{", 1);
    key(d, "error");
    put_str(d, kind);
    put_can_id(d, can_id);
    if (ev->kind == DJIR_EV_SKIPPED || ev->kind == DJIR_EV_TRUNCATED) {
        f_int(d, "bytes", (long)ev->nbytes);
    }
    put(d, "}", 1);
    emit(d);
}

/* --- input ---------------------------------------------------------------------------------- */

int dd_init(dd_driver_t *d, uint16_t max_len, dd_out_fn out, void *ctx)
{
    if (d == NULL || out == NULL || max_len < DJIR_MIN_PACKET_LEN || max_len > DJIR_MAX_PACKET_LEN) {
        return DJIR_E_ARG;
    }
    memset(d->req_known, 0, sizeof(d->req_known));
    d->max_len = max_len;
    d->nstreams = 0;
    d->foreign_frames = 0;
    d->bad_lines = 0;
    d->lineno = 0;
    d->out = out;
    d->ctx = ctx;
    d->pos = 0;
    d->overflow = 0;
    return DJIR_OK;
}

static void feed_bytes(dd_driver_t *d, int can_id, const uint8_t *data, size_t len)
{
    dd_stream_t *st = NULL;
    djir_stream_event_t ev;
    int i;
    for (i = 0; i < d->nstreams; i++) {
        if (d->streams[i].can_id == can_id) {
            st = &d->streams[i];
        }
    }
    if (st == NULL) {
        st = &d->streams[d->nstreams++];
        st->can_id = can_id;
        (void)djir_stream_init(&st->stream, st->buf, d->max_len);
    }
    for (;;) {
        size_t n = djir_stream_feed(&st->stream, data, len, &ev);
        data += n;
        len -= n;
        if (ev.kind == DJIR_EV_NONE) {
            break;
        }
        render_event(d, can_id, &ev);
    }
}

/* Whitespace (vectors/README.md, "Input"): space, TAB, LF, VT, FF and CR only. */
static int is_space(char c)
{
    return c == ' ' || (c >= '\t' && c <= '\r');
}

static int is_hex(char c)
{
    return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
}

static int is_digit(char c)
{
    return c >= '0' && c <= '9';
}

static unsigned hexval(char c)
{
    if (c >= '0' && c <= '9') {
        return (unsigned)(c - '0');
    }
    if (c >= 'a' && c <= 'f') {
        return (unsigned)(c - 'a' + 10);
    }
    return (unsigned)(c - 'A' + 10);
}

static void bad_line(dd_driver_t *d)
{
    d->bad_lines++;
    d->pos = 0;
    put(d, "{", 1);
    key(d, "error");
    put_str(d, "bad_line");
    f_int(d, "line", (long)d->lineno);
    put(d, "}", 1);
    emit(d);
}

/* `(\d+(\.\d+)?)` exactly */
static int is_timestamp(const char *s, size_t n)
{
    size_t i = 1;
    size_t start;
    if (n < 3 || s[0] != '(' || s[n - 1] != ')') {
        return 0;
    }
    start = i;
    while (i < n - 1 && is_digit(s[i])) {
        i++;
    }
    if (i == start) {
        return 0;
    }
    if (i < n - 1 && s[i] == '.') {
        i++;
        start = i;
        while (i < n - 1 && is_digit(s[i])) {
            i++;
        }
        if (i == start) {
            return 0;
        }
    }
    return i == n - 1;
}

void dd_feed_line(dd_driver_t *d, const char *text, size_t len)
{
    const char *s;
    size_t n;
    const char *frame = NULL;
    size_t frame_len = 0;
    int candump = 0;
    size_t i;
    d->lineno++;
    while (len > 0 && is_space(text[0])) {
        text++;
        len--;
    }
    while (len > 0 && is_space(text[len - 1])) {
        len--;
    }
    if (len == 0 || text[0] == '#') {
        return;
    }
    /* candump: three whitespace-separated tokens, the first a (timestamp) */
    {
        const char *tok[4];
        size_t tlen[4];
        int ntok = 0;
        i = 0;
        while (i < len && ntok < 4) {
            size_t st;
            while (i < len && is_space(text[i])) {
                i++;
            }
            if (i >= len) {
                break;
            }
            st = i;
            while (i < len && !is_space(text[i])) {
                i++;
            }
            tok[ntok] = text + st;
            tlen[ntok] = i - st;
            ntok++;
        }
        if (ntok == 3 && is_timestamp(tok[0], tlen[0])) {
            candump = 1;
            frame = tok[2];
            frame_len = tlen[2];
        }
    }
    s = candump ? frame : text;
    n = candump ? frame_len : len;
    /* ID#HEX with a 3- or 8-digit ID */
    {
        size_t hash = 0;
        int ok = 0;
        while (hash < n && is_hex(s[hash])) {
            hash++;
        }
        if (hash < n && s[hash] == '#' && (hash == 3 || hash == 8)) {
            ok = 1;
            for (i = hash + 1; i < n; i++) {
                if (!is_hex(s[i])) {
                    ok = 0;
                    break;
                }
            }
        }
        if (ok) {
            size_t dlen = n - hash - 1;
            uint8_t bytes[8];
            unsigned long id = 0;
            if (dlen % 2 != 0 || dlen > 16) {
                bad_line(d);
                return;
            }
            for (i = 0; i < hash; i++) {
                id = id * 16u + hexval(s[i]);
            }
            if (hash == 8 || (id != DJIR_CAN_ID_GIMBAL_TX && id != DJIR_CAN_ID_HOST_TX)) {
                d->foreign_frames++;
                d->pos = 0;
                put(d, "{", 1);
                key(d, "error");
                put_str(d, "foreign_id");
                f_int(d, "can_id", (long)id);
                put(d, "}", 1);
                emit(d);
                return;
            }
            for (i = 0; i < dlen / 2; i++) {
                bytes[i] = (uint8_t)(hexval(s[hash + 1 + 2 * i]) * 16u + hexval(s[hash + 2 + 2 * i]));
            }
            feed_bytes(d, (int)id, bytes, dlen / 2);
            return;
        }
    }
    if (!candump) {
        /* hex bytes, spaces optional */
        size_t digits = 0;
        int ok = 1;
        for (i = 0; i < len; i++) {
            if (is_hex(text[i])) {
                digits++;
            } else if (!is_space(text[i])) {
                ok = 0;
                break;
            }
        }
        if (ok && digits % 2 == 0) {
            uint8_t chunk[256];
            size_t k = 0;
            unsigned hi = 0;
            int half = 0;
            for (i = 0; i < len; i++) {
                if (!is_hex(text[i])) {
                    continue;
                }
                if (!half) {
                    hi = hexval(text[i]);
                    half = 1;
                } else {
                    chunk[k++] = (uint8_t)(hi * 16u + hexval(text[i]));
                    half = 0;
                    if (k == sizeof(chunk)) {
                        feed_bytes(d, -1, chunk, k);
                        k = 0;
                    }
                }
            }
            feed_bytes(d, -1, chunk, k);
            return;
        }
    }
    bad_line(d);
}

void dd_finish(dd_driver_t *d)
{
    int i;
    djir_stream_event_t ev;
    for (i = 0; i < d->nstreams; i++) {
        while (djir_stream_flush(&d->streams[i].stream, &ev)) {
            render_event(d, d->streams[i].can_id, &ev);
        }
    }
}

void dd_stats(dd_driver_t *d)
{
    djir_stream_stats_t t;
    int i;
    memset(&t, 0, sizeof(t));
    for (i = 0; i < d->nstreams; i++) {
        const djir_stream_stats_t *s = &d->streams[i].stream.stats;
        t.packets += s->packets;
        t.bad_crc16 += s->bad_crc16;
        t.bad_crc32 += s->bad_crc32;
        t.bad_length += s->bad_length;
        t.skipped_bytes += s->skipped_bytes;
        t.truncated += s->truncated;
    }
    d->pos = 0;
    puts_(d, "{\"stats\":{");
    f_int(d, "packets", (long)t.packets);
    f_int(d, "bad_crc16", (long)t.bad_crc16);
    f_int(d, "bad_crc32", (long)t.bad_crc32);
    f_int(d, "bad_length", (long)t.bad_length);
    f_int(d, "skipped_bytes", (long)t.skipped_bytes);
    f_int(d, "truncated", (long)t.truncated);
    f_int(d, "foreign_frames", (long)d->foreign_frames);
    f_int(d, "bad_lines", (long)d->bad_lines);
    puts_(d, "}}");
    emit(d);
}

void dd_run(dd_driver_t *d, const char *input, size_t len, int stats)
{
    size_t start = 0;
    size_t i = 0;
    while (i < len) {
        if (input[i] == '\n') { /* lines end at LF only; a lone CR is whitespace */
            dd_feed_line(d, input + start, i - start);
            i++;
            start = i;
        } else {
            i++;
        }
    }
    if (start < len) {
        dd_feed_line(d, input + start, len - start);
    }
    dd_finish(d);
    if (stats) {
        dd_stats(d);
    }
}

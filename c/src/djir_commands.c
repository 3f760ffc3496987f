/* djir_commands.c: pack/unpack of every message (see djir_commands.h). */
#include "djir_commands.h"

#include <string.h>

/* --- helpers ------------------------------------------------------------------------------ */

static int range_error(const char **bad_field, const char *name)
{
    if (bad_field != NULL) {
        *bad_field = name;
    }
    return DJIR_E_RANGE;
}

#define CHECK(cond, name)                                                                                              \
    do {                                                                                                               \
        if (!(cond)) {                                                                                                 \
            return range_error(bad_field, (name));                                                                     \
        }                                                                                                              \
    } while (0)

/* Arguments and room; the caller's fields are validated before this is evaluated. */
static int room(const void *m, const uint8_t *out, size_t cap, size_t need)
{
    if (m == NULL || out == NULL) {
        return DJIR_E_ARG;
    }
    return cap < need ? DJIR_E_NOSPACE : DJIR_OK;
}

#define ROOM(need)                                                                                                     \
    do {                                                                                                               \
        int room_rc_ = room(m, out, cap, (need));                                                                      \
        if (room_rc_ != DJIR_OK) {                                                                                     \
            return room_rc_;                                                                                           \
        }                                                                                                              \
    } while (0)

#define ARGS()                                                                                                         \
    do {                                                                                                               \
        if (m == NULL || out == NULL) {                                                                                \
            return DJIR_E_ARG;                                                                                         \
        }                                                                                                              \
    } while (0)

#define UNPACK_ARGS()                                                                                                  \
    do {                                                                                                               \
        if ((p == NULL && len > 0u) || out == NULL) {                                                                  \
            return DJIR_E_ARG;                                                                                         \
        }                                                                                                              \
    } while (0)

static void put16(uint8_t *p, int32_t v)
{
    uint16_t u = (uint16_t)(v & 0xFFFF);
    p[0] = (uint8_t)(u & 0xFFu);
    p[1] = (uint8_t)(u >> 8);
}

static void put32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)((v >> 8) & 0xFFu);
    p[2] = (uint8_t)((v >> 16) & 0xFFu);
    p[3] = (uint8_t)(v >> 24);
}

static int16_t get_i16(const uint8_t *p)
{
    uint16_t u = (uint16_t)((unsigned)p[0] | ((unsigned)p[1] << 8));
    return (int16_t)(u >= 0x8000u ? (int32_t)u - 0x10000 : (int32_t)u);
}

static uint16_t get_u16(const uint8_t *p)
{
    return (uint16_t)((unsigned)p[0] | ((unsigned)p[1] << 8));
}

static uint32_t get_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

static int in_range(int32_t v, int32_t lo, int32_t hi)
{
    return v >= lo && v <= hi;
}

/* --- unit conversions ---------------------------------------------------------------------- */

int djir_to_tenths(double value, int32_t lo, int32_t hi, int32_t *out)
{
    double x;
    double limit;
    int32_t r;
    if (out == NULL) {
        return DJIR_E_ARG;
    }
    limit = ((lo < 0 ? -(double)lo : (double)lo) + (hi < 0 ? -(double)hi : (double)hi)) / 10.0 + 1.0;
    if (!(value == value) || value > limit || value < -limit) { /* NaN, inf, far out */
        return DJIR_E_RANGE;
    }
    x = value * 10.0;
    if (x > 2147483000.0 || x < -2147483000.0) {
        return DJIR_E_RANGE; /* outside int32 whatever lo/hi say */
    }
    /* Halves away from zero, exactly as Python's round_half_away: floor(|x| + 0.5) with the
       sign of x. |x| + 0.5 is positive and fits an int32 here, so the cast is that floor. */
    if (x >= 0.0) {
        r = (int32_t)(x + 0.5);
    } else {
        r = -(int32_t)(0.5 - x);
    }
    if (r < lo || r > hi) {
        return DJIR_E_RANGE;
    }
    *out = r;
    return DJIR_OK;
}

/* A symmetric ±limit (in tenths, within int16) conversion into an int16 field. */
static int to_tenths16(double value, int32_t limit, int16_t *out)
{
    int32_t v;
    int rc;
    if (out == NULL) {
        return DJIR_E_ARG;
    }
    rc = djir_to_tenths(value, -limit, limit, &v);
    if (rc == DJIR_OK) {
        *out = (int16_t)v;
    }
    return rc;
}

int djir_deg_to_tenths(double degrees, int16_t *out)
{
    return to_tenths16(degrees, DJIR_POSITION_LIMIT, out);
}

int djir_dps_to_tenths(double degrees_per_s, int16_t *out)
{
    return to_tenths16(degrees_per_s, DJIR_SPEED_LIMIT, out);
}

int djir_seconds_to_tenths(double seconds, uint8_t *out)
{
    int32_t v;
    int rc;
    if (out == NULL) {
        return DJIR_E_ARG;
    }
    rc = djir_to_tenths(seconds, 0, 255, &v);
    if (rc == DJIR_OK) {
        *out = (uint8_t)v;
    }
    return rc;
}

double djir_tenths_to_deg(int32_t tenths)
{
    return (double)tenths / 10.0;
}

/* --- plain messages (pack/unpack generated from the declaration) ------------------- */
/* <codegen:codecs> generated from protocol/spec.py by python/tools/codegen.py (make gen); do not edit */
/* clang-format off */
static int angle_query_ok(unsigned v)
{
    return v <= 2u;
}

static int push_action_ok(unsigned v)
{
    return v <= 2u;
}

static int orientation_ok(unsigned v)
{
    return v <= 5u || v == 0xFFu;
}

static int follow_mode_ok(unsigned v)
{
    return v == 0u || (v >= 2u && v <= 3u) || v == 0xFEu;
}

static int mode_action_ok(unsigned v)
{
    return v <= 2u;
}

static int auto_tune_type_ok(unsigned v)
{
    return v <= 1u;
}

static int track_action_ok(unsigned v)
{
    return v == 3u;
}

static int focus_calibration_ok(unsigned v)
{
    return v <= 2u || (v >= 4u && v <= 6u);
}

static int camera_command_ok(unsigned v)
{
    return (v >= 1u && v <= 5u) || v == 0x0Bu;
}

static int camera_status_query_ok(unsigned v)
{
    return v == 1u;
}

/* position_control */
int djir_position_control_pack(const djir_position_control_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    ARGS();
    CHECK(in_range(m->yaw, -1800, 1800), "yaw");
    CHECK(in_range(m->roll, -1800, 1800), "roll");
    CHECK(in_range(m->pitch, -1800, 1800), "pitch");
    ROOM(DJIR_POSITION_CONTROL_LEN);
    put16(out, m->yaw);
    put16(out + 2, m->roll);
    put16(out + 4, m->pitch);
    out[6] = (uint8_t)((m->absolute ? 1u : 0u) | (m->ignore_yaw ? 2u : 0u) | (m->ignore_roll ? 4u : 0u) | (m->ignore_pitch ? 8u : 0u));
    out[7] = m->time_for_action;
    return (int)DJIR_POSITION_CONTROL_LEN;
}

int djir_position_control_unpack(const uint8_t *p, size_t len, djir_position_control_t *out)
{
    UNPACK_ARGS();
    if (len != DJIR_POSITION_CONTROL_LEN) {
        return DJIR_E_LENGTH;
    }
    if (!in_range(get_i16(p), -1800, 1800) || !in_range(get_i16(p + 2), -1800, 1800) || !in_range(get_i16(p + 4), -1800, 1800) || (p[6] & 0xF0u) != 0u) {
        return DJIR_E_VALUE;
    }
    out->yaw = get_i16(p);
    out->roll = get_i16(p + 2);
    out->pitch = get_i16(p + 4);
    out->absolute = (p[6] & 1u) != 0u;
    out->ignore_yaw = (p[6] & 2u) != 0u;
    out->ignore_roll = (p[6] & 4u) != 0u;
    out->ignore_pitch = (p[6] & 8u) != 0u;
    out->time_for_action = p[7];
    return DJIR_OK;
}

/* speed_control */
int djir_speed_control_pack(const djir_speed_control_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    ARGS();
    CHECK(in_range(m->yaw_speed, -3600, 3600), "yaw_speed");
    CHECK(in_range(m->roll_speed, -3600, 3600), "roll_speed");
    CHECK(in_range(m->pitch_speed, -3600, 3600), "pitch_speed");
    ROOM(DJIR_SPEED_CONTROL_LEN);
    put16(out, m->yaw_speed);
    put16(out + 2, m->roll_speed);
    put16(out + 4, m->pitch_speed);
    out[6] = (uint8_t)((m->take_control ? 0x80u : 0u) | (m->ignore_focal_length ? 8u : 0u));
    return (int)DJIR_SPEED_CONTROL_LEN;
}

int djir_speed_control_unpack(const uint8_t *p, size_t len, djir_speed_control_t *out)
{
    UNPACK_ARGS();
    if (len != DJIR_SPEED_CONTROL_LEN) {
        return DJIR_E_LENGTH;
    }
    if (!in_range(get_i16(p), -3600, 3600) || !in_range(get_i16(p + 2), -3600, 3600) || !in_range(get_i16(p + 4), -3600, 3600) || (p[6] & 0x77u) != 0u) {
        return DJIR_E_VALUE;
    }
    out->yaw_speed = get_i16(p);
    out->roll_speed = get_i16(p + 2);
    out->pitch_speed = get_i16(p + 4);
    out->take_control = (p[6] & 0x80u) != 0u;
    out->ignore_focal_length = (p[6] & 8u) != 0u;
    return DJIR_OK;
}

/* get_angles */
int djir_get_angles_pack(const djir_get_angles_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    ARGS();
    CHECK(angle_query_ok(m->query), "query");
    ROOM(DJIR_GET_ANGLES_LEN);
    out[0] = m->query;
    return (int)DJIR_GET_ANGLES_LEN;
}

int djir_get_angles_unpack(const uint8_t *p, size_t len, djir_get_angles_t *out)
{
    UNPACK_ARGS();
    if (len != DJIR_GET_ANGLES_LEN) {
        return DJIR_E_LENGTH;
    }
    if (!angle_query_ok(p[0])) {
        return DJIR_E_VALUE;
    }
    out->query = p[0];
    return DJIR_OK;
}

/* angles_reply */
int djir_angles_reply_pack(const djir_angles_reply_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    (void)bad_field;
    ROOM(DJIR_ANGLES_REPLY_LEN);
    out[0] = m->return_code;
    out[1] = m->data_type;
    put16(out + 2, m->yaw);
    put16(out + 4, m->roll);
    put16(out + 6, m->pitch);
    return (int)DJIR_ANGLES_REPLY_LEN;
}

int djir_angles_reply_unpack(const uint8_t *p, size_t len, djir_angles_reply_t *out)
{
    UNPACK_ARGS();
    if (len != DJIR_ANGLES_REPLY_LEN) {
        return DJIR_E_LENGTH;
    }
    out->return_code = p[0];
    out->data_type = p[1];
    out->yaw = get_i16(p + 2);
    out->roll = get_i16(p + 4);
    out->pitch = get_i16(p + 6);
    return DJIR_OK;
}

/* set_angle_limits */
int djir_set_angle_limits_pack(const djir_set_angle_limits_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    ARGS();
    CHECK(m->pitch_max <= 0xB3u, "pitch_max");
    CHECK(m->pitch_min <= 0xB3u, "pitch_min");
    CHECK(m->yaw_max <= 0xB3u, "yaw_max");
    CHECK(m->yaw_min <= 0xB3u, "yaw_min");
    CHECK(m->roll_max <= 0xB3u, "roll_max");
    CHECK(m->roll_min <= 0xB3u, "roll_min");
    ROOM(DJIR_SET_ANGLE_LIMITS_LEN);
    out[0] = (uint8_t)(m->apply ? 1u : 0u);
    out[1] = m->pitch_max;
    out[2] = m->pitch_min;
    out[3] = m->yaw_max;
    out[4] = m->yaw_min;
    out[5] = m->roll_max;
    out[6] = m->roll_min;
    return (int)DJIR_SET_ANGLE_LIMITS_LEN;
}

int djir_set_angle_limits_unpack(const uint8_t *p, size_t len, djir_set_angle_limits_t *out)
{
    UNPACK_ARGS();
    if (len != DJIR_SET_ANGLE_LIMITS_LEN) {
        return DJIR_E_LENGTH;
    }
    if ((p[0] & 0xFEu) != 0u || p[1] > 0xB3u || p[2] > 0xB3u || p[3] > 0xB3u || p[4] > 0xB3u || p[5] > 0xB3u || p[6] > 0xB3u) {
        return DJIR_E_VALUE;
    }
    out->apply = (p[0] & 1u) != 0u;
    out->pitch_max = p[1];
    out->pitch_min = p[2];
    out->yaw_max = p[3];
    out->yaw_min = p[4];
    out->roll_max = p[5];
    out->roll_min = p[6];
    return DJIR_OK;
}

/* get_angle_limits */
int djir_get_angle_limits_pack(const djir_get_angle_limits_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    (void)bad_field;
    ROOM(DJIR_GET_ANGLE_LIMITS_LEN);
    out[0] = (uint8_t)(m->query ? 1u : 0u);
    return (int)DJIR_GET_ANGLE_LIMITS_LEN;
}

int djir_get_angle_limits_unpack(const uint8_t *p, size_t len, djir_get_angle_limits_t *out)
{
    UNPACK_ARGS();
    if (len != DJIR_GET_ANGLE_LIMITS_LEN) {
        return DJIR_E_LENGTH;
    }
    if ((p[0] & 0xFEu) != 0u) {
        return DJIR_E_VALUE;
    }
    out->query = (p[0] & 1u) != 0u;
    return DJIR_OK;
}

/* angle_limits_reply */
int djir_angle_limits_reply_pack(const djir_angle_limits_reply_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    (void)bad_field;
    ROOM(DJIR_ANGLE_LIMITS_REPLY_LEN);
    out[0] = m->return_code;
    out[1] = m->pitch_max;
    out[2] = m->pitch_min;
    out[3] = m->yaw_max;
    out[4] = m->yaw_min;
    out[5] = m->roll_max;
    out[6] = m->roll_min;
    return (int)DJIR_ANGLE_LIMITS_REPLY_LEN;
}

int djir_angle_limits_reply_unpack(const uint8_t *p, size_t len, djir_angle_limits_reply_t *out)
{
    UNPACK_ARGS();
    if (len != DJIR_ANGLE_LIMITS_REPLY_LEN) {
        return DJIR_E_LENGTH;
    }
    out->return_code = p[0];
    out->pitch_max = p[1];
    out->pitch_min = p[2];
    out->yaw_max = p[3];
    out->yaw_min = p[4];
    out->roll_max = p[5];
    out->roll_min = p[6];
    return DJIR_OK;
}

/* set_motor_stiffness */
int djir_set_motor_stiffness_pack(const djir_set_motor_stiffness_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    ARGS();
    CHECK(m->pitch <= 0x64u, "pitch");
    CHECK(m->roll <= 0x64u, "roll");
    CHECK(m->yaw <= 0x64u, "yaw");
    ROOM(DJIR_SET_MOTOR_STIFFNESS_LEN);
    out[0] = (uint8_t)(m->apply ? 1u : 0u);
    out[1] = m->pitch;
    out[2] = m->roll;
    out[3] = m->yaw;
    return (int)DJIR_SET_MOTOR_STIFFNESS_LEN;
}

int djir_set_motor_stiffness_unpack(const uint8_t *p, size_t len, djir_set_motor_stiffness_t *out)
{
    UNPACK_ARGS();
    if (len != DJIR_SET_MOTOR_STIFFNESS_LEN) {
        return DJIR_E_LENGTH;
    }
    if ((p[0] & 0xFEu) != 0u || p[1] > 0x64u || p[2] > 0x64u || p[3] > 0x64u) {
        return DJIR_E_VALUE;
    }
    out->apply = (p[0] & 1u) != 0u;
    out->pitch = p[1];
    out->roll = p[2];
    out->yaw = p[3];
    return DJIR_OK;
}

/* get_motor_stiffness */
int djir_get_motor_stiffness_pack(const djir_get_motor_stiffness_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    (void)bad_field;
    ROOM(DJIR_GET_MOTOR_STIFFNESS_LEN);
    out[0] = (uint8_t)(m->query ? 1u : 0u);
    return (int)DJIR_GET_MOTOR_STIFFNESS_LEN;
}

int djir_get_motor_stiffness_unpack(const uint8_t *p, size_t len, djir_get_motor_stiffness_t *out)
{
    UNPACK_ARGS();
    if (len != DJIR_GET_MOTOR_STIFFNESS_LEN) {
        return DJIR_E_LENGTH;
    }
    if ((p[0] & 0xFEu) != 0u) {
        return DJIR_E_VALUE;
    }
    out->query = (p[0] & 1u) != 0u;
    return DJIR_OK;
}

/* motor_stiffness_reply */
int djir_motor_stiffness_reply_pack(const djir_motor_stiffness_reply_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    (void)bad_field;
    ROOM(DJIR_MOTOR_STIFFNESS_REPLY_LEN);
    out[0] = m->return_code;
    out[1] = m->pitch;
    out[2] = m->yaw;
    out[3] = m->roll;
    return (int)DJIR_MOTOR_STIFFNESS_REPLY_LEN;
}

int djir_motor_stiffness_reply_unpack(const uint8_t *p, size_t len, djir_motor_stiffness_reply_t *out)
{
    UNPACK_ARGS();
    if (len != DJIR_MOTOR_STIFFNESS_REPLY_LEN) {
        return DJIR_E_LENGTH;
    }
    out->return_code = p[0];
    out->pitch = p[1];
    out->yaw = p[2];
    out->roll = p[3];
    return DJIR_OK;
}

/* set_push */
int djir_set_push_pack(const djir_set_push_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    ARGS();
    CHECK(push_action_ok(m->action), "action");
    ROOM(DJIR_SET_PUSH_LEN);
    out[0] = m->action;
    return (int)DJIR_SET_PUSH_LEN;
}

int djir_set_push_unpack(const uint8_t *p, size_t len, djir_set_push_t *out)
{
    UNPACK_ARGS();
    if (len != DJIR_SET_PUSH_LEN) {
        return DJIR_E_LENGTH;
    }
    if (!push_action_ok(p[0])) {
        return DJIR_E_VALUE;
    }
    out->action = p[0];
    return DJIR_OK;
}

/* parameter_push */
int djir_parameter_push_pack(const djir_parameter_push_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    (void)bad_field;
    ROOM(DJIR_PARAMETER_PUSH_LEN);
    out[0] = (uint8_t)((m->angles_valid ? 1u : 0u) | (m->limits_valid ? 2u : 0u) | (m->stiffness_valid ? 4u : 0u));
    put16(out + 1, m->yaw);
    put16(out + 3, m->roll);
    put16(out + 5, m->pitch);
    put16(out + 7, m->joint_yaw);
    put16(out + 9, m->joint_roll);
    put16(out + 11, m->joint_pitch);
    out[13] = m->pitch_max;
    out[14] = m->pitch_min;
    out[15] = m->yaw_max;
    out[16] = m->yaw_min;
    out[17] = m->roll_max;
    out[18] = m->roll_min;
    out[19] = m->pitch_stiffness;
    out[20] = m->yaw_stiffness;
    out[21] = m->roll_stiffness;
    return (int)DJIR_PARAMETER_PUSH_LEN;
}

int djir_parameter_push_unpack(const uint8_t *p, size_t len, djir_parameter_push_t *out)
{
    UNPACK_ARGS();
    if (len != DJIR_PARAMETER_PUSH_LEN) {
        return DJIR_E_LENGTH;
    }
    out->angles_valid = (p[0] & 1u) != 0u;
    out->limits_valid = (p[0] & 2u) != 0u;
    out->stiffness_valid = (p[0] & 4u) != 0u;
    out->yaw = get_i16(p + 1);
    out->roll = get_i16(p + 3);
    out->pitch = get_i16(p + 5);
    out->joint_yaw = get_i16(p + 7);
    out->joint_roll = get_i16(p + 9);
    out->joint_pitch = get_i16(p + 11);
    out->pitch_max = p[13];
    out->pitch_min = p[14];
    out->yaw_max = p[15];
    out->yaw_min = p[16];
    out->roll_max = p[17];
    out->roll_min = p[18];
    out->pitch_stiffness = p[19];
    out->yaw_stiffness = p[20];
    out->roll_stiffness = p[21];
    return DJIR_OK;
}

/* module_version_reply */
int djir_module_version_reply_pack(const djir_module_version_reply_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    (void)bad_field;
    ROOM(DJIR_MODULE_VERSION_REPLY_LEN);
    out[0] = m->return_code;
    put32(out + 1, m->device_id);
    put32(out + 5, m->version);
    return (int)DJIR_MODULE_VERSION_REPLY_LEN;
}

int djir_module_version_reply_unpack(const uint8_t *p, size_t len, djir_module_version_reply_t *out)
{
    UNPACK_ARGS();
    if (len != DJIR_MODULE_VERSION_REPLY_LEN) {
        return DJIR_E_LENGTH;
    }
    out->return_code = p[0];
    out->device_id = get_u32(p + 1);
    out->version = get_u32(p + 5);
    return DJIR_OK;
}

/* joystick_control */
int djir_joystick_control_pack(const djir_joystick_control_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    ARGS();
    CHECK(in_range(m->pitch_speed, -15000, 15000), "pitch_speed");
    CHECK(in_range(m->roll_speed, -15000, 15000), "roll_speed");
    CHECK(in_range(m->yaw_speed, -15000, 15000), "yaw_speed");
    ROOM(DJIR_JOYSTICK_CONTROL_LEN);
    out[0] = DJIR_CONTROLLER_JOYSTICK;
    put16(out + 1, m->pitch_speed);
    put16(out + 3, m->roll_speed);
    put16(out + 5, m->yaw_speed);
    return (int)DJIR_JOYSTICK_CONTROL_LEN;
}

/* dial_control */
int djir_dial_control_pack(const djir_dial_control_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    ARGS();
    CHECK(in_range(m->dial_speed, -2048, 2048), "dial_speed");
    ROOM(DJIR_DIAL_CONTROL_LEN);
    out[0] = DJIR_CONTROLLER_DIAL;
    put16(out + 1, m->dial_speed);
    return (int)DJIR_DIAL_CONTROL_LEN;
}

/* set_operating_mode */
int djir_set_operating_mode_pack(const djir_set_operating_mode_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    ARGS();
    CHECK(m->operating_mode == 0xFEu, "operating_mode");
    CHECK(orientation_ok(m->orientation), "orientation");
    ROOM(DJIR_SET_OPERATING_MODE_LEN);
    out[0] = m->operating_mode;
    out[1] = m->orientation;
    return (int)DJIR_SET_OPERATING_MODE_LEN;
}

int djir_set_operating_mode_unpack(const uint8_t *p, size_t len, djir_set_operating_mode_t *out)
{
    UNPACK_ARGS();
    if (len != DJIR_SET_OPERATING_MODE_LEN) {
        return DJIR_E_LENGTH;
    }
    if (p[0] != 0xFEu || !orientation_ok(p[1])) {
        return DJIR_E_VALUE;
    }
    out->operating_mode = p[0];
    out->orientation = p[1];
    return DJIR_OK;
}

/* auto_tune */
int djir_auto_tune_pack(const djir_auto_tune_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    ARGS();
    CHECK(auto_tune_type_ok(m->tune_type), "tune_type");
    ROOM(DJIR_AUTO_TUNE_LEN);
    out[0] = 0u;
    out[1] = 1u;
    out[2] = (uint8_t)((m->start ? 1u : 0u) | ((unsigned)m->tune_type << 1));
    return (int)DJIR_AUTO_TUNE_LEN;
}

int djir_auto_tune_unpack(const uint8_t *p, size_t len, djir_auto_tune_t *out)
{
    UNPACK_ARGS();
    if (len != DJIR_AUTO_TUNE_LEN) {
        return DJIR_E_LENGTH;
    }
    if (p[0] != 0u || p[1] != 1u || !auto_tune_type_ok((unsigned)(p[2] >> 1))) {
        return DJIR_E_VALUE;
    }
    out->start = (p[2] & 1u) != 0u;
    out->tune_type = (uint8_t)(p[2] >> 1);
    return DJIR_OK;
}

/* auto_tune_status */
int djir_auto_tune_status_pack(const djir_auto_tune_status_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    ARGS();
    CHECK(m->progress <= 0x64u, "progress");
    ROOM(DJIR_AUTO_TUNE_STATUS_LEN);
    out[0] = 0u;
    out[1] = 6u;
    out[2] = m->status;
    out[3] = m->progress;
    put32(out + 4, m->error_code);
    return (int)DJIR_AUTO_TUNE_STATUS_LEN;
}

int djir_auto_tune_status_unpack(const uint8_t *p, size_t len, djir_auto_tune_status_t *out)
{
    UNPACK_ARGS();
    if (len != DJIR_AUTO_TUNE_STATUS_LEN) {
        return DJIR_E_LENGTH;
    }
    if (p[0] != 0u || p[1] != 6u || p[3] > 0x64u) {
        return DJIR_E_VALUE;
    }
    out->status = p[2];
    out->progress = p[3];
    out->error_code = get_u32(p + 4);
    return DJIR_OK;
}

/* active_track */
int djir_active_track_pack(const djir_active_track_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    ARGS();
    CHECK(track_action_ok(m->action), "action");
    ROOM(DJIR_ACTIVE_TRACK_LEN);
    out[0] = m->action;
    return (int)DJIR_ACTIVE_TRACK_LEN;
}

int djir_active_track_unpack(const uint8_t *p, size_t len, djir_active_track_t *out)
{
    UNPACK_ARGS();
    if (len != DJIR_ACTIVE_TRACK_LEN) {
        return DJIR_E_LENGTH;
    }
    if (!track_action_ok(p[0])) {
        return DJIR_E_VALUE;
    }
    out->action = p[0];
    return DJIR_OK;
}

/* focus_set_position */
int djir_focus_set_position_pack(const djir_focus_set_position_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    ARGS();
    CHECK(m->position <= 0xFFFu, "position");
    ROOM(DJIR_FOCUS_SET_POSITION_LEN);
    out[0] = DJIR_FOCUS_SET_POSITION;
    out[1] = 0u;
    out[2] = 2u;
    put16(out + 3, m->position);
    return (int)DJIR_FOCUS_SET_POSITION_LEN;
}

/* focus_calibrate */
int djir_focus_calibrate_pack(const djir_focus_calibrate_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    ARGS();
    CHECK(focus_calibration_ok(m->operation), "operation");
    ROOM(DJIR_FOCUS_CALIBRATE_LEN);
    out[0] = DJIR_FOCUS_CALIBRATE;
    out[1] = 0u;
    out[2] = m->operation;
    return (int)DJIR_FOCUS_CALIBRATE_LEN;
}

/* focus_calibrate_reply */
int djir_focus_calibrate_reply_pack(const djir_focus_calibrate_reply_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    (void)bad_field;
    ROOM(DJIR_FOCUS_CALIBRATE_REPLY_LEN);
    out[0] = m->return_code;
    out[1] = DJIR_FOCUS_CALIBRATE;
    out[2] = m->motor_type;
    out[3] = m->result;
    return (int)DJIR_FOCUS_CALIBRATE_REPLY_LEN;
}

/* focus_position_reply */
int djir_focus_position_reply_pack(const djir_focus_position_reply_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    (void)bad_field;
    ROOM(DJIR_FOCUS_POSITION_REPLY_LEN);
    out[0] = m->return_code;
    out[1] = DJIR_FOCUS_GET_POSITION;
    out[2] = m->motor_type;
    out[3] = m->calibration;
    put32(out + 4, m->position);
    return (int)DJIR_FOCUS_POSITION_REPLY_LEN;
}

/* get_camera_status */
int djir_get_camera_status_pack(const djir_get_camera_status_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    ARGS();
    CHECK(camera_status_query_ok(m->query), "query");
    ROOM(DJIR_GET_CAMERA_STATUS_LEN);
    out[0] = m->query;
    return (int)DJIR_GET_CAMERA_STATUS_LEN;
}

int djir_get_camera_status_unpack(const uint8_t *p, size_t len, djir_get_camera_status_t *out)
{
    UNPACK_ARGS();
    if (len != DJIR_GET_CAMERA_STATUS_LEN) {
        return DJIR_E_LENGTH;
    }
    if (!camera_status_query_ok(p[0])) {
        return DJIR_E_VALUE;
    }
    out->query = p[0];
    return DJIR_OK;
}

/* camera_status_reply */
int djir_camera_status_reply_pack(const djir_camera_status_reply_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    (void)bad_field;
    ROOM(DJIR_CAMERA_STATUS_REPLY_LEN);
    out[0] = m->return_code;
    out[1] = m->status;
    return (int)DJIR_CAMERA_STATUS_REPLY_LEN;
}

int djir_camera_status_reply_unpack(const uint8_t *p, size_t len, djir_camera_status_reply_t *out)
{
    UNPACK_ARGS();
    if (len != DJIR_CAMERA_STATUS_REPLY_LEN) {
        return DJIR_E_LENGTH;
    }
    out->return_code = p[0];
    out->status = p[1];
    return DJIR_OK;
}

/* status_reply */
int djir_status_reply_pack(const djir_status_reply_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    (void)bad_field;
    ROOM(DJIR_STATUS_REPLY_LEN);
    out[0] = m->return_code;
    return (int)DJIR_STATUS_REPLY_LEN;
}

int djir_status_reply_unpack(const uint8_t *p, size_t len, djir_status_reply_t *out)
{
    UNPACK_ARGS();
    if (len != DJIR_STATUS_REPLY_LEN) {
        return DJIR_E_LENGTH;
    }
    out->return_code = p[0];
    return DJIR_OK;
}
/* clang-format on */
/* </codegen:codecs> */

/* --- hand-written: 0E/09 optional version, 0E/0A and 0E/12 layouts, 0E/0B/0C TLV lists,
 * 0E/0E cross-field rule, 0D/00 two lengths ---------------------------------------- */

int djir_module_version_pack(const djir_module_version_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    (void)bad_field;
    ROOM(m != NULL && m->has_version ? 8u : 4u);
    put32(out, m->device_id);
    if (!m->has_version) {
        return 4;
    }
    put32(out + 4, m->version);
    return 8;
}

int djir_module_version_unpack(const uint8_t *p, size_t len, djir_module_version_t *out)
{
    UNPACK_ARGS();
    if (len != 4u && len != 8u) {
        return DJIR_E_LENGTH;
    }
    out->device_id = get_u32(p);
    out->has_version = len == 8u;
    out->version = len == 8u ? get_u32(p + 4) : 0u;
    return DJIR_OK;
}

int djir_external_control_unpack(const uint8_t *p, size_t len, djir_external_control_t *out)
{
    djir_external_control_t m;
    UNPACK_ARGS();
    if (len == 0u) {
        return DJIR_E_LENGTH;
    }
    memset(&m, 0, sizeof(m));
    m.device_type = p[0];
    if (p[0] == DJIR_CONTROLLER_JOYSTICK) {
        if (len != DJIR_JOYSTICK_CONTROL_LEN) {
            return DJIR_E_LENGTH;
        }
        m.joystick.pitch_speed = get_i16(p + 1);
        m.joystick.roll_speed = get_i16(p + 3);
        m.joystick.yaw_speed = get_i16(p + 5);
        if (!in_range(m.joystick.pitch_speed, -15000, 15000) || !in_range(m.joystick.roll_speed, -15000, 15000) ||
            !in_range(m.joystick.yaw_speed, -15000, 15000)) {
            return DJIR_E_VALUE;
        }
    } else if (p[0] == DJIR_CONTROLLER_DIAL) {
        if (len != DJIR_DIAL_CONTROL_LEN) {
            return DJIR_E_LENGTH;
        }
        m.dial.dial_speed = get_i16(p + 1);
        if (!in_range(m.dial.dial_speed, -2048, 2048)) {
            return DJIR_E_VALUE;
        }
    } else {
        return DJIR_E_VALUE;
    }
    *out = m;
    return DJIR_OK;
}

int djir_tlv_next(const uint8_t *tlvs, size_t len, size_t *offset, djir_user_param_t *out)
{
    size_t i;
    djir_user_param_t prm;
    if ((tlvs == NULL && len > 0u) || offset == NULL || out == NULL) {
        return DJIR_E_ARG;
    }
    i = *offset;
    if (i >= len) {
        return 0;
    }
    if (len - i < 2u || len - i - 2u < tlvs[i + 1u]) {
        return DJIR_E_LENGTH;
    }
    memset(&prm, 0, sizeof(prm));
    prm.id = tlvs[i];
    prm.len = tlvs[i + 1u];
    prm.value = tlvs + i + 2u;
    prm.kind = DJIR_PARAM_KIND_RAW;
    if (prm.len == 1u) {
        uint8_t v = prm.value[0];
        if (prm.id == DJIR_PARAM_TABLE && v <= 2u) {
            prm.kind = DJIR_PARAM_KIND_PARAMETER_TABLE;
            prm.table = v;
        } else if (prm.id == DJIR_PARAM_FOLLOW_FUNCTION) {
            prm.kind = DJIR_PARAM_KIND_FOLLOW_FUNCTION;
            prm.roll_mode = (uint8_t)((v >> 3) & 7u);
            prm.reserved = (uint8_t)(v & 0xC7u);
        } else if (prm.id == DJIR_PARAM_MOTOR_FUNCTION) {
            prm.kind = DJIR_PARAM_KIND_MOTOR_FUNCTION;
            prm.motor_off = (v & 1u) != 0u;
            prm.reserved = (uint8_t)(v >> 1);
        }
    }
    *offset = i + 2u + prm.len;
    *out = prm;
    return 1;
}

int djir_tlv_count(const uint8_t *tlvs, size_t len, size_t *count)
{
    size_t off = 0;
    size_t n = 0;
    djir_user_param_t prm;
    int rc;
    if (count == NULL) {
        return DJIR_E_ARG;
    }
    while ((rc = djir_tlv_next(tlvs, len, &off, &prm)) == 1) {
        n++;
    }
    if (rc < 0) {
        return rc;
    }
    *count = n;
    return DJIR_OK;
}

int djir_tlv_append(uint8_t *buf, size_t cap, size_t *len, uint8_t id, const uint8_t *value, uint8_t vlen)
{
    if (buf == NULL || len == NULL || (value == NULL && vlen > 0u) || *len > cap) {
        return DJIR_E_ARG;
    }
    if (cap - *len < 2u + (size_t)vlen) {
        return DJIR_E_NOSPACE;
    }
    buf[*len] = id;
    buf[*len + 1u] = vlen;
    if (vlen > 0u) {
        memcpy(buf + *len + 2u, value, vlen);
    }
    *len += 2u + (size_t)vlen;
    return DJIR_OK;
}

int djir_tlv_append_parameter_table(uint8_t *buf, size_t cap, size_t *len, uint8_t table, const char **bad_field)
{
    uint8_t v = table;
    if (table > 2u) {
        return range_error(bad_field, "table");
    }
    return djir_tlv_append(buf, cap, len, DJIR_PARAM_TABLE, &v, 1);
}

int djir_tlv_append_follow_function(uint8_t *buf, size_t cap, size_t *len, uint8_t roll_mode, uint8_t reserved,
                                    const char **bad_field)
{
    uint8_t v;
    if (roll_mode > 7u) {
        return range_error(bad_field, "roll_mode");
    }
    if ((reserved & 0x38u) != 0u) {
        return range_error(bad_field, "reserved");
    }
    v = (uint8_t)(((unsigned)roll_mode << 3) | reserved);
    return djir_tlv_append(buf, cap, len, DJIR_PARAM_FOLLOW_FUNCTION, &v, 1);
}

int djir_tlv_append_motor_function(uint8_t *buf, size_t cap, size_t *len, bool motor_off, uint8_t reserved,
                                   const char **bad_field)
{
    uint8_t v;
    if (reserved > 0x7Fu) {
        return range_error(bad_field, "reserved");
    }
    v = (uint8_t)(((unsigned)reserved << 1) | (motor_off ? 1u : 0u));
    return djir_tlv_append(buf, cap, len, DJIR_PARAM_MOTOR_FUNCTION, &v, 1);
}

int djir_get_user_params_pack(const djir_get_user_params_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    ARGS();
    CHECK(m->count >= 1u && m->count <= DJIR_MAX_PAYLOAD_LEN && m->ids != NULL, "ids");
    ROOM(m->count);
    memcpy(out, m->ids, m->count);
    return (int)m->count;
}

int djir_get_user_params_unpack(const uint8_t *p, size_t len, djir_get_user_params_t *out)
{
    UNPACK_ARGS();
    if (len == 0u || len > DJIR_MAX_PAYLOAD_LEN) {
        return DJIR_E_LENGTH;
    }
    out->ids = p;
    out->count = len;
    return DJIR_OK;
}

int djir_set_user_params_pack(const djir_set_user_params_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    size_t n = 0;
    ARGS();
    CHECK(m->len <= DJIR_MAX_PAYLOAD_LEN && (m->params != NULL || m->len == 0u), "params");
    CHECK(djir_tlv_count(m->params, m->len, &n) == DJIR_OK && n >= 1u, "params");
    ROOM(m->len);
    memcpy(out, m->params, m->len);
    return (int)m->len;
}

int djir_set_user_params_unpack(const uint8_t *p, size_t len, djir_set_user_params_t *out)
{
    size_t n = 0;
    int rc;
    UNPACK_ARGS();
    if (len > DJIR_MAX_PAYLOAD_LEN) {
        return DJIR_E_LENGTH;
    }
    rc = djir_tlv_count(p, len, &n);
    if (rc != DJIR_OK) {
        return rc;
    }
    if (n == 0u) {
        return DJIR_E_VALUE;
    }
    out->params = p;
    out->len = len;
    return DJIR_OK;
}

int djir_user_params_reply_pack(const djir_user_params_reply_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    size_t n = 0;
    ARGS();
    CHECK(m->len + 1u <= DJIR_MAX_PAYLOAD_LEN && (m->params != NULL || m->len == 0u), "params");
    CHECK(djir_tlv_count(m->params, m->len, &n) == DJIR_OK, "params");
    ROOM(m->len + 1u);
    out[0] = m->return_code;
    if (m->len > 0u) {
        memcpy(out + 1, m->params, m->len);
    }
    return (int)(m->len + 1u);
}

int djir_user_params_reply_unpack(const uint8_t *p, size_t len, djir_user_params_reply_t *out)
{
    size_t n = 0;
    int rc;
    UNPACK_ARGS();
    if (len == 0u || len > DJIR_MAX_PAYLOAD_LEN) {
        return DJIR_E_LENGTH; /* (a legacy body could be 2 bytes longer; no valid reply is) */
    }
    rc = djir_tlv_count(p + 1, len - 1u, &n);
    if (rc != DJIR_OK) {
        return rc;
    }
    out->return_code = p[0];
    out->params = p + 1;
    out->len = len - 1u;
    return DJIR_OK;
}

/* 0 ok, else the name of the offending field */
static const char *recenter_check(unsigned mode, unsigned action)
{
    if (!follow_mode_ok(mode)) {
        return "mode";
    }
    if (!mode_action_ok(action)) {
        return "action";
    }
    if ((mode == DJIR_FOLLOW_MODE_UNCHANGED) != (action != DJIR_MODE_ACTION_NONE)) {
        return "action";
    }
    return NULL;
}

int djir_recenter_selfie_follow_pack(const djir_recenter_selfie_follow_t *m, uint8_t *out, size_t cap,
                                     const char **bad_field)
{
    const char *bad;
    ARGS();
    bad = recenter_check(m->mode, m->action);
    if (bad != NULL) {
        return range_error(bad_field, bad);
    }
    ROOM(DJIR_RECENTER_SELFIE_FOLLOW_LEN);
    out[0] = m->mode;
    out[1] = m->action;
    return (int)DJIR_RECENTER_SELFIE_FOLLOW_LEN;
}

int djir_recenter_selfie_follow_unpack(const uint8_t *p, size_t len, djir_recenter_selfie_follow_t *out)
{
    UNPACK_ARGS();
    if (len != DJIR_RECENTER_SELFIE_FOLLOW_LEN) {
        return DJIR_E_LENGTH;
    }
    if (recenter_check(p[0], p[1]) != NULL) {
        return DJIR_E_VALUE;
    }
    out->mode = p[0];
    out->action = p[1];
    return DJIR_OK;
}

int djir_focus_get_position_pack(uint8_t *out, size_t cap)
{
    if (out == NULL) {
        return DJIR_E_ARG;
    }
    if (cap < DJIR_FOCUS_GET_POSITION_LEN) {
        return DJIR_E_NOSPACE;
    }
    out[0] = DJIR_FOCUS_GET_POSITION;
    out[1] = 0x00;
    return (int)DJIR_FOCUS_GET_POSITION_LEN;
}

int djir_focus_motor_unpack(const uint8_t *p, size_t len, djir_focus_motor_t *out)
{
    djir_focus_motor_t m;
    UNPACK_ARGS();
    if (len == 0u) {
        return DJIR_E_LENGTH;
    }
    memset(&m, 0, sizeof(m));
    m.sub_command = p[0];
    if (p[0] == DJIR_FOCUS_SET_POSITION) {
        if (len != DJIR_FOCUS_SET_POSITION_LEN) {
            return DJIR_E_LENGTH;
        }
        m.set_position.position = get_u16(p + 3);
        if (p[1] != 0x00u || p[2] != 0x02u || m.set_position.position > DJIR_FOCUS_MAX) {
            return DJIR_E_VALUE;
        }
    } else if (p[0] == DJIR_FOCUS_CALIBRATE) {
        if (len != DJIR_FOCUS_CALIBRATE_LEN) {
            return DJIR_E_LENGTH;
        }
        if (p[1] != 0x00u || !focus_calibration_ok(p[2])) {
            return DJIR_E_VALUE;
        }
        m.calibrate.operation = p[2];
    } else if (p[0] == DJIR_FOCUS_GET_POSITION) {
        if (len != DJIR_FOCUS_GET_POSITION_LEN) {
            return DJIR_E_LENGTH;
        }
        if (p[1] != 0x00u) {
            return DJIR_E_VALUE;
        }
    } else {
        return DJIR_E_VALUE;
    }
    *out = m;
    return DJIR_OK;
}

int djir_focus_reply_unpack(const uint8_t *p, size_t len, djir_focus_reply_t *out)
{
    djir_focus_reply_t m;
    UNPACK_ARGS();
    memset(&m, 0, sizeof(m));
    if (len >= 2u && p[1] == DJIR_FOCUS_CALIBRATE) {
        if (len != DJIR_FOCUS_CALIBRATE_REPLY_LEN) {
            return DJIR_E_LENGTH;
        }
        m.calibrate.return_code = p[0];
        m.calibrate.sub_command = p[1];
        m.calibrate.motor_type = p[2];
        m.calibrate.result = p[3];
    } else if (len >= 2u && p[1] == DJIR_FOCUS_GET_POSITION) {
        if (len != DJIR_FOCUS_POSITION_REPLY_LEN) {
            return DJIR_E_LENGTH;
        }
        m.position.return_code = p[0];
        m.position.sub_command = p[1];
        m.position.motor_type = p[2];
        m.position.calibration = p[3];
        m.position.position = get_u32(p + 4);
    } else if (len != 1u) {
        return len == 0u ? DJIR_E_LENGTH : DJIR_E_VALUE;
    }
    m.return_code = p[0];
    m.sub_command = len == 1u ? 0u : p[1];
    *out = m;
    return DJIR_OK;
}

int djir_camera_control_pack(const djir_camera_control_t *m, uint8_t *out, size_t cap, const char **bad_field)
{
    ARGS();
    CHECK(camera_command_ok(m->command), "command");
    ROOM(DJIR_CAMERA_CONTROL_LEN);
    put16(out, m->command);
    return (int)DJIR_CAMERA_CONTROL_LEN;
}

int djir_camera_control_unpack(const uint8_t *p, size_t len, djir_camera_control_t *out)
{
    uint16_t v;
    UNPACK_ARGS();
    if (len != 1u && len != 2u) {
        return DJIR_E_LENGTH;
    }
    v = len == 1u ? p[0] : get_u16(p);
    if (!camera_command_ok(v)) {
        return DJIR_E_VALUE;
    }
    out->command = v;
    return DJIR_OK;
}

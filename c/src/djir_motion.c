/* djir_motion.c: keyframe interpolation; the maths is documented in djir_motion.h and
 * mirrors python/src/djir/motion/planner.py operation for operation. */
#include "djir_motion.h"

static int finite_d(double x)
{
    return x == x && x - x == 0.0; /* not NaN, not infinite (no libm needed) */
}

int djir_motion_check(const djir_motion_key_t *keys, size_t n, size_t *bad_index)
{
    size_t i;
    if (keys == NULL) {
        return DJIR_E_ARG;
    }
    if (n == 0u) {
        return DJIR_E_LENGTH;
    }
    for (i = 0; i < n; i++) {
        int bad = !finite_d(keys[i].t) || !finite_d(keys[i].value) || keys[i].ease > DJIR_EASE_SPLINE;
        if (!bad && i > 0u && !(keys[i].t > keys[i - 1u].t)) {
            bad = 1;
        }
        if (bad) {
            if (bad_index != NULL) {
                *bad_index = i;
            }
            return DJIR_E_VALUE;
        }
    }
    return DJIR_OK;
}

static double secant(const djir_motion_key_t *k, size_t i)
{
    return (k[i].value - k[i - 1u].value) / (k[i].t - k[i - 1u].t);
}

static double tangent(const djir_motion_key_t *k, size_t n, size_t i)
{
    uint8_t e_in, e_out;
    if (i == 0u || i >= n - 1u) {
        return 0.0;
    }
    e_in = k[i].ease;
    e_out = k[i + 1u].ease;
    if (e_in == DJIR_EASE_SPLINE && e_out == DJIR_EASE_SPLINE) {
        double dt_in = k[i].t - k[i - 1u].t;
        double dt_out = k[i + 1u].t - k[i].t;
        return (secant(k, i) * dt_out + secant(k, i + 1u) * dt_in) / (dt_in + dt_out);
    }
    if (e_in == DJIR_EASE_SPLINE) {
        return e_out == DJIR_EASE_LINEAR ? secant(k, i + 1u) : 0.0;
    }
    if (e_out == DJIR_EASE_SPLINE) {
        return e_in == DJIR_EASE_LINEAR ? secant(k, i) : 0.0;
    }
    return 0.0;
}

int djir_motion_sample(const djir_motion_key_t *keys, size_t n, double t, djir_motion_sample_t *out)
{
    size_t lo, hi, i;
    double c0, c1, c2, c3, a, d, dt, u;
    if (keys == NULL || out == NULL) {
        return DJIR_E_ARG;
    }
    if (n == 0u) {
        return DJIR_E_LENGTH;
    }
    if (!finite_d(t)) {
        return DJIR_E_VALUE;
    }
    if (n == 1u || t <= keys[0].t) {
        out->value = keys[0].value;
        out->velocity = 0.0;
        return DJIR_OK;
    }
    if (t >= keys[n - 1u].t) {
        out->value = keys[n - 1u].value;
        out->velocity = 0.0;
        return DJIR_OK;
    }
    /* the first key later than t: keys[i-1].t <= t < keys[i].t */
    lo = 1u;
    hi = n - 1u;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2u;
        if (keys[mid].t > t) {
            hi = mid;
        } else {
            lo = mid + 1u;
        }
    }
    i = lo;
    a = keys[i - 1u].value;
    d = keys[i].value - a;
    dt = keys[i].t - keys[i - 1u].t;
    c0 = a;
    if (keys[i].ease == DJIR_EASE_IN_OUT) {
        c1 = 0.0;
        c2 = 3.0 * d;
        c3 = -2.0 * d;
    } else if (keys[i].ease == DJIR_EASE_SPLINE) {
        double m0 = tangent(keys, n, i - 1u) * dt;
        double m1 = tangent(keys, n, i) * dt;
        c1 = m0;
        c2 = 3.0 * d - 2.0 * m0 - m1;
        c3 = m0 + m1 - 2.0 * d;
    } else {
        c1 = d;
        c2 = 0.0;
        c3 = 0.0;
    }
    u = (t - keys[i - 1u].t) / dt;
    out->value = c0 + u * (c1 + u * (c2 + u * c3));
    out->velocity = (c1 + u * (2.0 * c2 + u * (3.0 * c3))) / dt;
    return DJIR_OK;
}

int32_t djir_motion_round_milli(double x)
{
    double v = x * 1000.0;
    double m = (v < 0.0 ? -v : v) + 0.5;
    if (!finite_d(v) || m >= 2147483647.0) {
        return v < 0.0 ? INT32_MIN : INT32_MAX;
    }
    return v < 0.0 ? -(int32_t)m : (int32_t)m;
}

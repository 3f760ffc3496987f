/*
 * djir_motion.h: keyframe interpolation, the sampling maths of djir.motion (Python), for
 * firmware that runs the same moves (sliders, dollies, a gimbal's own controller).
 *
 * One axis is a track: an array of keys (time in seconds, value, ease). The segment from
 * key i-1 to key i is a cubic in u = (t - t[i-1]) / (t[i] - t[i-1]), chosen by key i's ease:
 *
 *   DJIR_EASE_LINEAR   p(u) = a + d*u                         (d = b - a)
 *   DJIR_EASE_IN_OUT   p(u) = a + 3d*u^2 - 2d*u^3             (smoothstep, at rest at both ends)
 *   DJIR_EASE_SPLINE   cubic Hermite with tangents m0, m1 (times the segment's duration):
 *                      p(u) = a + m0*u + (3d - 2m0 - m1)*u^2 + (m0 + m1 - 2d)*u^3
 *
 * Tangent at key k: 0 at the first and last key; between two spline segments the slope of
 * the parabola through keys k-1, k, k+1, (s_in*dt_out + s_out*dt_in) / (dt_in + dt_out);
 * next to a linear segment that segment's slope; next to an in-out segment 0. Velocity is
 * continuous wherever a spline segment meets another segment. Before the first key the
 * value is the first key's, after the last the last key's (velocity 0).
 *
 * No heap, no state: the caller owns the keys. Doubles, evaluated in the same order as the
 * Python reference (Horner form), so results are bit-identical on IEEE-754 hosts without
 * fused multiply-add contraction (C99 mode: GCC and clang do not contract by default);
 * vectors/motion.json checks them after djir_motion_round_milli().
 */
#ifndef DJIR_MOTION_H
#define DJIR_MOTION_H

#include <stddef.h>
#include <stdint.h>

#include "djir_common.h"

#ifdef __cplusplus
extern "C" {
#endif

/** How the path arrives at a key (the key's segment from the previous key). */
typedef enum { DJIR_EASE_LINEAR = 0, DJIR_EASE_IN_OUT = 1, DJIR_EASE_SPLINE = 2 } djir_ease_t;

/** One key of a track: time (s), value (degrees, or focus steps), ease (djir_ease_t). */
typedef struct {
    double t;
    double value;
    uint8_t ease;
} djir_motion_key_t;

/** A sampled value and its velocity (value units per second). */
typedef struct {
    double value;
    double velocity;
} djir_motion_sample_t;

/**
 * Check a track: n >= 1, finite times and values, times strictly increasing, eases known.
 * Returns DJIR_OK, DJIR_E_ARG (NULL keys), DJIR_E_LENGTH (n == 0) or DJIR_E_VALUE (the
 * first bad key's index in *bad_index when bad_index is not NULL).
 */
int djir_motion_check(const djir_motion_key_t *keys, size_t n, size_t *bad_index);

/**
 * Sample a checked track at time t (any finite t). Writes *out and returns DJIR_OK;
 * DJIR_E_ARG for NULL pointers, DJIR_E_LENGTH for n == 0, DJIR_E_VALUE for a non-finite t.
 * O(log n): a binary search for the segment.
 */
int djir_motion_sample(const djir_motion_key_t *keys, size_t n, double t, djir_motion_sample_t *out);

/** x * 1000 rounded half away from zero, saturated to int32 (the rounding of the vectors). */
int32_t djir_motion_round_milli(double x);

#ifdef __cplusplus
}
#endif

#endif /* DJIR_MOTION_H */

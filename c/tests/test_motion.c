/*
 * test_motion.c: djir_motion against vectors/motion.json (compiled in as motion_data.h by
 * tools/gen_motion_header.py): every sample's value and velocity, after
 * djir_motion_round_milli, exactly; every invalid track refused at its index; and the
 * argument checks.
 */
#include "djir_motion.h"
#include "test_util.h"

typedef struct {
    double t;
    long value;
    long velocity;
} mv_sample_t;
typedef struct {
    const char *name;
    const djir_motion_key_t *keys;
    size_t n_keys;
    const mv_sample_t *samples;
    size_t n_samples;
} mv_track_t;
typedef struct {
    const char *name;
    const djir_motion_key_t *keys;
    size_t n_keys;
    size_t bad_index;
} mv_invalid_t;

#include "motion_data.h"

int main(void)
{
    size_t i, j, bad;
    int n_samples = 0;
    djir_motion_sample_t s;
    volatile double zero = 0.0;
    for (i = 0; i < sizeof(mv_tracks) / sizeof(mv_tracks[0]); i++) {
        const mv_track_t *tr = &mv_tracks[i];
        CHECK_MSG(djir_motion_check(tr->keys, tr->n_keys, NULL) == DJIR_OK, "%s", tr->name);
        for (j = 0; j < tr->n_samples; j++) {
            const mv_sample_t *want = &tr->samples[j];
            int rc = djir_motion_sample(tr->keys, tr->n_keys, want->t, &s);
            CHECK_MSG(rc == DJIR_OK, "%s t=%g rc=%d", tr->name, want->t, rc);
            CHECK_MSG((long)djir_motion_round_milli(s.value) == want->value, "%s t=%.17g value %ld, want %ld", tr->name,
                      want->t, (long)djir_motion_round_milli(s.value), want->value);
            CHECK_MSG((long)djir_motion_round_milli(s.velocity) == want->velocity, "%s t=%.17g velocity %ld, want %ld",
                      tr->name, want->t, (long)djir_motion_round_milli(s.velocity), want->velocity);
            n_samples++;
        }
    }
    for (i = 0; i < sizeof(mv_invalid) / sizeof(mv_invalid[0]); i++) {
        const mv_invalid_t *inv = &mv_invalid[i];
        bad = 999u;
        CHECK_MSG(djir_motion_check(inv->keys, inv->n_keys, &bad) == DJIR_E_VALUE, "%s", inv->name);
        CHECK_MSG(bad == inv->bad_index, "%s: bad index %u, want %u", inv->name, (unsigned)bad,
                  (unsigned)inv->bad_index);
    }
    /* arguments */
    CHECK(djir_motion_check(NULL, 1u, NULL) == DJIR_E_ARG);
    CHECK(djir_motion_check(mv_tracks[0].keys, 0u, NULL) == DJIR_E_LENGTH);
    CHECK(djir_motion_sample(NULL, 1u, 0.0, &s) == DJIR_E_ARG);
    CHECK(djir_motion_sample(mv_tracks[0].keys, 1u, 0.0, NULL) == DJIR_E_ARG);
    CHECK(djir_motion_sample(mv_tracks[0].keys, 0u, 0.0, &s) == DJIR_E_LENGTH);
    s.value = 123.0;
    CHECK(djir_motion_sample(mv_tracks[1].keys, mv_tracks[1].n_keys, zero / zero, &s) == DJIR_E_VALUE);
    CHECK(s.value == 123.0); /* nothing written on failure */
    CHECK(djir_motion_round_milli(0.0005) == 1);
    CHECK(djir_motion_round_milli(-0.0005) == -1);
    CHECK(djir_motion_round_milli(1e12) == INT32_MAX);
    CHECK(djir_motion_round_milli(-1e12) == INT32_MIN);
    printf("test_motion: %d samples\n", n_samples);
    return t_finish("test_motion");
}

/* fuzz_invariant.h: INVARIANT(cond) aborts with a message (libFuzzer records the input). */
#ifndef DJIR_FUZZ_INVARIANT_H
#define DJIR_FUZZ_INVARIANT_H
#include <stdio.h>
#include <stdlib.h>
#define INVARIANT(cond)                                                                                        \
    do {                                                                                                       \
        if (!(cond)) {                                                                                         \
            fprintf(stderr, "%s:%d: invariant violated: %s\n", __FILE__, __LINE__, #cond);                     \
            abort();                                                                                           \
        }                                                                                                      \
    } while (0)
#endif

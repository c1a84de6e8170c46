/* The rows the C ABI tests (test_batch.c, test_prepared.c) run every kernel on: the same on every
 * machine, of three kinds, so that every kernel sees both outcomes. */
#ifndef MECHGEN_TESTS_C_ABI_ROWS_H
#define MECHGEN_TESTS_C_ABI_ROWS_H

#include <math.h>

enum { ROWS = 64 };

/* A fixed pseudo-random sequence in [-0.5, 0.5) (an LCG: the same rows on every machine). */
static double next_value(unsigned long* state) {
  *state = *state * 6364136223846793005ul + 1442695040888963407ul;
  return (double)(*state >> 11) / 9007199254740992.0 - 0.5;
}

/* ROWS rows of n_in values: small random values (most kernels accept them), wide ones (many do
 * not assemble), and every fourth row all NaN (which no kernel may return as ok). */
static void make_rows(int n_in, double* in, unsigned long seed) {
  for (int row = 0; row < ROWS; ++row)
    for (int i = 0; i < n_in; ++i)
      in[row * n_in + i] = row % 4 == 3 ? nan("") : (row % 4 == 1 ? 4.0 : 0.2) * next_value(&seed);
}

#endif

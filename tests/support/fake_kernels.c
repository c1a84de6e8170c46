/* Shared libraries that pose as libmechgen_prismatic_delta.so, for test_cli: mechgen must
 * refuse a malformed table with a message naming the file (FAKE_MALFORMED), not use a table
 * built from another model file (FAKE_STALE), and report a library without the table
 * (FAKE_NO_TABLE). */
#include <mechgen/c_api.h>

#include <stddef.h>

#if defined(FAKE_MALFORMED)
/* three kernels announced, none there */
const mechgen_model_info mechgen_prismatic_delta_model = {"prismatic_delta", "0123456789abcdef", 0, NULL, NULL, 3, NULL};
#elif defined(FAKE_STALE)
static const char* const names[] = {"x", "y", "z"};
static int run_d(const double* param, const double* in, double* out) {
  (void)param, (void)in, (void)out;
  return 0;
}
static int run_f(const float* param, const float* in, float* out) {
  (void)param, (void)in, (void)out;
  return 0;
}
static const mechgen_kernel_info kernels[] = {{"inverse_kinematics", 3, 3, names, names, run_d, run_f, NULL, NULL,
                                                     0, NULL, NULL, NULL, NULL}};
const mechgen_model_info mechgen_prismatic_delta_model = {"prismatic_delta", "0000000000000000", 0, NULL, NULL, 1, kernels};
#elif defined(FAKE_NO_TABLE)
int mechgen_prismatic_delta_something_else = 1;
#else
#error "define FAKE_MALFORMED, FAKE_STALE or FAKE_NO_TABLE"
#endif

/* exam_: the C ABI's status names and version macros, from C, with two models' kernels linked
 * into one program (mechgen_kernels): mechgen_status_string of <mechgen/status.h> (no symbol,
 * so no clash between the models), each model's exported <prefix>_<model>_status_string, the
 * runtime's MECHGEN_VERSION* and each header's generator version, against the CMake project
 * version this test is compiled with (MECHGEN_PROJECT_VERSION*). */
#include <mechgen/status.h>
#include <mechgen/version.h>

#include "capaman/mechgen_capaman.h"
#include "prismatic_delta/mechgen_prismatic_delta.h"

#include <stdio.h>
#include <string.h>

static int failures = 0;

static void expect_string(const char* what, const char* got, const char* want) {
  if (got != NULL && strcmp(got, want) == 0) return;
  printf("FAIL %s: got \"%s\", want \"%s\"\n", what, got ? got : "(null)", want);
  ++failures;
}

static void expect_int(const char* what, long got, long want) {
  if (got == want) return;
  printf("FAIL %s: got %ld, want %ld\n", what, got, want);
  ++failures;
}

int main(void) {
  /* the names the command line prints in its status column (README, docs/architecture.md) */
  const struct {
    int status;
    const char* name;
  } names[] = {{MECHGEN_OK, "ok"},
               {MECHGEN_OUTSIDE_WORKSPACE, "outside_workspace"},
               {MECHGEN_SINGULAR, "singular"},
               {MECHGEN_NOT_CONVERGED, "not_converged"},
               {MECHGEN_NON_FINITE, "non_finite"},
               {MECHGEN_WRONG_ASSEMBLY, "wrong_assembly"},
               {-1, "unknown"},
               {6, "unknown"},
               {1000000, "unknown"}};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; ++i) {
    expect_string("mechgen_status_string", mechgen_status_string(names[i].status), names[i].name);
    expect_string("mechgen_prismatic_delta_status_string", mechgen_prismatic_delta_status_string(names[i].status),
                  names[i].name);
    expect_string("mechgen_capaman_status_string", mechgen_capaman_status_string(names[i].status), names[i].name);
  }

  /* a kernel's status through its name: a pose half a metre off the axis does not assemble */
  const double far[MECHGEN_PRISMATIC_DELTA_INVERSE_KINEMATICS_N_IN] = {0.5, 0.0, 0.05};
  double q[MECHGEN_PRISMATIC_DELTA_INVERSE_KINEMATICS_N_OUT];
  expect_string("inverse_kinematics far away",
                mechgen_status_string(mechgen_prismatic_delta_inverse_kinematics_d(NULL, far, q)), "outside_workspace");
  const double home[MECHGEN_PRISMATIC_DELTA_INVERSE_KINEMATICS_N_IN] = {0.0, 0.0, 0.05};
  expect_string("inverse_kinematics at home",
                mechgen_status_string(mechgen_prismatic_delta_inverse_kinematics_d(NULL, home, q)), "ok");

  expect_string("MECHGEN_VERSION", MECHGEN_VERSION, MECHGEN_PROJECT_VERSION);
  expect_int("MECHGEN_VERSION_MAJOR", MECHGEN_VERSION_MAJOR, MECHGEN_PROJECT_VERSION_MAJOR);
  expect_int("MECHGEN_VERSION_MINOR", MECHGEN_VERSION_MINOR, MECHGEN_PROJECT_VERSION_MINOR);
  expect_int("MECHGEN_VERSION_PATCH", MECHGEN_VERSION_PATCH, MECHGEN_PROJECT_VERSION_PATCH);
  expect_string("MECHGEN_PRISMATIC_DELTA_GENERATOR_VERSION", MECHGEN_PRISMATIC_DELTA_GENERATOR_VERSION,
                MECHGEN_PROJECT_VERSION);
  expect_int("MECHGEN_PRISMATIC_DELTA_GENERATOR_VERSION_MAJOR", MECHGEN_PRISMATIC_DELTA_GENERATOR_VERSION_MAJOR,
             MECHGEN_PROJECT_VERSION_MAJOR);
  expect_int("MECHGEN_PRISMATIC_DELTA_GENERATOR_VERSION_MINOR", MECHGEN_PRISMATIC_DELTA_GENERATOR_VERSION_MINOR,
             MECHGEN_PROJECT_VERSION_MINOR);
  expect_int("MECHGEN_PRISMATIC_DELTA_GENERATOR_VERSION_PATCH", MECHGEN_PRISMATIC_DELTA_GENERATOR_VERSION_PATCH,
             MECHGEN_PROJECT_VERSION_PATCH);
  expect_string("MECHGEN_CAPAMAN_GENERATOR_VERSION", MECHGEN_CAPAMAN_GENERATOR_VERSION, MECHGEN_PROJECT_VERSION);
  /* usable in the preprocessor, as version macros are */
#if MECHGEN_VERSION_MAJOR != MECHGEN_PROJECT_VERSION_MAJOR || MECHGEN_CAPAMAN_GENERATOR_VERSION_MINOR != MECHGEN_PROJECT_VERSION_MINOR
  expect_int("#if on the version macros", 0, 1);
#endif

  if (failures == 0) printf("c_abi_status_and_version: all checks passed\n");
  return failures == 0 ? 0 : 1;
}

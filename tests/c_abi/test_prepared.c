/* exam_: the prepared form (<prefix>_<model>_<kernel>_prepare_d/_f and _prepared_d/_f), from C,
 * for every kernel of every built-in model through its mechgen_model_info table: on rows that
 * mix states the kernel accepts and states it rejects, the prepared kernel's status and outputs
 * are bit for bit those of the kernel called with the parameters, for the defaults and for
 * another geometry; a failed row's outputs are untouched; parameters with which prepare fails
 * (NaN) leave `prepared` untouched, and with them no call succeeds. The _prepared_warm_ entry
 * points of a closed-form and an iterating direct kinematics against their _warm_ ones. */
#include <mechgen/c_api.h>
#include <mechgen/status.h>

#include <capaman/mechgen_capaman.h>
#include <prismatic_delta/mechgen_prismatic_delta.h>

#include "rows.h"
#include "linked_models.inc" /* MECHGEN_BUILTIN_MODELS(X): the models of mechgen_kernels */

#include <math.h>
#include <stdio.h>
#include <string.h>

#define DECLARE_MODEL(m) extern const mechgen_model_info mechgen_##m##_model;
MECHGEN_BUILTIN_MODELS(DECLARE_MODEL)
#define MODEL_POINTER(m) &mechgen_##m##_model,
static const mechgen_model_info* const models[] = {MECHGEN_BUILTIN_MODELS(MODEL_POINTER)};

enum { MAX_VALUES = 256, MAX_PARAMS = 256, MAX_PREPARED = 8192 };
static int failures = 0;

static void fail(const mechgen_model_info* m, const mechgen_kernel_info* k, const char* what, int row, const char* why) {
  if (failures < 20) printf("FAIL %s/%s %s row %d: %s\n", m->name, k ? k->name : "-", what, row, why);
  ++failures;
}

static double in_d[ROWS * MAX_VALUES], want_d[MAX_VALUES], got_d[MAX_VALUES];
static float in_f[ROWS * MAX_VALUES], want_f[MAX_VALUES], got_f[MAX_VALUES];
static double prepared_d[MAX_PREPARED];
static float prepared_f[MAX_PREPARED];

static const double poison_d = -12345.678;
static const float poison_f = -12345.678f;

/* Every row through run_d(param) and run_prepared_d(prepare_d(param)); the same in float.
 * Returns how many rows were ok. */
static int compare_rows(const mechgen_model_info* m, const mechgen_kernel_info* k, const char* what,
                        const double* param_d, const float* param_f) {
  int ok_rows = 0;
  for (int i = 0; i < k->n_prepared; ++i) prepared_d[i] = poison_d, prepared_f[i] = poison_f;
  if (k->prepare_d(param_d, prepared_d) != MECHGEN_OK) fail(m, k, what, -1, "prepare_d failed");
  if (k->prepare_f(param_f, prepared_f) != MECHGEN_OK) fail(m, k, what, -1, "prepare_f failed");
  for (int row = 0; row < ROWS; ++row) {
    for (int j = 0; j < k->n_out; ++j) want_d[j] = got_d[j] = poison_d, want_f[j] = got_f[j] = poison_f;
    const int status_d = k->run_d(param_d, in_d + row * k->n_in, want_d);
    if (k->run_prepared_d(prepared_d, in_d + row * k->n_in, got_d) != status_d)
      fail(m, k, what, row, "double: status differs from the kernel's with parameters");
    if (memcmp(want_d, got_d, sizeof(double) * (size_t)k->n_out) != 0)
      fail(m, k, what, row, status_d == MECHGEN_OK ? "double: outputs differ" : "double: failed row written");
    ok_rows += status_d == MECHGEN_OK;
    const int status_f = k->run_f(param_f, in_f + row * k->n_in, want_f);
    if (k->run_prepared_f(prepared_f, in_f + row * k->n_in, got_f) != status_f)
      fail(m, k, what, row, "float: status differs from the kernel's with parameters");
    if (memcmp(want_f, got_f, sizeof(float) * (size_t)k->n_out) != 0)
      fail(m, k, what, row, status_f == MECHGEN_OK ? "float: outputs differ" : "float: failed row written");
  }
  return ok_rows;
}

static void check_kernel(const mechgen_model_info* m, const mechgen_kernel_info* k, int* mixed) {
  if (k->n_in > MAX_VALUES || k->n_out > MAX_VALUES || k->n_prepared > MAX_PREPARED || m->n_params > MAX_PARAMS) {
    fail(m, k, "", -1, "more values than the test holds");
    return;
  }
  if (!k->prepare_d || !k->prepare_f || !k->run_prepared_d || !k->run_prepared_f) {
    fail(m, k, "", -1, "no prepared form in the table");
    return;
  }
  make_rows(k->n_in, in_d, 11u + (unsigned long)k->n_in);
  for (int i = 0; i < ROWS * k->n_in; ++i) in_f[i] = (float)in_d[i];
  double param_d[MAX_PARAMS];
  float param_f[MAX_PARAMS];
  /* the defaults, then every parameter 3 % larger (another geometry, other masses) */
  for (int i = 0; i < m->n_params; ++i) param_d[i] = m->param_defaults[i], param_f[i] = (float)param_d[i];
  const int ok_rows = compare_rows(m, k, "defaults", param_d, param_f);
  if (ok_rows > 0 && ok_rows < ROWS) ++*mixed;
  for (int i = 0; i < m->n_params; ++i) param_d[i] *= 1.03, param_f[i] = (float)param_d[i];
  compare_rows(m, k, "defaults x 1.03", param_d, param_f);
  /* a NaN parameter: prepare fails or no call succeeds; a failed prepare writes nothing */
  for (int p = 0; p < m->n_params; ++p) {
    for (int i = 0; i < m->n_params; ++i) param_d[i] = m->param_defaults[i];
    param_d[p] = nan("");
    for (int i = 0; i < k->n_prepared; ++i) prepared_d[i] = poison_d;
    const int prepared = k->prepare_d(param_d, prepared_d);
    if (prepared != MECHGEN_OK) {
      for (int i = 0; i < k->n_prepared; ++i)
        if (memcmp(&prepared_d[i], &poison_d, sizeof poison_d) != 0) fail(m, k, "NaN parameter", p, "a failed prepare wrote");
      for (int row = 0; row < ROWS; ++row)
        if (k->run_d(param_d, in_d + row * k->n_in, want_d) == MECHGEN_OK)
          fail(m, k, "NaN parameter", row, "prepare failed, yet the kernel with these parameters succeeds");
    } else {
      for (int row = 0; row < ROWS; ++row) {
        for (int j = 0; j < k->n_out; ++j) want_d[j] = got_d[j] = poison_d;
        const int status_d = k->run_d(param_d, in_d + row * k->n_in, want_d);
        if (k->run_prepared_d(prepared_d, in_d + row * k->n_in, got_d) != status_d ||
            memcmp(want_d, got_d, sizeof(double) * (size_t)k->n_out) != 0)
          fail(m, k, "NaN parameter", row, "the prepared kernel differs from the kernel with parameters");
      }
    }
  }
}

/* The warm-start entry points: a closed form (the start is not read) and an iterating Newton. */
static void check_warm(void) {
  double prepared[MECHGEN_CAPAMAN_FORWARD_KINEMATICS_N_PREPARED + MECHGEN_PRISMATIC_DELTA_FORWARD_KINEMATICS_N_PREPARED + 1];
  double q[3] = {0.20, 0.21, 0.19}, start[3] = {0.0, 0.0, -0.2}, want[3], got[3];
  if (mechgen_prismatic_delta_forward_kinematics_prepare_d(NULL, prepared) != MECHGEN_OK) ++failures;
  for (int i = 0; i < 3; ++i) want[i] = got[i] = poison_d;
  int status = mechgen_prismatic_delta_forward_kinematics_warm_d(NULL, q, start, want);
  if (status != MECHGEN_OK || mechgen_prismatic_delta_forward_kinematics_prepared_warm_d(prepared, q, start, got) != status ||
      memcmp(want, got, sizeof want) != 0) {
    printf("FAIL prismatic_delta/forward_kinematics: _prepared_warm_d differs from _warm_d\n");
    ++failures;
  }
  double angles[3] = {1.50, 1.62, 1.55}, pose_start[9], pose_want[9], pose_got[9];
  if (mechgen_capaman_forward_kinematics_d(NULL, angles, pose_start) != MECHGEN_OK) {
    printf("FAIL capaman/forward_kinematics: no pose to start from\n");
    ++failures;
  }
  angles[0] += 0.01;  /* the previous pose as the start of the next */
  if (mechgen_capaman_forward_kinematics_prepare_d(NULL, prepared) != MECHGEN_OK) ++failures;
  for (int i = 0; i < 9; ++i) pose_want[i] = pose_got[i] = poison_d;
  status = mechgen_capaman_forward_kinematics_warm_d(NULL, angles, pose_start, pose_want);
  if (status != MECHGEN_OK || mechgen_capaman_forward_kinematics_prepared_warm_d(prepared, angles, pose_start, pose_got) != status ||
      memcmp(pose_want, pose_got, sizeof pose_want) != 0) {
    printf("FAIL capaman/forward_kinematics: _prepared_warm_d differs from _warm_d (status %d)\n", status);
    ++failures;
  }
}

int main(void) {
  for (size_t i = 0; i < sizeof models / sizeof models[0]; ++i) {
    int mixed = 0;
    for (int k = 0; k < models[i]->n_kernels; ++k) check_kernel(models[i], &models[i]->kernels[k], &mixed);
    printf("%s: %d kernels, %d of them with ok and failed rows mixed\n", models[i]->name, models[i]->n_kernels, mixed);
    if (mixed == 0) fail(models[i], NULL, "", -1, "no kernel saw both outcomes; the rows test nothing about failed rows");
  }
  check_warm();
  printf("%s\n", failures ? "FAILED" : "prepared: ok");
  return failures ? 1 : 0;
}

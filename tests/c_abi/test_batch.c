/* exam_: the batch entry points (<prefix>_<model>_<kernel>_batch_d/_f), from C, for every kernel
 * of every built-in model through its mechgen_model_info table: on rows that mix states the
 * kernel accepts and states it rejects, each row's status and outputs are bit for bit those of
 * the scalar entry point; a failed row's outputs are untouched; the count returned is the number
 * of failed rows; NULL parameters are the defaults. */
#include <mechgen/c_api.h>
#include <mechgen/status.h>

#include "rows.h"
#include "linked_models.inc" /* MECHGEN_BUILTIN_MODELS(X): the models of mechgen_kernels */

#include <math.h>
#include <stdio.h>
#include <string.h>

#define DECLARE_MODEL(m) extern const mechgen_model_info mechgen_##m##_model;
MECHGEN_BUILTIN_MODELS(DECLARE_MODEL)
#define MODEL_POINTER(m) &mechgen_##m##_model,
static const mechgen_model_info* const models[] = {MECHGEN_BUILTIN_MODELS(MODEL_POINTER)};

enum { MAX_VALUES = 256 };
static int failures = 0;

static void fail(const mechgen_model_info* m, const mechgen_kernel_info* k, const char* scalar, int row, const char* what) {
  if (failures < 20) printf("FAIL %s/%s %s row %d: %s\n", m->name, k->name, scalar, row, what);
  ++failures;
}

static double in_d[ROWS * MAX_VALUES], out_d[ROWS * MAX_VALUES], one_d[MAX_VALUES];
static float in_f[ROWS * MAX_VALUES], out_f[ROWS * MAX_VALUES], one_f[MAX_VALUES];
static int status[ROWS];

static const double poison_d = -12345.678;
static const float poison_f = -12345.678f;

static void check_kernel(const mechgen_model_info* m, const mechgen_kernel_info* k, int* mixed) {
  if (k->n_in > MAX_VALUES || k->n_out > MAX_VALUES) {
    fail(m, k, "", -1, "more values than the test holds");
    return;
  }
  if (!k->run_batch_d || !k->run_batch_f) {
    fail(m, k, "", -1, "no batch entry point in the table");
    return;
  }
  make_rows(k->n_in, in_d, 7u + (unsigned long)k->n_in);
  for (int i = 0; i < ROWS * k->n_in; ++i) in_f[i] = (float)in_d[i];
  int ok_rows = 0;

  for (int i = 0; i < ROWS * k->n_out; ++i) out_d[i] = poison_d;
  const size_t failed_d = k->run_batch_d(NULL, ROWS, in_d, out_d, status);
  size_t counted = 0;
  for (int row = 0; row < ROWS; ++row) {
    for (int j = 0; j < k->n_out; ++j) one_d[j] = poison_d;
    const int want = k->run_d(m->param_defaults, in_d + row * k->n_in, one_d);
    if (status[row] != want) fail(m, k, "double", row, "status differs from the scalar kernel's");
    if (memcmp(one_d, out_d + row * k->n_out, sizeof(double) * (size_t)k->n_out) != 0)
      fail(m, k, "double", row, want == MECHGEN_OK ? "outputs differ from the scalar kernel's" : "failed row written");
    counted += status[row] != MECHGEN_OK;
    ok_rows += status[row] == MECHGEN_OK;
  }
  if (failed_d != counted) fail(m, k, "double", -1, "returned count is not the number of failed rows");

  for (int i = 0; i < ROWS * k->n_out; ++i) out_f[i] = poison_f;
  const size_t failed_f = k->run_batch_f(NULL, ROWS, in_f, out_f, status);
  counted = 0;
  for (int row = 0; row < ROWS; ++row) {
    for (int j = 0; j < k->n_out; ++j) one_f[j] = poison_f;
    const int want = k->run_f(NULL, in_f + row * k->n_in, one_f);
    if (status[row] != want) fail(m, k, "float", row, "status differs from the scalar kernel's");
    if (memcmp(one_f, out_f + row * k->n_out, sizeof(float) * (size_t)k->n_out) != 0)
      fail(m, k, "float", row, want == MECHGEN_OK ? "outputs differ from the scalar kernel's" : "failed row written");
    counted += status[row] != MECHGEN_OK;
  }
  if (failed_f != counted) fail(m, k, "float", -1, "returned count is not the number of failed rows");
  if (ok_rows > 0 && ok_rows < ROWS) ++*mixed;
}

int main(void) {
  int mixed_inverse_kinematics = 0;
  for (size_t i = 0; i < sizeof models / sizeof models[0]; ++i) {
    int mixed = 0;
    for (int k = 0; k < models[i]->n_kernels; ++k) {
      const mechgen_kernel_info* kernel = &models[i]->kernels[k];
      int mixed_here = 0;
      check_kernel(models[i], kernel, &mixed_here);
      mixed += mixed_here;
      if (strcmp(kernel->name, "inverse_kinematics") == 0) mixed_inverse_kinematics += mixed_here;
    }
    printf("%s: %d kernels, %d of them with ok and failed rows mixed\n", models[i]->name, models[i]->n_kernels, mixed);
    if (mixed == 0) {
      printf("FAIL %s: no kernel saw both outcomes; the rows test nothing about failed rows\n", models[i]->name);
      ++failures;
    }
  }
  if (mixed_inverse_kinematics == 0) {
    printf("FAIL: no model's inverse_kinematics saw both outcomes\n");
    ++failures;
  }
  printf("%s\n", failures ? "FAILED" : "batch: ok");
  return failures ? 1 : 0;
}

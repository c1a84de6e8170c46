/* The C view of a generated model as data: every kernel's name, counts, input and output
 * names and entry points, for C firmware, FFI bindings and generic tools. */
#ifndef MECHGEN_C_API_H
#define MECHGEN_C_API_H

#ifdef __cplusplus
extern "C" {
#endif

#include <stddef.h>

typedef int (*mechgen_kernel_d)(const double* param, const double* in, double* out);
typedef int (*mechgen_kernel_f)(const float* param, const float* in, float* out);
/* n states at once: in holds n rows of n_in values, out n rows of n_out, status n statuses; a
 * row whose status is not MECHGEN_OK leaves its out row untouched. Returns how many failed. */
typedef size_t (*mechgen_batch_kernel_d)(const double* param, size_t n, const double* in, double* out, int* status);
typedef size_t (*mechgen_batch_kernel_f)(const float* param, size_t n, const float* in, float* out, int* status);
/* The prepared form: prepare computes a kernel's n_prepared parameter-only values from param
 * (NULL: the defaults) into prepared, once per parameter set; run_prepared_d/_f then take them
 * in place of param (a mechgen_kernel_d/_f whose first argument is those values). */
typedef int (*mechgen_prepare_d)(const double* param, double* prepared);
typedef int (*mechgen_prepare_f)(const float* param, float* prepared);

typedef struct {
  const char* name;                /* e.g. "inverse_kinematics" */
  int n_in, n_out;
  const char* const* input_names;  /* n_in names, in input order */
  const char* const* output_names; /* n_out names, in output order */
  mechgen_kernel_d run_d;
  mechgen_kernel_f run_f;
  mechgen_batch_kernel_d run_batch_d;
  mechgen_batch_kernel_f run_batch_f;
  int n_prepared;                  /* values of the prepared form (may be 0) */
  mechgen_prepare_d prepare_d;     /* the prepared form; NULL for baked kernels (no parameters) */
  mechgen_prepare_f prepare_f;
  mechgen_kernel_d run_prepared_d; /* (const double* prepared, const double* in, double* out) */
  mechgen_kernel_f run_prepared_f;
} mechgen_kernel_info;

typedef struct {
  const char* name;         /* the model's name */
  const char* model_hash;   /* FNV-1a 64 of the model file it was generated from */
  int n_params;
  const char* const* param_names;
  const double* param_defaults;
  int n_kernels;
  const mechgen_kernel_info* kernels;
} mechgen_model_info;

#ifdef __cplusplus
}
#endif

#endif /* MECHGEN_C_API_H */

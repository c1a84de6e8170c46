/* Tables shared by the QEMU runner (target/runner.c) and the host program
 * (host/mechgen_embedded_host.cpp): which models and kernels exist, and the input rows to run.
 *
 * Nothing here names a model or a kernel. The per-model registry (harness/model_registry.c.in,
 * instantiated by CMake for each folder of generated/) is filled from the model header's X-macro
 * MECHGEN_<MODEL>_KERNELS(X); the input tables are written by the host program from
 * tests/embedded/states/<model>/<kernel>.csv. C99 and C++ compatible. */
#ifndef MECHGEN_EMBEDDED_H
#define MECHGEN_EMBEDDED_H

#ifdef __cplusplus
extern "C" {
#endif

typedef int (*mechgen_embedded_fn_d)(const double* param, const double* in, double* out);
typedef int (*mechgen_embedded_fn_f)(const float* param, const float* in, float* out);

typedef struct {
  const char* name; /* kernel name as in the X-macro, lowercase */
  unsigned n_in;
  unsigned n_out;
  mechgen_embedded_fn_d fn_d;
  mechgen_embedded_fn_f fn_f;
} mechgen_embedded_kernel;

typedef struct {
  const char* name; /* folder name in generated/ */
  unsigned n_params;
  const double* param_defaults;
  unsigned n_kernels;
  const mechgen_embedded_kernel* kernels;
} mechgen_embedded_model;

/* All models of the build, in the order of MECHGEN_MODELS (generated models.c). */
extern const mechgen_embedded_model* const mechgen_embedded_models[];
extern const unsigned mechgen_embedded_n_models;

/* One table of input rows for one kernel: n_rows x n_in doubles, row-major. */
typedef struct {
  const char* model;
  const char* kernel;
  unsigned n_rows;
  unsigned n_in;
  const double* values;
} mechgen_embedded_input_table;

/* Written by the host program (inputs.c in the build directory); empty_inputs.c otherwise. */
extern const mechgen_embedded_input_table mechgen_embedded_inputs[];
extern const unsigned mechgen_embedded_n_inputs;

#ifdef __cplusplus
}
#endif

#endif

// The models linked into a program with the static mechgen_kernels library (the tests and
// benchmarks that call the kernels directly): the list comes from the build (CMake writes
// linked_models.inc from the folders in generated/), so nothing here names a model. The
// mechgen command does not use this: it loads each model's shared library at run time
// (kernel_library.cpp).
#include "cli.hpp"

#include "linked_models.inc"  // MECHGEN_BUILTIN_MODELS(X): X(model) for every generated model

#define MECHGEN_DECLARE(model) extern "C" const mechgen_model_info mechgen_##model##_model;
MECHGEN_BUILTIN_MODELS(MECHGEN_DECLARE)
#undef MECHGEN_DECLARE

namespace mechgen::cli {

std::vector<const mechgen_model_info*> builtin_models() {
#define MECHGEN_ENTRY(model) &mechgen_##model##_model,
  return {MECHGEN_BUILTIN_MODELS(MECHGEN_ENTRY)};
#undef MECHGEN_ENTRY
}

const mechgen_model_info* builtin_model(const std::string& name) {
  for (const mechgen_model_info* m : builtin_models())
    if (name == m->name) return m;
  return nullptr;
}

}  // namespace mechgen::cli

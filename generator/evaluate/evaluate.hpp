// Numeric evaluation of a kernel straight from its symbolic expressions (GiNaC's expression
// trees walked in double, shared subtrees once),
// independent of the optimiser and the emitter: the second leg of the verification matrix,
// and how `mechgen eval` runs a model file that has no compiled kernels.
#pragma once

#include "model/kernel.hpp"
#include "model/model.hpp"

#include <mechgen/status.hpp>

#include <vector>

namespace mechgen {

/// Evaluates `kernel` at the given parameter values (declaration order) and inputs (the
/// kernel's input order). Returns the status a compiled kernel would return; `outputs` is
/// filled only on Status::ok.
Status evaluate_symbolic(const Model& model, const Kernel& kernel, const std::vector<double>& parameters,
                         const std::vector<double>& inputs, std::vector<double>& outputs);

/// The same for a Newton kernel started from `warm_start` instead of the initial guess.
Status evaluate_symbolic_from(const Model& model, const Kernel& kernel,
                              const std::vector<double>& parameters, const std::vector<double>& inputs,
                              const std::vector<double>& warm_start, std::vector<double>& outputs);

}  // namespace mechgen

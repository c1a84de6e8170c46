// Numeric evaluation of a kernel straight from its symbolic expressions (GiNaC's expression
// trees walked in double, shared subtrees once),
// independent of the optimiser and the emitter: the second leg of the verification matrix,
// and how `mechgen eval` runs a model file that has no compiled kernels.
#pragma once

#include "model/kernel.hpp"
#include "model/model.hpp"

#include <mechgen/status.hpp>

#include <memory>
#include <vector>

namespace mechgen {

/// One kernel's symbolic expressions made ready for many states: the trees are walked once,
/// into a list of double operations (each shared subtree once, in the order a depth-first
/// walk meets it), which then gives every state the numbers and the status of that walk.
/// Keeps references to `model` and `kernel`, which must outlive it.
class SymbolicEvaluator {
 public:
  SymbolicEvaluator(const Model& model, const Kernel& kernel);
  ~SymbolicEvaluator();
  SymbolicEvaluator(const SymbolicEvaluator&) = delete;
  SymbolicEvaluator& operator=(const SymbolicEvaluator&) = delete;

  /// As evaluate_symbolic.
  Status operator()(const std::vector<double>& parameters, const std::vector<double>& inputs,
                    std::vector<double>& outputs) const;
  /// As evaluate_symbolic_from.
  Status from(const std::vector<double>& parameters, const std::vector<double>& inputs,
              const std::vector<double>& warm_start, std::vector<double>& outputs) const;

 private:
  struct Tapes;
  void check_sizes(const std::vector<double>& parameters, const std::vector<double>& inputs) const;
  const Model* model_;
  const Kernel* kernel_;
  std::unique_ptr<Tapes> tapes_;
};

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

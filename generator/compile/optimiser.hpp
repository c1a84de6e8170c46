// The optimiser: symbolic kernel → a DAG of shared subexpressions (a Program) ready to print.
//
// GiNaC has no common-subexpression elimination, and its canonical forms are not the cheapest
// to evaluate (it pulls numeric content out of powers: (x + a/2)² becomes ¼(2x + a)²). The
// optimiser builds its own hash-consed DAG with:
//   - signs lifted into sums, so that a − b and b − a share one node;
//   - the parameter-only part of every sum grouped and made monic, so that
//     x + ½(s_B − s_P) and x − ½(s_B − s_P) share s_B − s_P and ½(s_B − s_P);
//   - numeric content pushed back into integer powers: ¼(2x + a)² → (x + a/2)²;
//   - integer powers as products (x⁴ = (x²)²), x^(1/2) as sqrt, x^(−n) as a division;
//   - one reciprocal per divisor used more than once;
//   - symbol-free subexpressions folded into one constant, printed losslessly later.
//
// The stages: lowering.hpp (GiNaC → the hash-consed DAG of dag.hpp), sharing.hpp (pairs and
// reciprocals shared), program.hpp (the resulting IR). Input: a Kernel and its leaves.
// Output: a Program per straight-line part of the kernel (CompiledKernel).
#pragma once

#include "model/kernel.hpp"
#include "model/model.hpp"
#include "compile/program.hpp"

#include <vector>

namespace mechgen {

/// Builds the optimised program of a kernel's bindings and outputs over the given leaves.
Program optimise(const Kernel& kernel, const std::vector<Leaf>& leaves);

/// A kernel as programs: the body, and for Newton kernels the step and the initial guess.
/// Leaves: the parameters (unless baked), then `in` (the kernel's inputs), then `u` (the
/// Newton unknowns, for the step and the body of Newton kernels).
struct CompiledKernel {
  Program body, step, guess;
  bool newton = false;
  /// A Newton kernel whose guess is exact (the model's closed_form): it never iterates, and
  /// `step` is not emitted.
  bool closed_form = false;
  /// Per call of a straight-line or closed-form kernel (guess + body); per iteration + body
  /// for Newton.
  OpCount count() const;
  OpCount parameter_only_count() const;  ///< the part of count() on parameters only
};

/// Optimises every program of a kernel. With `parameters_as_leaves` false the kernel must
/// already have its parameters substituted (--bake).
CompiledKernel compile_kernel(const Model& model, const Kernel& kernel, bool parameters_as_leaves);

/// The number of operations of the expressions as GiNaC holds them (before optimisation):
/// every tree node counted every time it appears, integer powers by repeated multiplication.
OpCount count_unoptimised(const Kernel& kernel);
/// The same for what count() of the compiled kernel covers: with the Newton step per
/// iteration, or with the closed-form guess.
OpCount count_unoptimised_call(const Kernel& kernel);

}  // namespace mechgen

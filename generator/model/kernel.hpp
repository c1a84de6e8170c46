// A kernel as the derivation hands it to the optimiser: named inputs, intermediate
// bindings, named outputs — symbolic, before any code exists.
#pragma once

#include "model/kernel_id.hpp"

#include <ginac/ginac.h>

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace mechgen {

/// A named scalar of a kernel's interface (an input or an output) with its unit.
struct Variable {
  std::string name;
  GiNaC::ex value;  ///< inputs: the symbol; outputs: the expression
  std::string unit;
};

/// A square linear system A x = b too large to invert symbolically (nothing above 3×3: the
/// cofactor expressions swell): its entries are expressions, and the kernel solves it
/// numerically, by the elimination planned for it (generator/plan/sparse_elimination.hpp).
struct LinearSystem {
  GiNaC::matrix A;
  std::vector<GiNaC::ex> b;
  std::vector<GiNaC::symbol> x;  ///< the unknowns, bound for later bindings and outputs
  /// Filled by the plan stage (generator/plan/plan.hpp): A (row-major) at a few consistent states
  /// of the model (empty: none assembled, pivots by structure alone), and the pivots of its
  /// elimination as (row, column) in order (generator/plan/sparse_elimination.hpp).
  std::vector<std::vector<double>> probes;
  std::vector<std::pair<unsigned, unsigned>> pivot_order;
  /// Set when the kernel wants det A instead of a solution (b is then zero and x unused): the
  /// symbol is bound to the product of the planned elimination's pivots with the sign of its
  /// row and column permutations (the singularity kernel above 3×3).
  std::optional<GiNaC::symbol> determinant;
};

/// An intermediate quantity computed once and then used by later bindings and outputs
/// (e.g. the joint coordinates of the inverse kinematics inside a fused dynamics kernel),
/// or, when `system` is set, the solution of a linear system.
struct Binding {
  GiNaC::symbol target;
  GiNaC::ex value;
  std::shared_ptr<LinearSystem> system;
};

struct Kernel;

/// A divisor's conditioning check: the kernel returns `singular` where value² ≤ ε · scale
/// (ε the scalar's machine epsilon: the scale-free ratio |value| / √scale at most √ε,
/// mechgen::ill_conditioned in runtime/mechgen/scalar.hpp). `value` is a determinant by
/// cofactors (scale: the product of the squared norms of its rows) or a diagonal pivot
/// (scale: its row's squared norm), as solve_small binds them (derive/linear_algebra.hpp).
struct Conditioning {
  GiNaC::ex value;
  GiNaC::ex scale;
};

/// Newton's method on a square system: the kernel's outputs solve residual(inputs, u) = 0.
struct NewtonIteration {
  std::vector<GiNaC::symbol> unknowns;   ///< u, in output order
  std::vector<GiNaC::ex> initial_guess;  ///< u0 as expressions of the kernel's inputs
  std::vector<Binding> guess_bindings;   ///< intermediates of the initial guess
  /// The guess is the exact solution (a closed form): without a warm start no iteration runs.
  bool guess_is_exact = false;
  int max_iterations = 0;         ///< from the model's ForwardKinematicsSettings (its defaults there)
  double tolerance = 0;           ///< on max |Δu|, in the unknowns' units (double)
  double tolerance_float = 0;     ///< the same for float
};

/// One emitted function. Straight-line kernels evaluate `bindings` then `outputs`;
/// Newton kernels evaluate the `step` kernel (inputs + unknowns → Δu) until |Δu| ≤ tol.
struct Kernel {
  KernelId id = KernelId::closure;  ///< which kernel (its step and guess share the id)
  std::string name;      ///< kernel_name(id), or "<name>_step" / "<name>_initial_guess"
  std::string summary;   ///< one sentence: the physics, for the doc comment
  std::string equation;  ///< the equation implemented, as a formula
  std::string cite;      ///< where the model file says it comes from (its `references`), or empty
  std::vector<Variable> inputs;
  std::vector<Binding> bindings;
  std::vector<Variable> outputs;
  std::optional<NewtonIteration> newton;
  std::vector<Kernel> step;  ///< exactly one element for Newton kernels: the step Δu
  /// For a <kernel>_sensitivity kernel (same id as its base kernel): the parameters it
  /// differentiates by, in order; empty for every other kernel.
  std::vector<std::string> sensitivity_parameters;
  /// The conditioning checks of the divisors its solves introduce.
  std::vector<Conditioning> conditions;
};

/// The initial guess of a Newton kernel as a straight-line kernel of the same inputs: its
/// guess_bindings, then one output per unknown (what the emitter compiles as
/// <kernel>_initial_guess, and what the evaluators and the op counts run).
inline Kernel initial_guess_kernel(const Kernel& k) {
  Kernel guess{k.id, k.name + "_initial_guess", "", "", "", k.inputs, k.newton->guess_bindings, {}, {}, {}, {}, {}};
  for (size_t i = 0; i < k.newton->unknowns.size(); ++i)
    guess.outputs.push_back({k.newton->unknowns[i].get_name(), k.newton->initial_guess[i], ""});
  return guess;
}

}  // namespace mechgen

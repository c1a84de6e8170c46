// Random consistent states of a model, for `mechgen check` and the tests: actuated
// coordinates near the home pose, the rest by the model's own direct kinematics.
#pragma once

#include "derive/derivation.hpp"

#include <mechgen/status.hpp>

#include <functional>
#include <random>
#include <vector>

namespace mechgen {

/// A consistent state: coordinates, rates and accelerations in [actuated; dependent] order, and
/// (for a model with dynamics) the actuator forces Q that produce these accelerations, which
/// the forward dynamics kernels take as inputs Q1..Qn.
struct State {
  std::vector<double> q, q_d, q_dd;
  std::vector<double> forces;
};

/// How far from home the actuated coordinates are drawn, as a fraction of max(|home|, 0.1).
inline constexpr double default_spread = 0.1;

/// How sampling evaluates a kernel (inputs in its order → outputs, and the kernel's status).
/// Empty: the symbolic expressions (evaluate_symbolic); `mechgen sample` passes the model's
/// compiled kernels, which make the same checks and return the same statuses, far faster.
using KernelEvaluator =
    std::function<Status(const Kernel& kernel, const std::vector<double>& inputs, std::vector<double>& outputs)>;

/// The symbolic expressions, each kernel's trees walked once (SymbolicEvaluator) the first time
/// the evaluator meets it and kept: for drawing many states. The model and the kernels it is
/// given must outlive it.
KernelEvaluator symbolic_kernels(const Model& model, const std::vector<double>& parameters);

/// Draws a state: actuated coordinates home ± spread·max(|home|, 0.1), rates and
/// accelerations uniform in ±1 (units/s, units/s²), the dependent ones by the direct kinematics,
/// velocity and acceleration kernels, and the forces by the inverse dynamics (when the
/// derivation has it; no random draw, so that the states drawn are the same with and without
/// dynamics). Returns false when the drawn actuated coordinates do not assemble (a kernel
/// returned a status other than ok).
bool sample_state(const Derivation& d, const std::vector<double>& parameters, std::mt19937_64& rng,
                  State& state, double spread = default_spread, const KernelEvaluator& evaluate = {});

/// The model's default parameter values, in declaration order.
std::vector<double> default_parameters(const Model& model);

/// The inputs of a kernel taken from a state, by name (x, x_d, x_dd, ...).
std::vector<double> kernel_inputs(const Derivation& d, const Kernel& kernel, const State& state);

/// The kernel of the derivation with that identity (or name, as a user types it), or nullptr.
const Kernel* find_kernel(const Derivation& d, KernelId id);
const Kernel* find_kernel(const Derivation& d, const std::string& name);

/// How many draws sample_states makes per state it is asked for, at most: a model whose
/// actuated range around home rarely assembles is reported short, not sampled for ever.
inline constexpr int sampling_attempts_per_state = 20;

/// Up to `count` consistent states (fewer when the attempts run out), in the order drawn.
std::vector<State> sample_states(const Derivation& d, const std::vector<double>& parameters, std::mt19937_64& rng,
                                 int count, double spread = default_spread, const KernelEvaluator& evaluate = {});

}  // namespace mechgen

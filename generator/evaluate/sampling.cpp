#include "evaluate/sampling.hpp"

#include "evaluate/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>

namespace mechgen {

std::vector<double> default_parameters(const Model& model) {
  std::vector<double> values;
  for (const Parameter& p : model.parameters) values.push_back(p.value.to_double());
  return values;
}

const Kernel* find_kernel(const Derivation& d, KernelId id) {
  for (const Kernel& k : d.kernels)
    if (k.id == id && k.sensitivity_parameters.empty()) return &k;  // not a <kernel>_sensitivity
  return nullptr;
}

const Kernel* find_kernel(const Derivation& d, const std::string& name) {
  for (const Kernel& k : d.kernels)  // by its emitted name: <kernel>_sensitivity too
    if (k.name == name) return &k;
  return nullptr;
}

namespace {

/// The kernel sampling needs, or a clear error (a derivation without it cannot sample states).
const Kernel& required_kernel(const Derivation& d, KernelId id) {
  if (const Kernel* k = find_kernel(d, id)) return *k;
  throw std::runtime_error("sampling states of " + (d.model ? d.model->name : std::string("the model")) +
                           " needs its " + std::string(kernel_name(id)) + " kernel, which the derivation does not have");
}

}  // namespace

std::vector<double> kernel_inputs(const Derivation& d, const Kernel& kernel, const State& state) {
  const std::vector<GiNaC::symbol> q = all_coordinates(d);
  std::vector<double> inputs;
  for (const Variable& in : kernel.inputs) {
    bool found = false;
    for (size_t i = 0; i < q.size() && !found; ++i) {
      const std::string name = q[i].get_name();
      if (in.name == name) inputs.push_back(state.q[i]), found = true;
      else if (in.name == name + "_d") inputs.push_back(state.q_d[i]), found = true;
      else if (in.name == name + "_dd") inputs.push_back(state.q_dd[i]), found = true;
    }
    for (size_t i = 0; i < state.forces.size() && !found; ++i)
      if (in.name == "Q" + std::to_string(i + 1)) inputs.push_back(state.forces[i]), found = true;
    if (!found) throw std::logic_error("kernel input " + in.name + " is not part of a state");
  }
  return inputs;
}

KernelEvaluator symbolic_kernels(const Model& model, const std::vector<double>& parameters) {
  auto evaluators = std::make_shared<std::map<const Kernel*, std::unique_ptr<SymbolicEvaluator>>>();
  return [&model, parameters, evaluators](const Kernel& kernel, const std::vector<double>& in,
                                          std::vector<double>& out) {
    std::unique_ptr<SymbolicEvaluator>& e = (*evaluators)[&kernel];
    if (!e) e = std::make_unique<SymbolicEvaluator>(model, kernel);
    return (*e)(parameters, in, out);
  };
}

bool sample_state(const Derivation& d, const std::vector<double>& parameters, std::mt19937_64& rng,
                  State& state, double spread, const KernelEvaluator& evaluate) {
  const Model& model = *d.model;
  auto run = [&](const Kernel& kernel, const std::vector<double>& in, std::vector<double>& out) {
    return evaluate ? evaluate(kernel, in, out) : evaluate_symbolic(model, kernel, parameters, in, out);
  };
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const size_t n = d.q_ind.size();
  std::vector<double> actuated(n), rates(n), accelerations(n);
  for (size_t i = 0; i < n; ++i) {
    const double home = model.actuated[i].home.to_double();
    actuated[i] = home + spread * std::max(std::fabs(home), 0.1) * unit(rng);
    rates[i] = unit(rng);
    accelerations[i] = unit(rng);
  }
  const Kernel& fk = required_kernel(d, KernelId::forward_kinematics);
  const Kernel& fv = required_kernel(d, KernelId::forward_velocity);
  const Kernel& fa = required_kernel(d, KernelId::forward_acceleration);
  std::vector<double> dependent, dependent_rates, dependent_accelerations;
  if (run(fk, actuated, dependent) != Status::ok) return false;
  std::vector<double> pose = actuated;
  pose.insert(pose.end(), dependent.begin(), dependent.end());
  std::vector<double> in = pose;
  in.insert(in.end(), rates.begin(), rates.end());
  if (run(fv, in, dependent_rates) != Status::ok) return false;
  in.insert(in.end(), accelerations.begin(), accelerations.end());
  if (run(fa, in, dependent_accelerations) != Status::ok) return false;
  state.q = pose;
  state.q_d = rates;
  state.q_d.insert(state.q_d.end(), dependent_rates.begin(), dependent_rates.end());
  state.q_dd = accelerations;
  state.q_dd.insert(state.q_dd.end(), dependent_accelerations.begin(), dependent_accelerations.end());
  state.forces.clear();
  if (const Kernel* dynamics = find_kernel(d, KernelId::inverse_dynamics)) {
    std::vector<double> forces;
    if (run(*dynamics, kernel_inputs(d, *dynamics, state), forces) != Status::ok)
      return false;
    state.forces.assign(forces.begin(), forces.begin() + static_cast<long>(n));
  }
  return true;
}

std::vector<State> sample_states(const Derivation& d, const std::vector<double>& parameters, std::mt19937_64& rng,
                                 int count, double spread, const KernelEvaluator& evaluate) {
  std::vector<State> states;
  const KernelEvaluator run = evaluate ? evaluate : symbolic_kernels(*d.model, parameters);
  for (int attempt = 0; attempt < sampling_attempts_per_state * count && static_cast<int>(states.size()) < count;
       ++attempt) {
    State s;
    if (sample_state(d, parameters, rng, s, spread, run)) states.push_back(std::move(s));
  }
  return states;
}

}  // namespace mechgen

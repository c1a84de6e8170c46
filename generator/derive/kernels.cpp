#include "derive/kernels.hpp"

#include "derive/kernel_builder.hpp"
#include "derive/linear_algebra.hpp"
#include "derive/sensitivity.hpp"
#include "derive/strategies/strategies.hpp"

#include <sstream>

namespace mechgen {
namespace kernel_building {

using GiNaC::ex;
using GiNaC::matrix;
using GiNaC::symbol;

namespace {

std::string text(const ex& e) {
  std::ostringstream out;
  out << e;
  return out.str();
}

/// "½ " style prefix for a scale, empty for 1.
std::string scaled(const ex& scale) { return (scale - 1).is_zero() ? "" : text(scale) + " "; }

}  // namespace

/// The unit of a coordinate, or of its rate (name_d) or acceleration (name_dd).
std::string unit_of(const Model& model, const std::string& name) {
  for (const auto* list : {&model.actuated, &model.dependent})
    for (const Coordinate& c : *list) {
      if (name == c.name) return c.unit;
      if (c.unit.empty()) continue;
      if (name == c.name + "_d") return c.unit + "/s";
      if (name == c.name + "_dd") return c.unit + "/s^2";
    }
  return "";
}

std::vector<Variable> inputs(const Model& model, std::initializer_list<const std::vector<symbol>*> lists) {
  std::vector<Variable> v;
  for (const auto* list : lists)
    for (const symbol& s : *list) v.push_back({s.get_name(), s, unit_of(model, s.get_name())});
  return v;
}

void add_outputs(const Model& model, Kernel& k, const std::vector<symbol>& names,
                 const std::vector<ex>& values) {
  for (size_t i = 0; i < names.size(); ++i)
    k.outputs.push_back({names[i].get_name(), values[i], unit_of(model, names[i].get_name())});
}

/// Binds values[i] to targets[i] in k, in order.
void bind_all(Kernel& k, const std::vector<symbol>& targets, const std::vector<ex>& values) {
  for (size_t i = 0; i < targets.size(); ++i) k.bindings.push_back({targets[i], values[i], nullptr});
}

void matrix_outputs(Kernel& k, const std::string& name, const matrix& A, const ex& scale) {
  for (unsigned i = 0; i < A.rows(); ++i)
    for (unsigned j = 0; j < A.cols(); ++j)
      k.outputs.push_back({name + "_" + std::to_string(i + 1) + "_" + std::to_string(j + 1),
                           scale * A(i, j), ""});
}

/// A kernel with its name and the model's citation for it (from its `references`).
Kernel make_kernel(KernelId id, std::string summary, std::string equation, std::vector<Variable> inputs) {
  Kernel k;
  k.id = id;
  k.name = std::string(kernel_name(id));
  k.summary = std::move(summary);
  k.equation = std::move(equation);
  k.inputs = std::move(inputs);
  return k;
}

std::vector<Variable> join(std::vector<Variable> a, const std::vector<Variable>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

KernelBuilder::KernelBuilder(Derivation& d) : d_(d), model_(*d.model) {
  explicit_ik_ = !d.inverse_kinematics.empty();
  square_ = d.q_ind.size() == d.q_dep.size();
  if (explicit_ik_)
    for (size_t i = 0; i < d.q_ind.size(); ++i) ik_[d.q_ind[i]] = d.inverse_kinematics[i];
  for (size_t i = 0; i < d.q_ind.size(); ++i) forces_.push_back(symbol("Q" + std::to_string(i + 1)));
}

void KernelBuilder::build() {
  closure();
  jacobians();
  singularity();
  if (explicit_ik_) inverse_kinematics();
  forward_kinematics();
  if (square_) inverse_velocity();
  forward_velocity();
  if (square_) inverse_acceleration();
  forward_acceleration();
  if (d_.has_dynamics) dynamics();
}

/// The pose inputs of kernels that take a task pose: the task coordinates alone when the
/// IK is explicit (fused into the kernel), all coordinates otherwise.
std::vector<Variable> KernelBuilder::task_pose() const {
  return explicit_ik_ ? inputs(model_, {&d_.q_dep}) : inputs(model_, {&d_.q_ind, &d_.q_dep});
}

matrix KernelBuilder::gamma_ind() const { return substituted(d_.gamma_ind, ik_); }

matrix KernelBuilder::gamma_dep() const { return substituted(d_.gamma_dep, ik_); }

std::vector<ex> KernelBuilder::gamma2() const { return substituted(d_.gamma2, ik_); }

void KernelBuilder::closure() {
  Kernel k = make_kernel(KernelId::closure, "The closure (loop) equations Γ(q), zero on every assembled pose.",
           "Γ(q) = 0: |b − a|² − L² per distance, b − a per coincidence",
           inputs(model_, {&d_.q_ind, &d_.q_dep}));
  for (size_t i = 0; i < d_.closure.size(); ++i)
    k.outputs.push_back({"Gamma" + std::to_string(i + 1), d_.closure[i], ""});
  d_.kernels.push_back(k);
}

void KernelBuilder::jacobians() {
  const JacobianNaming& n = model_.jacobians;
  Kernel k = make_kernel(KernelId::jacobians,
           "The closure Jacobians " + n.dependent_name + " and " + n.actuated_name +
               " (row-major) at a pose.",
           n.dependent_name + " = " + scaled(n.dependent_scale) + "∂Γ/∂q_dep, " + n.actuated_name +
               " = " + scaled(n.actuated_scale) + "∂Γ/∂q_ind",
           inputs(model_, {&d_.q_ind, &d_.q_dep}));
  matrix_outputs(k, n.dependent_name, d_.gamma_dep, n.dependent_scale);
  matrix_outputs(k, n.actuated_name, d_.gamma_ind, n.actuated_scale);
  d_.kernels.push_back(k);
}

namespace {

/// det A: by cofactors up to 3×3; above, bound in `k` to the elimination the plan stage chooses
/// for A (LinearSystem::determinant: the product of its pivots with its permutations' sign).
ex determinant(Kernel& k, const matrix& A, const std::string& tag) {
  if (A.rows() <= 3) return small_determinant(A);
  auto system = std::make_shared<LinearSystem>();
  system->A = A;
  system->b.assign(A.rows(), 0);
  for (unsigned i = 0; i < A.rows(); ++i) system->x.push_back(symbol(tag + "_unused" + std::to_string(i + 1)));
  const symbol det(tag);
  system->determinant = det;
  k.bindings.push_back({symbol(tag + "_system"), 0, system});
  return det;
}

/// Hadamard's ratio |det A| / ∏ |row_i|: in [0, 1], 1 for orthogonal rows, 0 where A is singular,
/// unchanged by scaling any row (any closure equation) or the whole matrix.
ex hadamard_ratio(const ex& det, const matrix& A) {
  return GiNaC::abs(det) / GiNaC::sqrt(squared_row_norms_product(A));
}

}  // namespace

void KernelBuilder::singularity() {
  const JacobianNaming& n = model_.jacobians;
  Kernel k = make_kernel(KernelId::singularity,
           "The singularity measures: det " + n.dependent_name + " vanishes where the direct "
               "kinematics is singular, det " + n.actuated_name + " where the inverse is; the "
               "conditioning is Hadamard's ratio |det " + n.dependent_name + "| / ∏ |row_i|, in [0, 1], scale-free.",
           "det(" + n.dependent_name + "), det(" + n.actuated_name + "); |det A| / ∏_i |A_i,:| for A = " +
               n.dependent_name,
           inputs(model_, {&d_.q_ind, &d_.q_dep}));
  const ex sd = n.dependent_scale, si = n.actuated_scale;
  matrix dep = d_.gamma_dep.mul_scalar(sd), ind = d_.gamma_ind.mul_scalar(si);
  const ex det_dep = determinant(k, dep, "det_" + n.dependent_name + "_lu");
  k.outputs.push_back({"det_" + n.dependent_name, det_dep, ""});
  if (square_) k.outputs.push_back({"det_" + n.actuated_name, determinant(k, ind, "det_" + n.actuated_name + "_lu"), ""});
  // Γ_dep only: its rows (a leg's or a link's direction) vanish only on a degenerate link, where
  // `singular` is the answer, while a row of Γ_ind vanishes at an inverse-kinematics singularity
  // (the delta's horizontal rod), where det Γ_ind = 0 must come out as a value.
  k.outputs.push_back({"conditioning_" + n.dependent_name, hadamard_ratio(det_dep, dep), ""});
  d_.kernels.push_back(k);
}

void KernelBuilder::inverse_kinematics() {
  Kernel k = make_kernel(KernelId::inverse_kinematics,
           "The actuated coordinates that place the dependent (task) coordinates, closed form.",
           d_.inverse_kinematics_equation, inputs(model_, {&d_.q_dep}));
  add_outputs(model_, k, d_.q_ind, d_.inverse_kinematics);
  d_.kernels.push_back(k);
}

/// The Newton iteration that all direct-kinematics kernels share: solves Γ(q_ind, u) = 0.
void KernelBuilder::make_newton(Kernel& k) {
  const ForwardKinematicsSettings& s = model_.forward_kinematics;
  NewtonIteration newton;
  newton.unknowns = d_.q_dep;
  for (const Coordinate& c : model_.dependent) {
    const auto guess = s.initial_guess.find(c.name);
    newton.initial_guess.push_back(guess == s.initial_guess.end() ? ex(c.home) : guess->second);
  }
  newton.max_iterations = s.max_iterations;
  newton.tolerance = s.tolerance;
  newton.tolerance_float = s.tolerance_float;
  for (const DirectKinematicsStrategy strategy : direct_kinematics_strategies()) {
    if (const std::optional<DirectKinematicsResult> closed = strategy(d_)) {
      newton.guess_bindings = closed->bindings;
      newton.initial_guess = closed->dependent;
      newton.guess_is_exact = true;
      break;
    }
  }
  k.newton = newton;
  Kernel step = make_kernel(k.id, "One Newton step Δq_dep = Γ_dep⁻¹ Γ on the closure.", "Γ_dep Δ = Γ",
                            inputs(model_, {&d_.q_ind, &d_.q_dep}));
  step.name = k.name + "_step";
  std::vector<symbol> delta;
  for (const symbol& u : d_.q_dep) delta.push_back(symbol("delta_" + u.get_name()));
  add_outputs(model_, step, delta, solve_small(step, d_.gamma_dep, d_.closure, "dep"));
  for (size_t i = 0; i < delta.size(); ++i) step.outputs[i].unit = unit_of(model_, d_.q_dep[i].get_name());
  k.step = {step};
}

void KernelBuilder::forward_kinematics() {
  Kernel k = make_kernel(KernelId::forward_kinematics, "",
           "Γ(q_ind, q_dep) = 0 solved for q_dep",
           inputs(model_, {&d_.q_ind}));
  make_newton(k);
  k.summary = k.newton->guess_is_exact
                  ? "The dependent (task) coordinates for given actuated coordinates."
                  : "The dependent (task) coordinates for given actuated coordinates, by Newton's method "
                    "on the closure from a warm start or the model's initial guess.";
  add_outputs(model_, k, d_.q_dep, std::vector<ex>(d_.q_dep.begin(), d_.q_dep.end()));
  d_.kernels.push_back(k);
}

/// q̇_ind from Γ_ind q̇_ind = −Γ_dep q̇_dep (the closure differentiated once), bound into k.
void KernelBuilder::bind_inverse_rates(Kernel& k) {
  const matrix rows = side_by_side(gamma_ind(), gamma_dep());  // conditioning: the whole closure rows
  bind_all(k, d_.q_ind_d,
       solve_small(k, gamma_ind(), negate(multiply(gamma_dep(), {d_.q_dep_d.begin(), d_.q_dep_d.end()})), "ind",
                   &rows));
}

void KernelBuilder::bind_forward_rates(Kernel& k) {
  bind_all(k, d_.q_dep_d,
       solve_small(k, d_.gamma_dep, negate(multiply(d_.gamma_ind, {d_.q_ind_d.begin(), d_.q_ind_d.end()})), "dep"));
}

/// q̈_ind from Γ_ind q̈_ind = −Γ_dep q̈_dep − γ (the closure differentiated twice).
std::vector<ex> KernelBuilder::inverse_accelerations(Kernel& k) {
  const std::vector<ex> rhs =
      subtract(negate(multiply(gamma_dep(), {d_.q_dep_dd.begin(), d_.q_dep_dd.end()})), gamma2());
  const matrix rows = side_by_side(gamma_ind(), gamma_dep());  // conditioning: the whole closure rows
  return solve_small(k, gamma_ind(), rhs, "ind", &rows);
}

/// q̈_dep from Γ_dep q̈_dep = −Γ_ind q̈_ind − γ.
std::vector<ex> KernelBuilder::forward_accelerations(Kernel& k) {
  const std::vector<ex> rhs =
      subtract(negate(multiply(d_.gamma_ind, {d_.q_ind_dd.begin(), d_.q_ind_dd.end()})), d_.gamma2);
  return solve_small(k, d_.gamma_dep, rhs, "dep");
}

void KernelBuilder::inverse_velocity() {
  Kernel k = make_kernel(KernelId::inverse_velocity, "The actuated rates that produce given task rates at a pose.",
           "Γ_ind q̇_ind = −Γ_dep q̇_dep",
           join(task_pose(), inputs(model_, {&d_.q_dep_d})));
  bind_inverse_rates(k);
  add_outputs(model_, k, d_.q_ind_d, {d_.q_ind_d.begin(), d_.q_ind_d.end()});
  d_.kernels.push_back(k);
}

void KernelBuilder::forward_velocity() {
  Kernel k = make_kernel(KernelId::forward_velocity, "The task rates that given actuated rates produce at a pose.",
           "Γ_dep q̇_dep = −Γ_ind q̇_ind",
           inputs(model_, {&d_.q_ind, &d_.q_dep, &d_.q_ind_d}));
  bind_forward_rates(k);
  add_outputs(model_, k, d_.q_dep_d, {d_.q_dep_d.begin(), d_.q_dep_d.end()});
  d_.kernels.push_back(k);
}

void KernelBuilder::inverse_acceleration() {
  Kernel k = make_kernel(KernelId::inverse_acceleration,
           "The actuated accelerations that produce given task accelerations at a pose and rate.",
           "Γ_ind q̈_ind = −Γ_dep q̈_dep − γ",
           join(task_pose(), inputs(model_, {&d_.q_dep_d, &d_.q_dep_dd})));
  bind_inverse_rates(k);
  add_outputs(model_, k, d_.q_ind_dd, inverse_accelerations(k));
  d_.kernels.push_back(k);
}

void KernelBuilder::forward_acceleration() {
  Kernel k = make_kernel(KernelId::forward_acceleration,
           "The task accelerations that given actuated rates and accelerations produce at a pose.",
           "Γ_dep q̈_dep = −Γ_ind q̈_ind − γ",
           inputs(model_, {&d_.q_ind, &d_.q_dep, &d_.q_ind_d, &d_.q_ind_dd}));
  bind_forward_rates(k);
  add_outputs(model_, k, d_.q_dep_dd, forward_accelerations(k));
  d_.kernels.push_back(k);
}

}  // namespace kernel_building

void build_kernels(Derivation& d) {
  kernel_building::KernelBuilder(d).build();
  add_sensitivity_kernels(d);
  for (Kernel& k : d.kernels) {
    const auto cite = d.model->references.kernels.find(k.id);
    if (cite != d.model->references.kernels.end()) k.cite = cite->second;
  }
}

}  // namespace mechgen

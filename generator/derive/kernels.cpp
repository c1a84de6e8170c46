#include "derive/kernels.hpp"

#include "derive/linear_algebra.hpp"
#include "derive/strategies/strategies.hpp"

#include <sstream>

namespace mechgen {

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

/// The generic kernel builder: which coordinates are inputs, and what replaces the rest.
class KernelBuilder {
 public:
  explicit KernelBuilder(Derivation& d) : d_(d), model_(*d.model) {
    explicit_ik_ = !d.inverse_kinematics.empty();
    square_ = d.q_ind.size() == d.q_dep.size();
    if (explicit_ik_)
      for (size_t i = 0; i < d.q_ind.size(); ++i) ik_[d.q_ind[i]] = d.inverse_kinematics[i];
  }

  void build() {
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

 private:
  /// The pose inputs of kernels that take a task pose: the task coordinates alone when the
  /// IK is explicit (fused into the kernel), all coordinates otherwise.
  std::vector<Variable> task_pose() const {
    return explicit_ik_ ? inputs(model_, {&d_.q_dep}) : inputs(model_, {&d_.q_ind, &d_.q_dep});
  }
  matrix gamma_ind() const { return substituted(d_.gamma_ind, ik_); }
  matrix gamma_dep() const { return substituted(d_.gamma_dep, ik_); }
  std::vector<ex> gamma2() const { return substituted(d_.gamma2, ik_); }

  void closure() {
    Kernel k = make_kernel(KernelId::closure, "The closure (loop) equations Γ(q), zero on every assembled pose.",
             "Γ(q) = 0: |b − a|² − L² per distance, b − a per coincidence",
             inputs(model_, {&d_.q_ind, &d_.q_dep}));
    for (size_t i = 0; i < d_.closure.size(); ++i)
      k.outputs.push_back({"Gamma" + std::to_string(i + 1), d_.closure[i], ""});
    d_.kernels.push_back(k);
  }

  void jacobians() {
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

  void singularity() {
    if (d_.q_dep.size() > 3) return;
    const JacobianNaming& n = model_.jacobians;
    Kernel k = make_kernel(KernelId::singularity,
             "The singularity measures: det " + n.dependent_name + " vanishes where the direct "
                 "kinematics is singular, det " + n.actuated_name + " where the inverse is.",
             "det(" + n.dependent_name + "), det(" + n.actuated_name + ")",
             inputs(model_, {&d_.q_ind, &d_.q_dep}));
    const ex sd = n.dependent_scale, si = n.actuated_scale;
    matrix dep = d_.gamma_dep.mul_scalar(sd), ind = d_.gamma_ind.mul_scalar(si);
    k.outputs.push_back({"det_" + n.dependent_name, small_determinant(dep), ""});
    if (square_) k.outputs.push_back({"det_" + n.actuated_name, small_determinant(ind), ""});
    d_.kernels.push_back(k);
  }

  void inverse_kinematics() {
    Kernel k = make_kernel(KernelId::inverse_kinematics,
             "The actuated coordinates that place the dependent (task) coordinates, closed form.",
             "each Γ_i quadratic in one actuated coordinate, the model's branch",
             inputs(model_, {&d_.q_dep}));
    add_outputs(model_, k, d_.q_ind, d_.inverse_kinematics);
    d_.kernels.push_back(k);
  }

  /// The Newton iteration that all direct-kinematics kernels share: solves Γ(q_ind, u) = 0.
  void make_newton(Kernel& k) {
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

  void forward_kinematics() {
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
  void bind_inverse_rates(Kernel& k) {
    bind_all(k, d_.q_ind_d,
         solve_small(k, gamma_ind(), negate(multiply(gamma_dep(), {d_.q_dep_d.begin(), d_.q_dep_d.end()})), "ind"));
  }
  void bind_forward_rates(Kernel& k) {
    bind_all(k, d_.q_dep_d,
         solve_small(k, d_.gamma_dep, negate(multiply(d_.gamma_ind, {d_.q_ind_d.begin(), d_.q_ind_d.end()})), "dep"));
  }
  /// q̈_ind from Γ_ind q̈_ind = −Γ_dep q̈_dep − γ (the closure differentiated twice).
  std::vector<ex> inverse_accelerations(Kernel& k) {
    const std::vector<ex> rhs =
        subtract(negate(multiply(gamma_dep(), {d_.q_dep_dd.begin(), d_.q_dep_dd.end()})), gamma2());
    return solve_small(k, gamma_ind(), rhs, "ind");
  }
  /// q̈_dep from Γ_dep q̈_dep = −Γ_ind q̈_ind − γ.
  std::vector<ex> forward_accelerations(Kernel& k) {
    const std::vector<ex> rhs =
        subtract(negate(multiply(d_.gamma_ind, {d_.q_ind_dd.begin(), d_.q_ind_dd.end()})), d_.gamma2);
    return solve_small(k, d_.gamma_dep, rhs, "dep");
  }

  void inverse_velocity() {
    Kernel k = make_kernel(KernelId::inverse_velocity, "The actuated rates that produce given task rates at a pose.",
             "Γ_ind q̇_ind = −Γ_dep q̇_dep",
             join(task_pose(), inputs(model_, {&d_.q_dep_d})));
    bind_inverse_rates(k);
    add_outputs(model_, k, d_.q_ind_d, {d_.q_ind_d.begin(), d_.q_ind_d.end()});
    d_.kernels.push_back(k);
  }

  void forward_velocity() {
    Kernel k = make_kernel(KernelId::forward_velocity, "The task rates that given actuated rates produce at a pose.",
             "Γ_dep q̇_dep = −Γ_ind q̇_ind",
             inputs(model_, {&d_.q_ind, &d_.q_dep, &d_.q_ind_d}));
    bind_forward_rates(k);
    add_outputs(model_, k, d_.q_dep_d, {d_.q_dep_d.begin(), d_.q_dep_d.end()});
    d_.kernels.push_back(k);
  }

  void inverse_acceleration() {
    Kernel k = make_kernel(KernelId::inverse_acceleration,
             "The actuated accelerations that produce given task accelerations at a pose and rate.",
             "Γ_ind q̈_ind = −Γ_dep q̈_dep − γ",
             join(task_pose(), inputs(model_, {&d_.q_dep_d, &d_.q_dep_dd})));
    bind_inverse_rates(k);
    add_outputs(model_, k, d_.q_ind_dd, inverse_accelerations(k));
    d_.kernels.push_back(k);
  }

  void forward_acceleration() {
    Kernel k = make_kernel(KernelId::forward_acceleration,
             "The task accelerations that given actuated rates and accelerations produce at a pose.",
             "Γ_dep q̈_dep = −Γ_ind q̈_ind − γ",
             inputs(model_, {&d_.q_ind, &d_.q_dep, &d_.q_ind_d, &d_.q_ind_dd}));
    bind_forward_rates(k);
    add_outputs(model_, k, d_.q_dep_dd, forward_accelerations(k));
    d_.kernels.push_back(k);
  }

  void dynamics();
  void rod_tension();
  std::vector<ex> add_forces(Kernel& k, const std::vector<ex>& E, const matrix& g_ind, const matrix& g_dep,
                             bool with_multipliers, bool split = false);
  std::vector<ex> task_forces() const;
  std::vector<ex> bind_task_dynamics(Kernel& k);

  static std::vector<Variable> join(std::vector<Variable> a, const std::vector<Variable>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  }

  Derivation& d_;
  const Model& model_;
  bool explicit_ik_ = false, square_ = false;
  GiNaC::exmap ik_;
};

/// The inverse dynamics by partition (docs/architecture.md, "The mathematics"): the dependent rows of
/// E = M q̈ + h + ∂U/∂q = Γ_qᵀ λ + S Q give Γ_depᵀ λ = E_dep, the actuated rows
/// Q = E_ind − Γ_indᵀ λ. `E`, Γ_ind and Γ_dep as the kernel sees them (IK substituted or not).
/// Returns λ (the total over the groups when split).
std::vector<ex> KernelBuilder::add_forces(Kernel& k, const std::vector<ex>& E, const matrix& g_ind,
                                          const matrix& g_dep, bool with_multipliers, bool split) {
  const size_t n = d_.q_ind.size(), m = d_.q_dep.size();
  auto partition = [&](const std::vector<ex>& forces, const std::string& suffix, std::vector<ex>& Q,
                       std::vector<symbol>& lambda) {
    const std::vector<ex> E_ind(forces.begin(), forces.begin() + static_cast<long>(n));
    const std::vector<ex> E_dep(forces.begin() + static_cast<long>(n), forces.end());
    for (size_t i = 0; i < m; ++i) lambda.push_back(symbol("lambda" + std::to_string(i + 1) + suffix));
    bind_all(k, lambda, solve_small(k, transposed(g_dep), E_dep, "dep" + suffix));
    Q = subtract(E_ind, multiply_transposed(g_ind, {lambda.begin(), lambda.end()}));
  };
  const std::vector<std::string> groups = model_.groups();
  std::vector<ex> Q;
  std::vector<ex> lambda_total;
  std::vector<Variable> shares;
  if (split && !groups.empty()) {
    // Q and λ are linear in E: the groups' shares, which sum to the total
    Q.assign(n, 0);
    lambda_total.assign(m, 0);
    for (size_t g = 0; g < groups.size(); ++g) {
      std::vector<ex> Q_g;
      std::vector<symbol> lambda_g;
      partition(d_.group_forces[g], "_" + groups[g], Q_g, lambda_g);
      for (size_t i = 0; i < n; ++i) {
        Q[i] += Q_g[i];
        shares.push_back({"Q" + std::to_string(i + 1) + "_" + groups[g], Q_g[i], ""});
      }
      for (size_t i = 0; i < m; ++i) lambda_total[i] += lambda_g[i];
    }
  } else {
    std::vector<symbol> lambda;
    partition(E, "", Q, lambda);
    lambda_total.assign(lambda.begin(), lambda.end());
  }
  for (size_t i = 0; i < n; ++i) k.outputs.push_back({"Q" + std::to_string(i + 1), Q[i], ""});
  k.outputs.insert(k.outputs.end(), shares.begin(), shares.end());
  if (with_multipliers)
    for (size_t i = 0; i < m; ++i) k.outputs.push_back({"lambda" + std::to_string(i + 1), lambda_total[i], ""});
  return lambda_total;
}

/// The task-space inverse dynamics into k: the actuated rates and accelerations from the task
/// motion (inverse velocity and acceleration maps), then Q and λ as outputs; returns λ.
std::vector<ex> KernelBuilder::bind_task_dynamics(Kernel& k) {
  bind_inverse_rates(k);
  bind_all(k, d_.q_ind_dd, inverse_accelerations(k));
  return add_forces(k, task_forces(), gamma_ind(), gamma_dep(), true);
}

/// The generalized forces E with the IK substituted (for kernels on a task state).
std::vector<ex> KernelBuilder::task_forces() const { return substituted(d_.generalized_forces, ik_); }

void KernelBuilder::dynamics() {
  const std::string partition = "Γ_depᵀ λ = (M q̈ + h + ∂U/∂q)_dep, Q = (M q̈ + h + ∂U/∂q)_ind − Γ_indᵀ λ";
  {
    Kernel k = make_kernel(KernelId::inverse_dynamics,
             "The actuator forces Q and the multipliers λ along a consistent motion (full state).",
             partition,
             inputs(model_, {&d_.q_ind, &d_.q_dep, &d_.q_ind_d, &d_.q_dep_d, &d_.q_ind_dd, &d_.q_dep_dd}));
    add_forces(k, d_.generalized_forces, d_.gamma_ind, d_.gamma_dep, true);
    d_.kernels.push_back(k);
  }
  if (explicit_ik_ && square_) {
    Kernel k = make_kernel(KernelId::inverse_dynamics_task,
             "The actuator forces Q and the multipliers λ for a task motion, fused with the inverse "
             "kinematics, velocity and acceleration maps.",
             partition + " with q, q̇, q̈ from the task motion",
             inputs(model_, {&d_.q_dep, &d_.q_dep_d, &d_.q_dep_dd}));
    bind_task_dynamics(k);
    d_.kernels.push_back(k);
  }
  {
    Kernel k = make_kernel(KernelId::inverse_dynamics_joint, "",
             partition + " with q_dep, q̇_dep, q̈_dep from the joint motion",
             inputs(model_, {&d_.q_ind, &d_.q_ind_d, &d_.q_ind_dd}));
    make_newton(k);
    k.summary = std::string("The actuator forces Q and the multipliers λ for a joint motion, through the direct "
                            "kinematics (") +
                (k.newton->guess_is_exact ? "closed form" : "Newton") + "), velocity and acceleration maps.";
    bind_forward_rates(k);
    bind_all(k, d_.q_dep_dd, forward_accelerations(k));
    add_forces(k, d_.generalized_forces, d_.gamma_ind, d_.gamma_dep, true, true);
    d_.kernels.push_back(k);
  }
  {
    Kernel k = make_kernel(KernelId::static_forces, "The actuator forces that hold the mechanism at rest at a pose.",
             "Q at q̇ = q̈ = 0: the gradient of U along the motion",
             task_pose());
    GiNaC::exmap rest;
    for (const auto* list : {&d_.q_ind_d, &d_.q_dep_d, &d_.q_ind_dd, &d_.q_dep_dd})
      for (const symbol& s : *list) rest[s] = 0;
    const std::vector<ex> E = substituted(explicit_ik_ ? task_forces() : d_.generalized_forces, rest);
    add_forces(k, E, explicit_ik_ ? gamma_ind() : d_.gamma_ind, explicit_ik_ ? gamma_dep() : d_.gamma_dep,
               false);
    d_.kernels.push_back(k);
  }
  {
    Kernel k = make_kernel(KernelId::energy, "The kinetic and potential energy of the mechanism in a state.",
             "T = ½ Σ m v² (+ link terms), U = −Σ m g·p", inputs(model_, {&d_.q_ind, &d_.q_dep, &d_.q_ind_d, &d_.q_dep_d}));
    k.outputs.push_back({"T", d_.kinetic_energy, "J"});
    k.outputs.push_back({"U", d_.potential_energy, "J"});
    d_.kernels.push_back(k);
  }
  {
    Kernel k = make_kernel(KernelId::power, "The mechanical power the actuators deliver along a consistent motion.",
             "P = Qᵀ q̇_ind",
             inputs(model_, {&d_.q_ind, &d_.q_dep, &d_.q_ind_d, &d_.q_dep_d, &d_.q_ind_dd, &d_.q_dep_dd}));
    add_forces(k, d_.generalized_forces, d_.gamma_ind, d_.gamma_dep, false);
    ex P = 0;
    for (size_t i = 0; i < d_.q_ind.size(); ++i) P += k.outputs[i].value * d_.q_ind_d[i];
    k.outputs = {{"P", P, "W"}};
    d_.kernels.push_back(k);
  }
  rod_tension();
}

/// The axial force of every distance constraint (a rod), positive in tension. With
/// Γ = |b − a|² − L², the constraint force on b is 2λ(b − a), so the tension is −2 L λ.
void KernelBuilder::rod_tension() {
  std::vector<size_t> rods;
  for (size_t i = 0; i < model_.constraints.size(); ++i)
    if (model_.constraints[i].kind == Constraint::Kind::distance) rods.push_back(i);
  if (rods.empty() || !(explicit_ik_ && square_)) return;
  Kernel k = make_kernel(KernelId::rod_tension, "The axial force in every rod (distance constraint) along a task motion, positive in tension.",
           "tension_i = −2 L_i λ_i",
           inputs(model_, {&d_.q_dep, &d_.q_dep_d, &d_.q_dep_dd}));
  const std::vector<ex> lambda = bind_task_dynamics(k);
  std::vector<Variable> tensions;
  for (size_t i : rods)
    tensions.push_back({"tension" + std::to_string(i + 1), -2 * model_.constraints[i].length * lambda[d_.constraint_row[i]], "N"});
  k.outputs = tensions;
  d_.kernels.push_back(k);
}

}  // namespace

void build_kernels(Derivation& d) {
  KernelBuilder(d).build();
  for (Kernel& k : d.kernels) {
    const auto cite = d.model->references.kernels.find(k.id);
    if (cite != d.model->references.kernels.end()) k.cite = cite->second;
  }
}

}  // namespace mechgen

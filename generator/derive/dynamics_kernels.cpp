// The dynamics kernels of every model with bodies (docs/architecture.md, "The mathematics"):
// the inverse dynamics by partition, and the forward dynamics by the reduced mass matrix.
#include "derive/kernel_builder.hpp"
#include "derive/linear_algebra.hpp"

namespace mechgen::kernel_building {

using GiNaC::ex;
using GiNaC::matrix;
using GiNaC::symbol;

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
    bind_all(k, lambda, solve_small(k, transposed(g_dep), E_dep, "dep" + suffix, &g_dep));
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
  forward_dynamics_kernels();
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
/// Γ = |b − a|² − L², the constraint force on b is 2λ(b − a), so the tension is −2 L λ. The
/// length L may be any expression: of parameters and definitions, of the dependent coordinates
/// (inputs here), or of the actuated ones (a prismatic leg), which this task-state kernel takes
/// from the inverse kinematics like every other actuated quantity.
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
    tensions.push_back({"tension" + std::to_string(i + 1),
                        -2 * model_.constraints[i].length.subs(ik_) * lambda[d_.constraint_row[i]], "N"});
  k.outputs = tensions;
  d_.kernels.push_back(k);
}

namespace {

std::string index_name(const std::string& prefix, size_t i) { return prefix + std::to_string(i + 1); }

}  // namespace

/// Ĝ_dep, the dependent block of the map Ĝ = [I; Ĝ_dep] from actuated to all rates, column by
/// column: Γ_dep Ĝ_dep,j = −Γ_ind,j (the velocity closure for q̇_ind = e_j), each a linear solve
/// with Γ_dep (never its symbolic inverse), bound to fd_G_<i>_<j>.
matrix KernelBuilder::bind_rate_map(Kernel& k) {
  const size_t n = d_.q_ind.size(), m = d_.q_dep.size();
  matrix G(static_cast<unsigned>(m), static_cast<unsigned>(n));
  for (unsigned j = 0; j < n; ++j) {
    std::vector<ex> rhs;
    for (unsigned i = 0; i < m; ++i) rhs.push_back(-d_.gamma_ind(i, j));
    const std::vector<ex> column = solve_small(k, d_.gamma_dep, rhs, index_name("fd_G", j));
    for (unsigned i = 0; i < m; ++i) {
      const symbol g("fd_G_" + std::to_string(i + 1) + "_" + std::to_string(j + 1));
      k.bindings.push_back({g, column[i], nullptr});
      G(i, j) = g;
    }
  }
  return G;
}

/// M_r = Ĝᵀ M Ĝ with M = ∂E/∂q̈ (exact: E is linear in q̈), over all coordinates in
/// [q_ind; q_dep] order; the upper triangle, mirrored (M_r is symmetric).
matrix KernelBuilder::reduced_mass_matrix(const matrix& G_dep) {
  const size_t n = d_.q_ind.size(), m = d_.q_dep.size(), N = n + m;
  std::vector<symbol> accelerations(d_.q_ind_dd);
  accelerations.insert(accelerations.end(), d_.q_dep_dd.begin(), d_.q_dep_dd.end());
  // Ĝ(a, j): the rate of coordinate a per unit rate of actuated coordinate j
  auto G = [&](size_t a, size_t j) -> ex { return a < n ? ex(a == j ? 1 : 0) : G_dep(a - n, j); };
  std::vector<std::vector<ex>> MG(N, std::vector<ex>(n, 0));  // M Ĝ
  for (size_t a = 0; a < N; ++a)
    for (size_t c = 0; c < N; ++c) {
      const ex M_ac = d_.generalized_forces[a].diff(accelerations[c]);
      if (M_ac.is_zero()) continue;
      for (size_t j = 0; j < n; ++j) MG[a][j] += M_ac * G(c, j);
    }
  matrix M_r(static_cast<unsigned>(n), static_cast<unsigned>(n));
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = i; j < n; ++j) {
      ex entry = 0;
      for (size_t a = 0; a < N; ++a) entry += G(a, i) * MG[a][j];
      M_r(i, j) = M_r(j, i) = entry;
    }
  return M_r;
}

/// The forward dynamics into k (docs/architecture.md, "The mathematics"), at a consistent state
/// whose coordinates and rates k has bound: with Γ_dep ĝ = −γ and E₀ = E(q̈ = [0; ĝ]),
/// premultiplying E = Γ_qᵀ λ + S Q by Ĝᵀ (Γ_q Ĝ = 0, Ĝᵀ S = I) gives M_r q̈_ind = Q − Ĝᵀ E₀;
/// then q̈_dep = Ĝ_dep q̈_ind + ĝ, and λ from the dependent rows Γ_depᵀ λ = E_dep(q̈) as the
/// inverse dynamics has it (add_forces). Outputs q̈_ind, then λ.
void KernelBuilder::bind_forward_dynamics(Kernel& k) {
  const size_t n = d_.q_ind.size(), m = d_.q_dep.size();
  const matrix G = bind_rate_map(k);
  std::vector<symbol> g_hat;
  for (size_t i = 0; i < m; ++i) g_hat.push_back(symbol(index_name("fd_g", i)));
  bind_all(k, g_hat, solve_small(k, d_.gamma_dep, negate(d_.gamma2), "fd_g"));
  const matrix M_r_value = reduced_mass_matrix(G);
  matrix M_r(static_cast<unsigned>(n), static_cast<unsigned>(n));
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = i; j < n; ++j) {
      const symbol entry("fd_M_" + std::to_string(i + 1) + "_" + std::to_string(j + 1));
      k.bindings.push_back({entry, M_r_value(i, j), nullptr});
      M_r(i, j) = M_r(j, i) = entry;
    }
  GiNaC::exmap bias;  // q̈ = [0; ĝ]: the accelerations of the motion without actuated ones
  for (size_t i = 0; i < n; ++i) bias[d_.q_ind_dd[i]] = 0;
  for (size_t i = 0; i < m; ++i) bias[d_.q_dep_dd[i]] = g_hat[i];
  const std::vector<ex> E0 = substituted(d_.generalized_forces, bias);
  std::vector<ex> rhs;
  for (unsigned j = 0; j < n; ++j) {
    ex projected = E0[j];  // (Ĝᵀ E₀)_j
    for (unsigned i = 0; i < m; ++i) projected += G(i, j) * E0[n + i];
    rhs.push_back(forces_[j] - projected);
  }
  bind_all(k, d_.q_ind_dd, solve_symmetric_positive_definite(k, M_r, rhs, "fd_mass"));
  std::vector<ex> dependent;
  for (unsigned i = 0; i < m; ++i) {
    ex value = g_hat[i];
    for (unsigned j = 0; j < n; ++j) value += G(i, j) * d_.q_ind_dd[j];
    dependent.push_back(value);
  }
  bind_all(k, d_.q_dep_dd, dependent);
  const std::vector<ex> E_dep(d_.generalized_forces.begin() + static_cast<long>(n), d_.generalized_forces.end());
  const std::vector<ex> lambda = solve_small(k, transposed(d_.gamma_dep), E_dep, "fd_lambda", &d_.gamma_dep);
  add_outputs(model_, k, d_.q_ind_dd, {d_.q_ind_dd.begin(), d_.q_ind_dd.end()});
  for (size_t i = 0; i < m; ++i) k.outputs.push_back({index_name("lambda", i), lambda[i], ""});
}

void KernelBuilder::forward_dynamics_kernels() {
  const std::string rate_map = "Ĝ = [I; Ĝ_dep], Γ_dep Ĝ_dep = −Γ_ind";
  const std::string reduced = "M_r = Ĝᵀ M Ĝ, M = ∂E/∂q̈";
  const std::string forward = "M_r q̈_ind = Q − Ĝᵀ E(q̈ = [0; ĝ]), Γ_dep ĝ = −γ; q̈_dep = Ĝ_dep q̈_ind + ĝ; "
                              "Γ_depᵀ λ = E_dep(q̈)";
  {
    Kernel k = make_kernel(KernelId::mass_matrix,
                           "The reduced mass matrix of the actuated coordinates at a pose (symmetric, row-major).",
                           reduced + ", " + rate_map, inputs(model_, {&d_.q_ind, &d_.q_dep}));
    matrix_outputs(k, "M", reduced_mass_matrix(bind_rate_map(k)), 1);
    d_.kernels.push_back(k);
  }
  {
    Kernel k = make_kernel(KernelId::forward_dynamics,
                           "The actuated accelerations and the multipliers λ that actuator forces Q produce in a "
                           "consistent state (full state).",
                           forward + ", " + reduced,
                           inputs(model_, {&d_.q_ind, &d_.q_dep, &d_.q_ind_d, &d_.q_dep_d, &forces_}));
    bind_forward_dynamics(k);
    d_.kernels.push_back(k);
  }
  {
    Kernel k = make_kernel(KernelId::forward_dynamics_joint, "",
                           forward + " with q_dep, q̇_dep from the joint state",
                           inputs(model_, {&d_.q_ind, &d_.q_ind_d, &forces_}));
    make_newton(k);
    k.summary = std::string("The actuated accelerations and the multipliers λ that actuator forces Q produce in a "
                            "joint state, through the direct kinematics (") +
                (k.newton->guess_is_exact ? "closed form" : "Newton") + ") and velocity map.";
    bind_forward_rates(k);
    bind_forward_dynamics(k);
    d_.kernels.push_back(k);
  }
}

}  // namespace mechgen::kernel_building

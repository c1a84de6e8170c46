// The generic numeric path the emitted kernels are compared with: what a user without mechgen
// writes around a numeric library (here Eigen, fixed sizes, no heap) from nothing but the
// mechanism's geometry coded as functions — the closure Γ(q) and the positions of point masses
// p_k(q). Everything else is numeric:
//   * Γ_q and every point Jacobian J_k = ∂p_k/∂q by central differences;
//   * the convective terms γ = q̇ᵀ (∂²Γ/∂q²) q̇ and J̇_k q̇ as second differences of Γ(q + s q̇)
//     and p_k(q + s q̇) in s;
//   * kinematics by Newton's method on Γ with a finite-difference Jacobian and Eigen's LU, rates
//     and accelerations by LU solves of Γ_u u̇ = −Γ_k k̇ and Γ_u ü = −Γ_k k̈ − γ;
//   * dynamics by assembling M = Σ m_k J_kᵀ J_k, h = Ṁ q̇ − ∂T/∂q = Σ m_k J_kᵀ J̇_k q̇ (exact for
//     point masses) and ∂U/∂q = −Σ m_k J_kᵀ g, then the partitioned system of docs/architecture.md:
//     Γ_depᵀ λ = (M q̈ + h + ∂U/∂q)_dep by LU, Q = (M q̈ + h + ∂U/∂q)_ind − Γ_indᵀ λ;
//   * forward dynamics on the same M, h, ∂U/∂q: the rate map Ĝ = [I; −Γ_dep⁻¹ Γ_ind] and
//     ĝ = [0; −Γ_dep⁻¹ γ] from one LU of Γ_dep, the reduced system (Ĝᵀ M Ĝ) q̈_ind =
//     Q − Ĝᵀ (M ĝ + h + ∂U/∂q) by Cholesky, then λ by the partition.
// It shares nothing with the generator (no symbolic step, no generated code). A rigid body enters
// as a dynamically equivalent cloud of point masses (same mass, centre and inertia tensor).
//
// A Model provides:
//   static constexpr int actuated_count, dependent_count, point_count;   (constraints = dependent_count)
//   void closure(const Coordinates& q, Residual& gamma) const;           q = [q_ind; q_dep]
//   void points(const Coordinates& q, Points& p) const;                   3 × point_count [m]
//   Eigen::Matrix<double, point_count, 1> masses() const;                 [kg]
//   Eigen::Vector3d gravity() const;                                      [m/s²]
#pragma once

#include <Eigen/Dense>

#include <array>
#include <cmath>
#include <limits>

namespace generic_numeric {

/// Steps and stopping rule of the numeric path.
struct Settings {
  double jacobian_step = 1e-6;    ///< [coordinate unit] central differences of Γ and of the points
  double convective_step = 1e-4;  ///< [s] second differences along q̇
  int max_iterations = 20;        ///< Newton's iteration cap
  double tolerance = 1e-10;       ///< [coordinate unit] Newton stops when max |step| ≤ tolerance
};

template <class Model>
class Mechanism {
 public:
  static constexpr int na = Model::actuated_count;
  static constexpr int nd = Model::dependent_count;
  static constexpr int n = na + nd;
  static constexpr int np = Model::point_count;

  using Coordinates = Eigen::Matrix<double, n, 1>;
  using Actuated = Eigen::Matrix<double, na, 1>;
  using Residual = Eigen::Matrix<double, nd, 1>;
  using Square = Eigen::Matrix<double, nd, nd>;
  using ClosureJacobian = Eigen::Matrix<double, nd, n>;
  using Points = Eigen::Matrix<double, 3, np>;
  using PointJacobian = Eigen::Matrix<double, 3 * np, n>;  ///< the J_k stacked
  using MassMatrix = Eigen::Matrix<double, n, n>;
  /// The coordinates a solve determines (as many as there are constraints), by index in q.
  using Unknowns = std::array<int, nd>;
  /// Per-point weights (1: the point counts), to split the generalized force between groups of bodies.
  using Weights = Eigen::Matrix<double, np, 1>;

  explicit Mechanism(const Model& model, const Settings& settings = {}) : model_(model), settings_(settings) {}

  const Model& model() const { return model_; }
  const Settings& settings() const { return settings_; }

  /// Γ(q) [model units].
  Residual closure(const Coordinates& q) const {
    Residual gamma;
    model_.closure(q, gamma);
    return gamma;
  }

  /// Γ_q by central differences.
  ClosureJacobian closure_jacobian(const Coordinates& q) const {
    ClosureJacobian J;
    Coordinates u = q;
    const double h = settings_.jacobian_step;
    for (int j = 0; j < n; ++j) {
      u[j] = q[j] + h;
      const Residual plus = closure(u);
      u[j] = q[j] - h;
      J.col(j) = (plus - closure(u)) / (2 * h);
      u[j] = q[j];
    }
    return J;
  }

  /// The columns of Γ_q belonging to `unknowns`, by central differences.
  Square closure_columns(const Coordinates& q, const Unknowns& unknowns) const {
    Square J;
    Coordinates u = q;
    const double h = settings_.jacobian_step;
    for (int c = 0; c < nd; ++c) {
      const int j = unknowns[c];
      u[j] = q[j] + h;
      const Residual plus = closure(u);
      u[j] = q[j] - h;
      J.col(c) = (plus - closure(u)) / (2 * h);
      u[j] = q[j];
    }
    return J;
  }

  /// γ = d²/ds² Γ(q + s q̇) at s = 0, by a central second difference.
  Residual convective(const Coordinates& q, const Coordinates& qd) const {
    const double s = settings_.convective_step;
    return (closure(q + s * qd) - 2 * closure(q) + closure(q - s * qd)) / (s * s);
  }

  /// Newton's method on Γ(q) = 0 for the `unknowns` of q (the others fixed), from the values q
  /// holds; false if it does not converge within the cap. `iterations` gets the steps taken.
  /// It stops on the emitted kernels' rule (runtime/mechgen/newton.hpp, restated here): a step
  /// within the tolerance, or a contracting step after which the quadratic-convergence estimate
  /// of the next, 10 d_k³/d_{k−1}², is below the rounding of the unknowns.
  bool solve(Coordinates& q, const Unknowns& unknowns, int* iterations = nullptr) const {
    double previous = 0;
    for (int it = 1; it <= settings_.max_iterations; ++it) {
      const Eigen::PartialPivLU<Square> lu(closure_columns(q, unknowns));
      const Residual step = lu.solve(closure(q));
      double largest = 0;
      for (int c = 0; c < nd; ++c) {
        q[unknowns[c]] -= step[c];
        largest = std::fmax(largest, std::fabs(step[c]));
      }
      if (!std::isfinite(largest)) return false;
      bool converged = largest <= settings_.tolerance;
      if (!converged && it > 1 && largest <= 0.5 * previous) {
        double scale = 0;
        for (int c = 0; c < nd; ++c) scale = std::fmax(scale, std::fabs(q[unknowns[c]]));
        const double rounding = std::fmin(settings_.tolerance, std::numeric_limits<double>::epsilon() * scale);
        converged = 10 * largest * largest * largest <= rounding * previous * previous;
      }
      if (converged) {
        if (iterations) *iterations = it;
        return true;
      }
      previous = largest;
    }
    return false;
  }

  /// Fills the `unknowns` of q̇ from the others: Γ_u q̇_u = −Γ_k q̇_k (Γ_q given at the pose).
  bool complete_rates(const ClosureJacobian& Gq, const Unknowns& unknowns, Coordinates& qd) const {
    Square A;
    Coordinates known = qd;
    for (int c = 0; c < nd; ++c) A.col(c) = Gq.col(unknowns[c]), known[unknowns[c]] = 0;
    const Residual u = Eigen::PartialPivLU<Square>(A).solve(-(Gq * known));
    for (int c = 0; c < nd; ++c) qd[unknowns[c]] = u[c];
    return u.allFinite();
  }

  /// Fills the `unknowns` of q̈ from the others: Γ_u q̈_u = −Γ_k q̈_k − γ(q, q̇).
  bool complete_accelerations(const Coordinates& q, const ClosureJacobian& Gq, const Unknowns& unknowns,
                              const Coordinates& qd, Coordinates& qdd) const {
    Square A;
    Coordinates known = qdd;
    for (int c = 0; c < nd; ++c) A.col(c) = Gq.col(unknowns[c]), known[unknowns[c]] = 0;
    const Residual u = Eigen::PartialPivLU<Square>(A).solve(-(Gq * known) - convective(q, qd));
    for (int c = 0; c < nd; ++c) qdd[unknowns[c]] = u[c];
    return u.allFinite();
  }

  /// Positions of the point masses [m].
  Points points(const Coordinates& q) const {
    Points p;
    model_.points(q, p);
    return p;
  }

  /// ∂p_k/∂q of every point mass, stacked (3 rows per point), by central differences.
  PointJacobian point_jacobian(const Coordinates& q) const {
    PointJacobian J;
    Coordinates u = q;
    const double h = settings_.jacobian_step;
    for (int j = 0; j < n; ++j) {
      u[j] = q[j] + h;
      const Points plus = points(u);
      u[j] = q[j] - h;
      const Points derivative = (plus - points(u)) / (2 * h);
      u[j] = q[j];
      J.col(j) = Eigen::Map<const Eigen::Matrix<double, 3 * np, 1>>(derivative.data());
    }
    return J;
  }

  /// M = Σ m_k J_kᵀ J_k [kg].
  MassMatrix mass_matrix(const PointJacobian& J, const Weights& weights = Weights::Ones()) const {
    const Eigen::Matrix<double, 3 * np, 1> m3 = masses3(weights);
    return J.transpose() * m3.asDiagonal() * J;
  }

  /// h = Σ m_k J_kᵀ (J̇_k q̇), J̇_k q̇ = d²/ds² p_k(q + s q̇) by a central second difference.
  Coordinates bias(const Coordinates& q, const Coordinates& qd, const PointJacobian& J,
                   const Weights& weights = Weights::Ones()) const {
    const double s = settings_.convective_step;
    const Points a = (points(q + s * qd) - 2 * points(q) + points(q - s * qd)) / (s * s);
    const Eigen::Matrix<double, 3 * np, 1> m3 = masses3(weights);
    return J.transpose() * m3.cwiseProduct(Eigen::Map<const Eigen::Matrix<double, 3 * np, 1>>(a.data()));
  }

  /// ∂U/∂q = −Σ m_k J_kᵀ g [N or N m].
  Coordinates gravity_gradient(const PointJacobian& J, const Weights& weights = Weights::Ones()) const {
    Eigen::Matrix<double, 3 * np, 1> w;
    const Eigen::Matrix<double, np, 1> m = model_.masses().cwiseProduct(weights);
    const Eigen::Vector3d g = model_.gravity();
    for (int k = 0; k < np; ++k) w.template segment<3>(3 * k) = -m[k] * g;
    return J.transpose() * w;
  }

  /// Partitioned inverse dynamics from the generalized force f = M q̈ + h + ∂U/∂q:
  /// Γ_depᵀ λ = f_dep, Q = f_ind − Γ_indᵀ λ. False if Γ_dep is singular.
  bool partition(const ClosureJacobian& Gq, const Coordinates& f, Actuated& Q, Residual& lambda) const {
    const Square Gdep_t = Gq.template rightCols<nd>().transpose();
    lambda = Eigen::PartialPivLU<Square>(Gdep_t).solve(f.template tail<nd>());
    Q = f.template head<na>() - Gq.template leftCols<na>().transpose() * lambda;
    return lambda.allFinite() && Q.allFinite();
  }

  /// f = M q̈ + h + ∂U/∂q [N or N m] of the point masses, each scaled by `weights`.
  Coordinates generalized_force(const Coordinates& q, const Coordinates& qd, const Coordinates& qdd,
                                const PointJacobian& J, const Weights& weights) const {
    return mass_matrix(J, weights) * qdd + bias(q, qd, J, weights) + gravity_gradient(J, weights);
  }

  /// Q and λ along a consistent motion (q, q̇, q̈), Γ_q given at q.
  bool inverse_dynamics(const Coordinates& q, const Coordinates& qd, const Coordinates& qdd,
                        const ClosureJacobian& Gq, Actuated& Q, Residual& lambda) const {
    return partition(Gq, generalized_force(q, qd, qdd, point_jacobian(q), Weights::Ones()), Q, lambda);
  }

  /// Ĝ = [I; −Γ_dep⁻¹ Γ_ind], the map from actuated rates to all rates, and ĝ = [0; −Γ_dep⁻¹ γ]
  /// (γ only when `qd` is given), by one LU of Γ_dep.
  bool rate_map(const Coordinates& q, const Coordinates* qd, const ClosureJacobian& Gq,
                Eigen::Matrix<double, n, na>& G, Coordinates& g_hat) const {
    const Eigen::PartialPivLU<Square> lu(Gq.template rightCols<nd>());
    G.template topRows<na>().setIdentity();
    G.template bottomRows<nd>() = -lu.solve(Gq.template leftCols<na>());
    g_hat.setZero();
    if (qd) g_hat.template tail<nd>() = -lu.solve(convective(q, *qd));
    return G.allFinite() && g_hat.allFinite();
  }

  /// The reduced mass matrix Ĝᵀ M Ĝ of the actuated coordinates at q.
  bool reduced_mass_matrix(const Coordinates& q, const ClosureJacobian& Gq, Eigen::Matrix<double, na, na>& M_r) const {
    Eigen::Matrix<double, n, na> G;
    Coordinates g_hat;
    if (!rate_map(q, nullptr, Gq, G, g_hat)) return false;
    M_r = G.transpose() * mass_matrix(point_jacobian(q)) * G;
    return true;
  }

  /// q̈_ind and λ that the actuator forces Q produce in a consistent state (q, q̇), Γ_q given at q.
  bool forward_dynamics(const Coordinates& q, const Coordinates& qd, const ClosureJacobian& Gq, const Actuated& Q,
                        Actuated& qdd_ind, Residual& lambda) const {
    Eigen::Matrix<double, n, na> G;
    Coordinates g_hat;
    if (!rate_map(q, &qd, Gq, G, g_hat)) return false;
    const PointJacobian J = point_jacobian(q);
    const MassMatrix M = mass_matrix(J);
    const Coordinates forces_without_actuation = bias(q, qd, J) + gravity_gradient(J);
    const Eigen::LLT<Eigen::Matrix<double, na, na>> cholesky(G.transpose() * M * G);
    if (cholesky.info() != Eigen::Success) return false;
    qdd_ind = cholesky.solve(Q - G.transpose() * (M * g_hat + forces_without_actuation));
    const Coordinates qdd = G * qdd_ind + g_hat;
    Actuated Q_again;
    return partition(Gq, M * qdd + forces_without_actuation, Q_again, lambda) && qdd_ind.allFinite();
  }

  /// Q and λ at rest at q (q̇ = q̈ = 0): only ∂U/∂q.
  bool static_forces(const Coordinates& q, const ClosureJacobian& Gq, Actuated& Q, Residual& lambda) const {
    return partition(Gq, gravity_gradient(point_jacobian(q)), Q, lambda);
  }

  /// T = ½ q̇ᵀ M q̇ [J].
  double kinetic_energy(const Coordinates& q, const Coordinates& qd) const {
    return 0.5 * qd.dot(mass_matrix(point_jacobian(q), Weights::Ones()) * qd);
  }

  /// U = −Σ m_k g·p_k [J].
  double potential_energy(const Coordinates& q) const {
    const Points p = points(q);
    const Eigen::Matrix<double, np, 1> m = model_.masses();
    return -(model_.gravity().transpose() * p * m)(0, 0);
  }

 private:
  Eigen::Matrix<double, 3 * np, 1> masses3(const Weights& weights) const {
    const Eigen::Matrix<double, np, 1> m = model_.masses().cwiseProduct(weights);
    Eigen::Matrix<double, 3 * np, 1> m3;
    for (int k = 0; k < np; ++k) m3.template segment<3>(3 * k).setConstant(m[k]);
    return m3;
  }

  Model model_;
  Settings settings_;
};

}  // namespace generic_numeric

// The prismatic delta's emitted forward dynamics and reduced mass matrix (check_ tier): inverse of
// the emitted inverse dynamics, ∂Q/∂q̈ of it, and against the independent reference's inverse
// dynamics (eqs. 13–14) solved for q̈ numerically; at an exact singularity a status (exam_ tier).
#include <prismatic_delta/prismatic_delta.hpp>

#include "../support/delta_antiparallel_rods.hpp"
#include "../support/forward_dynamics_checks.hpp"
#include "prismatic_delta_reference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

namespace delta = mechgen::prismatic_delta;
namespace ref = reference::prismatic_delta;
namespace fdc = forward_dynamics_checks;
using mechgen::Status;
using Vec3 = Eigen::Vector3d;

/// The emitted kernels the shared checks call, at the default parameters.
struct Delta {
  static constexpr int n = 3, m = 3, joint_out = 6;
  static const delta::Params<double>& p() {
    static const delta::Params<double> defaults;
    return defaults;
  }
  static Status inverse_dynamics(const std::array<double, 18>& in, std::array<double, 6>& out) {
    return delta::inverse_dynamics(p(), in, out);
  }
  static Status inverse_dynamics_joint(const std::array<double, 9>& in, std::array<double, 6>& out) {
    return delta::inverse_dynamics_joint(p(), in, out);
  }
  static Status forward_dynamics(const std::array<double, 15>& in, std::array<double, 6>& out) {
    return delta::forward_dynamics(p(), in, out);
  }
  static Status forward_dynamics_joint(const std::array<double, 9>& in, std::array<double, 6>& out) {
    return delta::forward_dynamics_joint(p(), in, out);
  }
  static Status mass_matrix(const std::array<double, 6>& in, std::array<double, 9>& out) {
    return delta::mass_matrix(p(), in, out);
  }
  static Status forward_acceleration(const std::array<double, 12>& in, std::array<double, 3>& out) {
    return delta::forward_acceleration(p(), in, out);
  }
};

/// Seeded consistent states in the Kossel's print volume with brisk motions, by the reference.
std::vector<ref::State> states(const ref::Params& p, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1, 1), height(0.03, 0.13);
  std::vector<ref::State> result;
  while (static_cast<int>(result.size()) < count) {
    const double r = 0.085 * std::sqrt(0.5 * (unit(rng) + 1)), phi = M_PI * unit(rng);
    const Vec3 x(r * std::cos(phi), r * std::sin(phi), height(rng));
    ref::State s;
    if (ref::state_from_task(p, x, 0.5 * Vec3(unit(rng), unit(rng), unit(rng)),
                             10 * Vec3(unit(rng), unit(rng), unit(rng)), s))
      result.push_back(s);
  }
  return result;
}

fdc::FullState<Delta> full(const ref::State& s) {
  fdc::FullState<Delta> f;
  for (int i = 0; i < 3; ++i) {
    f.q[i] = s.q[i], f.q[3 + i] = s.x[i];
    f.q_d[i] = s.qd[i], f.q_d[3 + i] = s.xd[i];
    f.q_dd[i] = s.qdd[i], f.q_dd[3 + i] = s.xdd[i];
  }
  return f;
}

/// The reference's forward dynamics: its inverse dynamics (eqs. 13–14 on the state that the
/// trilateration and eqs. 4–5 complete) is affine in q̈, Q = A q̈ + b; A column by column and b
/// from four evaluations, q̈ = A⁻¹ (Q − b) by LU, and λ at that q̈.
bool reference_forward_dynamics(const ref::Params& p, const Vec3& q, const Vec3& qd, const Vec3& Q, Vec3& qdd,
                                Vec3& lambda) {
  auto forces = [&](const Vec3& acceleration, ref::Forces& f) {
    ref::State s;
    if (!ref::state_from_joints(p, q, qd, acceleration, s)) return false;
    f = ref::inverse_dynamics_eq14(p, s);
    return true;
  };
  ref::Forces at_zero, at_unit, solved;
  if (!forces(Vec3::Zero(), at_zero)) return false;
  Eigen::Matrix3d A;
  for (int j = 0; j < 3; ++j) {
    if (!forces(Vec3::Unit(j), at_unit)) return false;
    A.col(j) = at_unit.Q - at_zero.Q;
  }
  qdd = A.partialPivLu().solve(Q - at_zero.Q);
  if (!forces(qdd, solved)) return false;
  lambda = solved.lambda;
  return true;
}

double relative(const Vec3& got, const Vec3& want) { return (got - want).cwiseAbs().maxCoeff() / want.cwiseAbs().maxCoeff(); }

TEST(PrismaticDeltaForwardDynamics, InvertsTheInverseDynamicsAndItsMassMatrixIsDQdQdd) {
  fdc::Checker<Delta> checker;
  std::mt19937 rng(11);
  for (const ref::State& s : states(ref::Params{}, 1000, 21)) checker.run(full(s), rng);
  const fdc::Worst& w = checker.worst();
  EXPECT_EQ(w.not_ok, 0);
  EXPECT_LE(w.forward_of_inverse, 1e-10);
  EXPECT_LE(w.forward_of_inverse_lambda, 1e-10);
  EXPECT_LE(w.inverse_of_forward, 1e-10);
  EXPECT_LE(w.inverse_of_forward_lambda, 1e-10);
  EXPECT_LE(w.joint_forward_of_inverse, 1e-10);
  EXPECT_LE(w.joint_forward_of_inverse_lambda, 1e-10);
  EXPECT_LE(w.joint_inverse_of_forward, 1e-10);
  EXPECT_LE(w.mass_vs_differences, 1e-10);
  EXPECT_LE(w.asymmetry, 1e-14);
  EXPECT_FALSE(w.cholesky_failed);
  EXPECT_GT(w.smallest_eigenvalue_ratio, 0);
  std::printf("FD(ID) %.1e (λ %.1e), ID(FD) %.1e (λ %.1e), joint %.1e (λ %.1e) / %.1e, M_r vs ∂Q/∂q̈ %.1e, "
              "smallest eigenvalue / largest %.3f\n",
              w.forward_of_inverse, w.forward_of_inverse_lambda, w.inverse_of_forward, w.inverse_of_forward_lambda,
              w.joint_forward_of_inverse, w.joint_forward_of_inverse_lambda, w.joint_inverse_of_forward,
              w.mass_vs_differences, w.smallest_eigenvalue_ratio);
}

TEST(PrismaticDeltaForwardDynamics, AgreesWithTheReferenceSolvedForAccelerations) {
  const ref::Params r;
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> force(-20, 20);  // N, about the carts' weight and more
  double worst = 0, worst_lambda = 0;
  for (const ref::State& s : states(r, 1000, 22)) {
    const Vec3 Q(force(rng), force(rng), force(rng));
    Vec3 qdd, lambda;
    ASSERT_TRUE(reference_forward_dynamics(r, s.q, s.qd, Q, qdd, lambda));
    std::array<double, 6> joint{}, full_state{};
    ASSERT_EQ(delta::forward_dynamics_joint(Delta::p(), {s.q[0], s.q[1], s.q[2], s.qd[0], s.qd[1], s.qd[2], Q[0], Q[1], Q[2]},
                                            joint),
              Status::ok);
    ASSERT_EQ(delta::forward_dynamics(Delta::p(), {s.q[0], s.q[1], s.q[2], s.x[0], s.x[1], s.x[2], s.qd[0], s.qd[1],
                                                   s.qd[2], s.xd[0], s.xd[1], s.xd[2], Q[0], Q[1], Q[2]},
                                      full_state),
              Status::ok);
    for (const auto* out : {&joint, &full_state}) {
      worst = std::max(worst, relative(Vec3((*out)[0], (*out)[1], (*out)[2]), qdd));
      worst_lambda = std::max(worst_lambda, relative(Vec3((*out)[3], (*out)[4], (*out)[5]), lambda));
    }
  }
  EXPECT_LE(worst, 1e-9);
  EXPECT_LE(worst_lambda, 1e-9);
  std::printf("vs the reference: q̈ %.1e, λ %.1e (norm-wise relative, 1000 states)\n", worst, worst_lambda);
}

// Issue 12: at an exactly singular pose whose determinant rounds to a few units of rounding
// instead of 0 (rods 1 and 2 antiparallel, support/delta_antiparallel_rods.hpp), every kernel
// that solves with Γ_dep or Γ_depᵀ returns `singular`: Hadamard's ratio |det J_x| / ∏ ‖row‖ is
// far below √ε.
TEST(PrismaticDeltaForwardDynamics, ForceKernelsReturnSingularWhereTwoRodsAreAntiparallel) {
  const ref::Params rp;
  const std::array<double, 6> s = delta_singular::antiparallel_rods(rp);
  const Vec3 q(s[0], s[1], s[2]), x(s[3], s[4], s[5]);
  // assembled, and singular by the reference: d_1 + d_2 = 0 up to rounding
  EXPECT_LE(ref::closure(rp, q, x).cwiseAbs().maxCoeff(), 1e-16);
  EXPECT_LE((ref::leg_vector(rp, q, x, 0) + ref::leg_vector(rp, q, x, 1)).norm(), 1e-16);
  std::array<double, 3> measures{};
  ASSERT_EQ(delta::singularity(Delta::p(), s, measures), Status::ok);
  EXPECT_LE(measures[2], 1e-14) << "conditioning_J_x";
  std::array<double, 18> full{s[0], s[1], s[2], s[3], s[4], s[5]};
  full[17] = 1;  // an upward platform acceleration (inconsistent with q̈ = 0, which the kernel does not need)
  std::array<double, 6> out{7, 7, 7, 7, 7, 7};
  EXPECT_EQ(delta::inverse_dynamics(Delta::p(), full, out), Status::singular) << "Q1 = " << out[0];
  std::array<double, 15> with_forces{s[0], s[1], s[2], s[3], s[4], s[5]};
  with_forces[12] = 1;
  EXPECT_EQ(delta::forward_dynamics(Delta::p(), with_forces, out), Status::singular);
  std::array<double, 9> M{};
  EXPECT_EQ(delta::mass_matrix(Delta::p(), s, M), Status::singular);
  std::array<double, 9> rates{s[0], s[1], s[2], s[3], s[4], s[5], 0.1, 0, 0};
  std::array<double, 3> xd{};
  EXPECT_EQ(delta::forward_velocity(Delta::p(), rates, xd), Status::singular);
  for (double v : out) EXPECT_EQ(v, 7) << "outputs are written only on ok";
}

TEST(PrismaticDeltaForwardDynamics, AnExactSingularityGivesAStatus) {
  // Rods as long as the horizontal distance from cart to platform joint, (s_B − s_P)/√3: with the
  // platform centred at the carts' height every rod is horizontal, Γ_dep (rows d_i) loses its z
  // column and is singular exactly.
  delta::Params<double> p;
  p.l = (p.s_B - p.s_P) / std::sqrt(3.0);
  const double z = 0.1;
  std::array<double, 9> M{7, 7, 7, 7, 7, 7, 7, 7, 7};
  EXPECT_EQ(delta::mass_matrix(p, {z, z, z, 0, 0, z}, M), Status::singular);
  std::array<double, 6> out{7, 7, 7, 7, 7, 7};
  EXPECT_EQ(delta::forward_dynamics(p, {z, z, z, 0, 0, z, 0.1, -0.2, 0.3, 0, 0, 0, 1, 2, 3}, out), Status::singular);
  // the direct kinematics assembles there (the spheres touch), then the rate map is singular
  EXPECT_EQ(delta::forward_dynamics_joint(p, {z, z, z, 0.1, -0.2, 0.3, 1, 2, 3}, out), Status::singular);
  for (double v : M) EXPECT_EQ(v, 7) << "outputs are written only on ok";
  for (double v : out) EXPECT_EQ(v, 7) << "outputs are written only on ok";
  // Without mass the reduced mass matrix vanishes: no acceleration follows from the forces.
  delta::Params<double> massless;
  massless.m_cart = massless.m_link = massless.m_plat = 0;
  const ref::State s = states(ref::Params{}, 1, 23).front();
  EXPECT_EQ(delta::forward_dynamics_joint(massless, {s.q[0], s.q[1], s.q[2], s.qd[0], s.qd[1], s.qd[2], 1, 2, 3}, out),
            Status::singular);
  EXPECT_EQ(delta::forward_dynamics_joint(Delta::p(), {s.q[0], s.q[1], s.q[2], s.qd[0], s.qd[1], s.qd[2], 1, 2, 3}, out),
            Status::ok);
}

}  // namespace

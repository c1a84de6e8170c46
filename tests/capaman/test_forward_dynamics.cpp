// CaPaMan: the emitted forward dynamics and reduced mass matrix (check_ tier) — inverse of the
// emitted inverse dynamics, ∂Q/∂q̈ of it, and against the independent reference's inverse dynamics
// (Newton–Euler for the platform, virtual work for the legs) solved for α̈ numerically — on random
// asymmetric states; without mass a status (exam_ tier).
#include <capaman/capaman.hpp>

#include "../support/forward_dynamics_checks.hpp"
#include "capaman_reference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

namespace cm = mechgen::capaman;
namespace ref = reference::capaman;
namespace fdc = forward_dynamics_checks;
using mechgen::Status;
using Vec3 = Eigen::Vector3d;
constexpr double degree = M_PI / 180;

/// The emitted kernels the shared checks call, at the default parameters.
struct Capaman {
  static constexpr int n = 3, m = 9, joint_out = 18;
  static const cm::Params<double>& p() {
    static const cm::Params<double> defaults;
    return defaults;
  }
  static Status inverse_dynamics(const std::array<double, 36>& in, std::array<double, 12>& out) {
    return cm::inverse_dynamics(p(), in, out);
  }
  static Status inverse_dynamics_joint(const std::array<double, 9>& in, std::array<double, 18>& out) {
    return cm::inverse_dynamics_joint(p(), in, out);
  }
  static Status forward_dynamics(const std::array<double, 27>& in, std::array<double, 12>& out) {
    return cm::forward_dynamics(p(), in, out);
  }
  static Status forward_dynamics_joint(const std::array<double, 9>& in, std::array<double, 12>& out) {
    return cm::forward_dynamics_joint(p(), in, out);
  }
  static Status mass_matrix(const std::array<double, 12>& in, std::array<double, 9>& out) {
    return cm::mass_matrix(p(), in, out);
  }
  static Status forward_acceleration(const std::array<double, 18>& in, std::array<double, 9>& out) {
    return cm::forward_acceleration(p(), in, out);
  }
};

/// Seeded asymmetric joint motions (tilted platform), completed into states by the reference.
std::vector<ref::State> states(const ref::Params& p, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(50 * degree, 130 * degree), rate(-3, 3), acc(-30, 30);
  std::vector<ref::State> result;
  while (static_cast<int>(result.size()) < count) {
    ref::State s;
    if (ref::state_from_joint(p, {angle(rng), angle(rng), angle(rng)}, {rate(rng), rate(rng), rate(rng)},
                              {acc(rng), acc(rng), acc(rng)}, s))
      result.push_back(s);
  }
  return result;
}

fdc::FullState<Capaman> full(const ref::State& s) {
  fdc::FullState<Capaman> f;
  const Eigen::Matrix<double, 9, 1> pose = ref::pose_vector(s.pose);
  for (int i = 0; i < 3; ++i) {
    f.q[i] = s.alpha[i], f.q_d[i] = s.alpha_d[i], f.q_dd[i] = s.alpha_dd[i];
    f.q_d[3 + i] = s.rates.v[i], f.q_d[6 + i] = s.rates.angles_d[i], f.q_d[9 + i] = s.rates.s_d[i];
    f.q_dd[3 + i] = s.acc.a[i], f.q_dd[6 + i] = s.acc.angles_dd[i], f.q_dd[9 + i] = s.acc.s_dd[i];
  }
  for (int k = 0; k < 9; ++k) f.q[3 + k] = pose[k];
  return f;
}

/// The reference's forward dynamics: its crank torques are affine in α̈, Q = A α̈ + b; A column by
/// column and b from four evaluations, then α̈ = A⁻¹ (Q − b) by LU.
bool reference_forward_dynamics(const ref::Params& p, const Vec3& alpha, const Vec3& alpha_d, const Vec3& Q,
                                Vec3& alpha_dd) {
  ref::Torques at_zero, at_unit;
  if (!ref::inverse_dynamics_joint(p, alpha, alpha_d, Vec3::Zero(), at_zero)) return false;
  Eigen::Matrix3d A;
  for (int j = 0; j < 3; ++j) {
    if (!ref::inverse_dynamics_joint(p, alpha, alpha_d, Vec3::Unit(j), at_unit)) return false;
    A.col(j) = at_unit.Q - at_zero.Q;
  }
  alpha_dd = A.partialPivLu().solve(Q - at_zero.Q);
  return true;
}

TEST(CapamanForwardDynamics, InvertsTheInverseDynamicsAndItsMassMatrixIsDQdQdd) {
  fdc::Checker<Capaman> checker;
  std::mt19937 rng(31);
  for (const ref::State& s : states(ref::Params{}, 1000, 41)) checker.run(full(s), rng);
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

TEST(CapamanForwardDynamics, AgreesWithTheReferenceSolvedForAccelerations) {
  const ref::Params r;
  std::mt19937 rng(32);
  std::uniform_real_distribution<double> torque(-1, 1);  // N·m, about the paper's peak
  double worst = 0;
  for (const ref::State& s : states(r, 1000, 42)) {
    const Vec3 Q(torque(rng), torque(rng), torque(rng));
    Vec3 alpha_dd;
    ASSERT_TRUE(reference_forward_dynamics(r, s.alpha, s.alpha_d, Q, alpha_dd));
    const fdc::FullState<Capaman> f = full(s);
    std::array<double, 27> in{};
    for (int k = 0; k < 12; ++k) in[k] = f.q[k], in[12 + k] = f.q_d[k];
    for (int k = 0; k < 3; ++k) in[24 + k] = Q[k];
    std::array<double, 12> joint{}, full_state{};
    ASSERT_EQ(cm::forward_dynamics_joint(Capaman::p(), {s.alpha[0], s.alpha[1], s.alpha[2], s.alpha_d[0], s.alpha_d[1],
                                                        s.alpha_d[2], Q[0], Q[1], Q[2]},
                                         joint),
              Status::ok);
    ASSERT_EQ(cm::forward_dynamics(Capaman::p(), in, full_state), Status::ok);
    // the warm-start overload, started from the state's pose moved by 1e-3 (a 1 kHz loop's last pose)
    std::array<double, 9> warm{};
    for (int k = 0; k < 9; ++k) warm[k] = f.q[3 + k] - 1e-3 * f.q_d[3 + k];
    std::array<double, 12> warm_started{};
    ASSERT_EQ(cm::forward_dynamics_joint(Capaman::p(), {s.alpha[0], s.alpha[1], s.alpha[2], s.alpha_d[0], s.alpha_d[1],
                                                        s.alpha_d[2], Q[0], Q[1], Q[2]},
                                         warm, warm_started),
              Status::ok);
    for (const auto* out : {&joint, &full_state, &warm_started})
      worst = std::max(worst, (Vec3((*out)[0], (*out)[1], (*out)[2]) - alpha_dd).cwiseAbs().maxCoeff() /
                                  alpha_dd.cwiseAbs().maxCoeff());
  }
  EXPECT_LE(worst, 1e-9);
  std::printf("vs the reference: α̈ %.1e (norm-wise relative, 1000 states)\n", worst);
}

// Issue 12: Γ_dep (9×9, the planned elimination) at an exactly singular configuration. With the
// platform level, the rows of leg k across X_k are (t_k, r_p cos yaw) in (x, y, yaw) (the
// reference's ∂Γ/∂q: ∂H_k/∂yaw = Z × R r_p u_k), so at yaw = π/2 a turn about Z moves every ball
// joint along its slide: Γ_dep is singular, up to the rounding of π/2 (cos = 6e-17). The
// configuration does not assemble (the cranks would need b cos α_k = r_p > b: the state is only
// where Γ_dep is evaluated, as for the delta's flat rods), but the kernels of all coordinates must
// not divide by its pivots: `singular` (Hadamard's ratio of the planned pivots below √ε), where they
// returned ok with |λ| of order 1e16 before.
TEST(CapamanForwardDynamics, KernelsOfAllCoordinatesReturnSingularWhereATurnAboutZMovesOnlyTheSlides) {
  const ref::Params rp;
  ref::Pose pose = ref::home_pose(rp);
  pose.angles[0] = M_PI_2;
  const Eigen::Matrix<double, 9, 9> J = ref::closure_jacobian_dep(rp, pose);
  double rows = 1;
  for (int i = 0; i < 9; ++i) rows *= J.row(i).norm();
  EXPECT_LE(std::fabs(J.determinant()) / rows, 1e-15) << "the reference's Γ_dep is singular";
  std::array<double, 12> coordinates{M_PI_2, M_PI_2, M_PI_2};
  for (int i = 0; i < 9; ++i) coordinates[3 + i] = ref::pose_vector(pose)[i];
  std::array<double, 9> M{};
  EXPECT_EQ(cm::mass_matrix(Capaman::p(), coordinates, M), Status::singular);
  std::array<double, 36> full{};
  for (int i = 0; i < 12; ++i) full[i] = coordinates[i];
  full[24] = 1;  // a crank acceleration
  std::array<double, 12> out{};
  out.fill(7);
  EXPECT_EQ(cm::inverse_dynamics(Capaman::p(), full, out), Status::singular) << "Q1 = " << out[0];
  std::array<double, 27> with_forces{};
  for (int i = 0; i < 12; ++i) with_forces[i] = coordinates[i];
  with_forces[24] = 1;
  EXPECT_EQ(cm::forward_dynamics(Capaman::p(), with_forces, out), Status::singular);
  for (double v : out) EXPECT_EQ(v, 7) << "outputs are written only on ok";
  // the same through the general solve alone (its Hadamard test, runtime/mechgen/linear_solve.hpp)
  std::array<double, 81> a{};
  std::array<double, 9> b{};
  for (int i = 0; i < 9; ++i) {
    b[i] = 1;
    for (int j = 0; j < 9; ++j) a[9 * i + j] = J(i, j);
  }
  EXPECT_EQ((mechgen::solve_linear<double, 9>(a, b)), Status::singular);
}

TEST(CapamanForwardDynamics, WithoutMassTheReducedMassMatrixIsSingular) {
  cm::Params<double> massless;
  massless.m = massless.m_b = massless.m_d = massless.m_c = massless.I_Gb = massless.I_Gd = 0;
  const std::array<double, 9> in{60 * degree, 80 * degree, 100 * degree, 0.5, -0.5, 1, 0.1, 0.2, 0.3};
  std::array<double, 12> out{};
  out.fill(7);
  EXPECT_EQ(cm::forward_dynamics_joint(massless, in, out), Status::singular);
  for (double v : out) EXPECT_EQ(v, 7) << "outputs are written only on ok";
  EXPECT_EQ(cm::forward_dynamics_joint(Capaman::p(), in, out), Status::ok);
}

}  // namespace

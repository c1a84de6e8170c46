// The Gough–Stewart platform (models/gough_stewart.yaml): the emitted kernels against the
// independent reference (tests/reference/gough_stewart_reference.hpp: leg lengths as norms of the
// leg vectors, the Jacobian from the unit leg vectors, Newton–Euler on the platform, forces by
// virtual work) on 500 random consistent states per kernel, the singularity measures against
// Eigen's LU of the reference Jacobians, and the energy balance along a smooth motion.
#include <gough_stewart/gough_stewart.hpp>

#include "gough_stewart_reference.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace {

namespace gs = mechgen::gough_stewart;
namespace ref = reference::gough_stewart;
using mechgen::Status;
using ref::Mat6;
using ref::Vec6;

constexpr int kStates = 500;
constexpr double kTolerance = 1e-9;  // relative, as issue 12 asks

/// Random task motions inside the workspace: centre within ±0.1 m of home, angles within
/// ±0.3 rad, rates and accelerations of a brisk motion.
std::vector<ref::Motion> random_motions(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> centre(-0.1, 0.1), angle(-0.3, 0.3), rate(-1, 1), acc(-10, 10);
  std::vector<ref::Motion> motions;
  for (int i = 0; i < kStates; ++i) {
    ref::Motion m;
    m.pose = ref::home();
    for (int k = 0; k < 3; ++k) m.pose[k] += centre(rng), m.pose[3 + k] += angle(rng);
    for (int k = 0; k < 6; ++k) m.rate[k] = rate(rng), m.acc[k] = acc(rng);
    motions.push_back(m);
  }
  return motions;
}

/// max |got − want| over max(1, max |want|), from `from` in got.
template <size_t N>
double relative(const std::array<double, N>& got, const Vec6& want, size_t from = 0) {
  double error = 0, scale = 1;
  for (int k = 0; k < 6; ++k) {
    error = std::max(error, std::fabs(got[from + k] - want[k]));
    scale = std::max(scale, std::fabs(want[k]));
  }
  return error / scale;
}

std::array<double, 6> as_array(const Vec6& v) {
  std::array<double, 6> a{};
  for (int k = 0; k < 6; ++k) a[k] = v[k];
  return a;
}

template <size_t N>
std::array<double, N> join(std::initializer_list<Vec6> parts) {
  std::array<double, N> a{};
  size_t i = 0;
  for (const Vec6& v : parts)
    for (int k = 0; k < 6; ++k) a[i++] = v[k];
  return a;
}

const ref::Params rp;
const gs::Params<double> p;

TEST(GoughStewartVsReference, InverseKinematicsIsTheLegVectorsNorm) {
  double worst = 0;
  for (const ref::Motion& m : random_motions(1)) {
    std::array<double, 6> L{};
    ASSERT_EQ(gs::inverse_kinematics(p, as_array(m.pose), L), Status::ok);
    worst = std::max(worst, relative(L, ref::leg_lengths(rp, m.pose)));
  }
  std::printf("inverse_kinematics: largest relative difference %.3g\n", worst);
  EXPECT_LE(worst, kTolerance);
}

TEST(GoughStewartVsReference, ForwardKinematicsFromAWarmStartAndFromHome) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> nudge(-0.02, 0.02);
  double worst = 0, worst_home = 0, worst_reference = 0;
  for (const ref::Motion& m : random_motions(2)) {
    const Vec6 L = ref::leg_lengths(rp, m.pose);
    Vec6 start = m.pose;
    for (int k = 0; k < 6; ++k) start[k] += nudge(rng);
    std::array<double, 6> pose{};
    ASSERT_EQ(gs::forward_kinematics(p, as_array(L), as_array(start), pose), Status::ok);
    worst = std::max(worst, relative(pose, m.pose));
    ASSERT_EQ(gs::forward_kinematics(p, as_array(L), pose), Status::ok);  // cold, from home
    worst_home = std::max(worst_home, relative(pose, m.pose));
    Vec6 solved;
    ASSERT_TRUE(ref::forward_kinematics(rp, L, start, solved));
    worst_reference = std::max(worst_reference, (solved - m.pose).cwiseAbs().maxCoeff());
  }
  std::printf("forward_kinematics: warm %.3g, from home %.3g (reference Newton %.3g)\n", worst, worst_home,
              worst_reference);
  EXPECT_LE(worst, kTolerance);
  EXPECT_LE(worst_home, kTolerance);
  EXPECT_LE(worst_reference, 1e-12);
}

TEST(GoughStewartVsReference, JacobiansAreTheUnitLegVectorsAndTheirMoments) {
  double worst = 0;
  for (const ref::Motion& m : random_motions(3)) {
    const Vec6 L = ref::leg_lengths(rp, m.pose);
    std::array<double, 72> J{};  // Γ_dep (6×6), then Γ_ind (6×6), row-major
    ASSERT_EQ(gs::jacobians(p, join<12>({L, m.pose}), J), Status::ok);
    const Mat6 want = ref::jacobian(rp, m.pose);
    // Γ_i = |P_i − B_i|² − L_i²: ∂Γ_i/∂pose = 2 L_i J_i, ∂Γ_i/∂L_j = −2 L_i δ_ij
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) {
        worst = std::max(worst, std::fabs(J[6 * i + j] / (2 * L[i]) - want(i, j)));
        worst = std::max(worst, std::fabs(J[36 + 6 * i + j] - (i == j ? -2 * L[i] : 0.0)));
      }
  }
  std::printf("jacobians: largest difference %.3g\n", worst);
  EXPECT_LE(worst, kTolerance);
}

/// |det A| / ∏ |row_i|, Hadamard's ratio, of a reference matrix.
double hadamard_ratio(const Mat6& A) {
  double rows = 1;
  for (int i = 0; i < 6; ++i) rows *= A.row(i).norm();
  return std::fabs(A.determinant()) / rows;
}

TEST(GoughStewartVsReference, SingularityMeasuresAreEigensDeterminants) {
  double worst[3] = {0, 0, 0};
  for (const ref::Motion& m : random_motions(4)) {
    const Vec6 L = ref::leg_lengths(rp, m.pose);
    const Mat6 dep = 2 * L.asDiagonal() * ref::jacobian(rp, m.pose);
    const Mat6 ind = -2 * Mat6(L.asDiagonal());
    std::array<double, 3> s{};
    ASSERT_EQ(gs::singularity(p, join<12>({L, m.pose}), s), Status::ok);
    const double det_dep = Eigen::PartialPivLU<Mat6>(dep).determinant();
    const double det_ind = Eigen::PartialPivLU<Mat6>(ind).determinant();
    worst[0] = std::max(worst[0], std::fabs(s[0] - det_dep) / std::fabs(det_dep));
    worst[1] = std::max(worst[1], std::fabs(s[1] - det_ind) / std::fabs(det_ind));
    worst[2] = std::max(worst[2], std::fabs(s[2] - hadamard_ratio(dep)));
  }
  std::printf("singularity: det_Gamma_dep %.3g, det_Gamma_ind %.3g, conditioning %.3g\n", worst[0], worst[1],
              worst[2]);
  for (double w : worst) EXPECT_LE(w, kTolerance);
}

/// Home turned about Z by `yaw` [rad].
Vec6 turned_home(double yaw) {
  Vec6 q = ref::home();
  q[3] = yaw;
  return q;
}

/// The classic singularity of this platform: turned about Z from home, the Jacobian's determinant
/// changes sign between 0 and 180°; bisected on the reference's det J to the last bit of the yaw.
double singular_turn_yaw() {
  auto det = [](double yaw) { return ref::jacobian(rp, turned_home(yaw)).determinant(); };
  double lo = 0, hi = ref::kPi;
  EXPECT_LT(det(lo) * det(hi), 0) << "no sign change of det J turning about Z";
  for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) (det(lo) * det((lo + hi) / 2) <= 0 ? hi : lo) = (lo + hi) / 2;
  return (lo + hi) / 2;
}

/// The kernel's conditioning goes to 0 at the singular turn as the distance to it, and is of
/// order 0.1 at home.
TEST(GoughStewartVsReference, ConditioningVanishesApproachingTheSingularTurn) {
  const auto pose_at = turned_home;
  const double singular = singular_turn_yaw();
  auto conditioning = [&](double yaw) {
    const Vec6 q = pose_at(yaw);
    std::array<double, 3> s{};
    EXPECT_EQ(gs::singularity(p, join<12>({ref::leg_lengths(rp, q), q}), s), Status::ok);
    return s[2];
  };
  const double at_home = conditioning(0);
  std::printf("singular turn at yaw = %.12f rad; conditioning at home %.3g", singular, at_home);
  EXPECT_GT(at_home, 1e-2);
  double previous = at_home;
  for (double distance : {1e-1, 1e-2, 1e-3, 1e-4, 1e-6}) {
    const double c = conditioning(singular - distance);
    std::printf(", %.0e away %.3g", distance, c);
    EXPECT_LT(c, previous);
    EXPECT_LT(c, 10 * distance);
    previous = c;
  }
  std::printf("\n");
}

/// At that singular turn (bisected on the reference's det J to the last bit of the yaw: exactly
/// singular up to the rounding of the yaw itself) every kernel that solves with Γ_dep or its
/// transpose returns `singular`: the planned elimination's Hadamard ratio |∏ pivots| / ∏ ‖row_i‖
/// is far below √ε (before issue 12 they returned ok with forces of order 1e14 N).
TEST(GoughStewartVsReference, ForceKernelsReturnSingularAtTheSingularTurn) {
  const double singular = singular_turn_yaw();
  const Vec6 q = turned_home(singular), L = ref::leg_lengths(rp, q), zero = Vec6::Zero();
  Vec6 spin = zero;
  spin[3] = 1;  // an angular acceleration about Z: the moment no leg force gives there
  std::array<double, 6> six{7, 7, 7, 7, 7, 7};
  std::array<double, 12> twelve{};
  std::array<double, 36> M{};
  EXPECT_EQ(gs::static_forces(p, as_array(q), six), Status::singular);
  EXPECT_EQ(gs::inverse_dynamics_task(p, join<18>({q, zero, spin}), twelve), Status::singular);
  EXPECT_EQ(gs::rod_tension(p, join<18>({q, zero, spin}), six), Status::singular);
  EXPECT_EQ(gs::inverse_dynamics(p, join<36>({L, q, zero, zero, zero, spin}), twelve), Status::singular);
  EXPECT_EQ(gs::mass_matrix(p, join<12>({L, q}), M), Status::singular);
  EXPECT_EQ(gs::forward_dynamics(p, join<30>({L, q, zero, zero, zero}), twelve), Status::singular);
  for (double v : six) EXPECT_EQ(v, 7) << "outputs are written only on ok";
  // and a well-conditioned pose beside it is ok (the threshold is not the whole neighbourhood)
  const Vec6 near = turned_home(singular - 1e-3);
  EXPECT_EQ(gs::static_forces(p, as_array(near), six), Status::ok);
}

TEST(GoughStewartVsReference, VelocityAndAccelerationMaps) {
  double worst[4] = {0, 0, 0, 0};
  for (const ref::Motion& m : random_motions(5)) {
    const Vec6 L = ref::leg_lengths(rp, m.pose), L_d = ref::leg_rates(rp, m), L_dd = ref::leg_accelerations(rp, m);
    std::array<double, 6> out{};
    ASSERT_EQ(gs::inverse_velocity(p, join<12>({m.pose, m.rate}), out), Status::ok);
    worst[0] = std::max(worst[0], relative(out, L_d));
    ASSERT_EQ(gs::forward_velocity(p, join<18>({L, m.pose, L_d}), out), Status::ok);
    worst[1] = std::max(worst[1], relative(out, ref::pose_rates(rp, m.pose, L_d)));
    ASSERT_EQ(gs::inverse_acceleration(p, join<18>({m.pose, m.rate, m.acc}), out), Status::ok);
    worst[2] = std::max(worst[2], relative(out, L_dd));
    ASSERT_EQ(gs::forward_acceleration(p, join<24>({L, m.pose, L_d, L_dd}), out), Status::ok);
    worst[3] = std::max(worst[3], relative(out, ref::pose_accelerations(rp, m.pose, m.rate, L_dd)));
  }
  std::printf("inverse/forward velocity, inverse/forward acceleration: %.3g %.3g %.3g %.3g\n", worst[0], worst[1],
              worst[2], worst[3]);
  for (double w : worst) EXPECT_LE(w, kTolerance);
}

/// The multipliers of Γ_i = |P_i − B_i|² − L_i²: no mass depends on L_i alone, so the actuated
/// row gives Q_i = 2 L_i λ_i.
Vec6 multipliers(const Vec6& Q, const Vec6& L) { return Q.cwiseQuotient(2 * L); }

TEST(GoughStewartVsReference, InverseDynamicsFullTaskAndJointState) {
  double worst[3] = {0, 0, 0};
  for (const ref::Motion& m : random_motions(6)) {
    const Vec6 L = ref::leg_lengths(rp, m.pose), L_d = ref::leg_rates(rp, m), L_dd = ref::leg_accelerations(rp, m);
    const ref::Forces want = ref::actuator_forces(rp, m);
    const Vec6 lambda = multipliers(want.Q, L);
    std::array<double, 12> full{};
    ASSERT_EQ(gs::inverse_dynamics(p, join<36>({L, m.pose, L_d, m.rate, L_dd, m.acc}), full), Status::ok);
    worst[0] = std::max({worst[0], relative(full, want.Q), relative(full, lambda, 6)});
    std::array<double, 12> task{};
    ASSERT_EQ(gs::inverse_dynamics_task(p, join<18>({m.pose, m.rate, m.acc}), task), Status::ok);
    worst[1] = std::max({worst[1], relative(task, want.Q), relative(task, lambda, 6)});
    std::array<double, 24> joint{};  // Q, Q_platform, Q_legs, λ
    ASSERT_EQ(gs::inverse_dynamics_joint(p, join<18>({L, L_d, L_dd}), as_array(m.pose), joint), Status::ok);
    worst[2] = std::max({worst[2], relative(joint, want.Q), relative(joint, want.Q_platform, 6),
                         relative(joint, want.Q_legs, 12), relative(joint, lambda, 18)});
  }
  std::printf("inverse_dynamics full, task, joint: %.3g %.3g %.3g\n", worst[0], worst[1], worst[2]);
  for (double w : worst) EXPECT_LE(w, kTolerance);
}

TEST(GoughStewartVsReference, StaticForcesRodTensionsAndEnergy) {
  double worst[3] = {0, 0, 0};
  for (const ref::Motion& m : random_motions(7)) {
    const Vec6 L = ref::leg_lengths(rp, m.pose), L_d = ref::leg_rates(rp, m);
    std::array<double, 6> Q{};
    ASSERT_EQ(gs::static_forces(p, as_array(m.pose), Q), Status::ok);
    worst[0] = std::max(worst[0], relative(Q, ref::actuator_forces(rp, {m.pose, Vec6::Zero(), Vec6::Zero()}).Q));
    // the leg is the actuator: its tension is minus the actuator's force
    std::array<double, 6> tension{};
    ASSERT_EQ(gs::rod_tension(p, join<18>({m.pose, m.rate, m.acc}), tension), Status::ok);
    worst[1] = std::max(worst[1], relative(tension, -ref::actuator_forces(rp, m).Q));
    std::array<double, 2> e{};
    ASSERT_EQ(gs::energy(p, join<24>({L, m.pose, L_d, m.rate}), e), Status::ok);
    const ref::Energy want = ref::energy(rp, m.pose, m.rate);
    worst[2] = std::max(worst[2], std::max(std::fabs(e[0] - want.T), std::fabs(e[1] - want.U)) /
                                      std::max({1.0, std::fabs(want.T), std::fabs(want.U)}));
  }
  std::printf("static_forces, rod_tension, energy: %.3g %.3g %.3g\n", worst[0], worst[1], worst[2]);
  for (double w : worst) EXPECT_LE(w, kTolerance);
}

TEST(GoughStewartVsReference, MassMatrixAndForwardDynamicsInvertTheReferencesInverseDynamics) {
  // the reference's Q is affine in L̈ (through q̈ = J⁻¹ (L̈ − c)): Q = A L̈ + b; A is the reduced
  // mass matrix, and the forward dynamics solves it for L̈
  double worst[3] = {0, 0, 0};
  for (const ref::Motion& m : random_motions(8)) {
    const Vec6 L = ref::leg_lengths(rp, m.pose), L_d = ref::leg_rates(rp, m);
    auto Q_of = [&](const Vec6& L_dd) {
      return ref::actuator_forces(rp, {m.pose, m.rate, ref::pose_accelerations(rp, m.pose, m.rate, L_dd)}).Q;
    };
    const Vec6 b = Q_of(Vec6::Zero());
    Mat6 A;
    for (int j = 0; j < 6; ++j) A.col(j) = Q_of(Vec6::Unit(j)) - b;
    std::array<double, 36> M{};
    ASSERT_EQ(gs::mass_matrix(p, join<12>({L, m.pose}), M), Status::ok);
    double largest = 1, error = 0;
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j)
        error = std::max(error, std::fabs(M[6 * i + j] - A(i, j))), largest = std::max(largest, std::fabs(A(i, j)));
    worst[0] = std::max(worst[0], error / largest);
    const Vec6 Q = (Vec6() << 30, -20, 50, 10, 40, -35).finished();
    const Vec6 want = A.fullPivLu().solve(Q - b);
    std::array<double, 12> out{};  // L̈, λ
    ASSERT_EQ(gs::forward_dynamics(p, join<30>({L, m.pose, L_d, m.rate, Q}), out), Status::ok);
    worst[1] = std::max(worst[1], relative(out, want));
    ASSERT_EQ(gs::forward_dynamics_joint(p, join<18>({L, L_d, Q}), as_array(m.pose), out), Status::ok);
    worst[2] = std::max(worst[2], relative(out, want));
  }
  std::printf("mass_matrix, forward_dynamics, forward_dynamics_joint: %.3g %.3g %.3g\n", worst[0], worst[1], worst[2]);
  for (double w : worst) EXPECT_LE(w, kTolerance);
}

/// Σ Q_i L̇_i = d(T + U)/dt along a smooth motion, the right side by a fourth-order central
/// difference of the reference's energy, Q from the emitted inverse_dynamics_task.
TEST(GoughStewartVsReference, EnergyBalanceAlongASmoothMotion) {
  const double w = 2 * ref::kPi;
  const Vec6 amplitude = (Vec6() << 0.06, 0.05, 0.04, 0.3, 0.2, 0.25).finished();
  const Vec6 frequency = (Vec6() << 1, 2, 1, 1, 2, 1).finished();
  const Vec6 phase = (Vec6() << 0, 0.3, 1, 0.5, 2, 1.5).finished();
  auto motion = [&](double t) {
    ref::Motion m;
    for (int k = 0; k < 6; ++k) {
      const double a = amplitude[k], f = frequency[k] * w, arg = f * t + phase[k];
      m.pose[k] = ref::home()[k] + a * std::sin(arg);
      m.rate[k] = a * f * std::cos(arg);
      m.acc[k] = -a * f * f * std::sin(arg);
    }
    return m;
  };
  auto E = [&](double t) {
    const ref::Motion m = motion(t);
    const ref::Energy e = ref::energy(rp, m.pose, m.rate);
    return e.T + e.U;
  };
  double peak = 0, worst = 0;
  const double h = 1e-4;
  for (int i = 0; i < 200; ++i) {
    const double t = i / 200.0;
    const ref::Motion m = motion(t);
    std::array<double, 12> f{};
    ASSERT_EQ(gs::inverse_dynamics_task(p, join<18>({m.pose, m.rate, m.acc}), f), Status::ok);
    const Vec6 L_d = ref::leg_rates(rp, m);
    double power = 0;
    for (int k = 0; k < 6; ++k) power += f[k] * L_d[k];
    const double rate = (-E(t + 2 * h) + 8 * E(t + h) - 8 * E(t - h) + E(t - 2 * h)) / (12 * h);
    peak = std::max(peak, std::fabs(power));
    worst = std::max(worst, std::fabs(power - rate));
  }
  std::printf("peak power %.4g W, largest |Qᵀ L̇ − d(T+U)/dt| %.3g W (%.3g of peak)\n", peak, worst, worst / peak);
  EXPECT_GT(peak, 1.0);
  EXPECT_LE(worst, 1e-8 * peak);
}

}  // namespace

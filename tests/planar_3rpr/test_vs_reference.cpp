// The planar 3-RPR (models/planar_3rpr.yaml): the emitted kernels against the independent
// reference (tests/reference/planar_3rpr_reference.hpp: leg lengths as norms, Newton on the
// unsquared closure, the planar Jacobian by hand, Newton–Euler on the platform) on 500 random
// consistent states per kernel, the energy balance along a smooth motion, and the statuses at
// lengths that do not assemble and at a singular pose.
#include <planar_3rpr/planar_3rpr.hpp>

#include "planar_3rpr_reference.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace {

namespace rpr = mechgen::planar_3rpr;
namespace ref = reference::planar_3rpr;
using mechgen::Status;
using ref::Vec3;

constexpr int kStates = 500;
constexpr double kTolerance = 1e-9;  // relative, as issue 12 asks

/// Random task motions well inside the workspace: centre within ±0.1 m, rotation within
/// ±0.5 rad of home (the singular φ = 60° is 0.55 rad beyond), rates and accelerations of a
/// brisk motion.
std::vector<ref::Motion> random_motions(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> centre(-0.1, 0.1), angle(-0.5, 0.5), rate(-1, 1), acc(-10, 10);
  std::vector<ref::Motion> motions;
  for (int i = 0; i < kStates; ++i)
    motions.push_back({{centre(rng), centre(rng), angle(rng)}, {rate(rng), rate(rng), 3 * rate(rng)},
                       {acc(rng), acc(rng), 3 * acc(rng)}});
  return motions;
}

/// max |got − want| over max |want| (absolute below 1, where the values are small).
template <size_t N>
double relative(const std::array<double, N>& got, const Vec3& want, size_t from = 0) {
  double error = 0, scale = 1;
  for (int k = 0; k < 3; ++k) {
    error = std::max(error, std::fabs(got[from + k] - want[k]));
    scale = std::max(scale, std::fabs(want[k]));
  }
  return error / scale;
}

std::array<double, 3> as_array(const Vec3& v) { return {v[0], v[1], v[2]}; }

/// [first..., second..., ...] as one input array.
template <size_t N>
std::array<double, N> join(std::initializer_list<Vec3> parts) {
  std::array<double, N> a{};
  size_t i = 0;
  for (const Vec3& v : parts)
    for (int k = 0; k < 3; ++k) a[i++] = v[k];
  return a;
}

const ref::Params rp;
const rpr::Params<double> p;

TEST(Planar3rprVsReference, InverseKinematicsIsTheLegVectorsNorm) {
  double worst = 0;
  for (const ref::Motion& m : random_motions(1)) {
    std::array<double, 3> L{};
    ASSERT_EQ(rpr::inverse_kinematics(p, as_array(m.pose), L), Status::ok);
    worst = std::max(worst, relative(L, ref::leg_lengths(rp, m.pose)));
  }
  std::printf("inverse_kinematics: largest relative difference %.3g\n", worst);
  EXPECT_LE(worst, kTolerance);
}

TEST(Planar3rprVsReference, ForwardKinematicsFromTheTruthsNeighbourhoodAndFromHome) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> nudge(-0.02, 0.02);
  double worst = 0, worst_reference = 0;
  int from_home = 0, near_home = 0;
  for (const ref::Motion& m : random_motions(2)) {
    const Vec3 L = ref::leg_lengths(rp, m.pose);
    const Vec3 start = m.pose + Vec3(nudge(rng), nudge(rng), nudge(rng));
    std::array<double, 3> pose{};
    ASSERT_EQ(rpr::forward_kinematics(p, as_array(L), as_array(start), pose), Status::ok);
    worst = std::max(worst, relative(pose, m.pose));
    Vec3 solved;
    ASSERT_TRUE(ref::forward_kinematics(rp, L, start, solved));
    worst_reference = std::max(worst_reference, (solved - m.pose).cwiseAbs().maxCoeff());
    // without a warm start the kernel starts at home: poses near it come back in the same mode
    if (m.pose.head<2>().norm() < 0.05 && std::fabs(m.pose.z()) < 0.2) {
      ++near_home;
      if (rpr::forward_kinematics(p, as_array(L), pose) == Status::ok && relative(pose, m.pose) < kTolerance)
        ++from_home;
    }
  }
  std::printf("forward_kinematics: largest difference %.3g (reference Newton %.3g); from home %d of %d near it\n",
              worst, worst_reference, from_home, near_home);
  EXPECT_LE(worst, kTolerance);
  EXPECT_LE(worst_reference, 1e-12);
  EXPECT_GT(near_home, 20);
  EXPECT_EQ(from_home, near_home);
}

TEST(Planar3rprVsReference, JacobiansAreTheLegDirectionsAndMoments) {
  double worst = 0;
  for (const ref::Motion& m : random_motions(3)) {
    const Vec3 L = ref::leg_lengths(rp, m.pose);
    std::array<double, 18> J{};  // Γ_dep (3×3), then Γ_ind (3×3), row-major
    ASSERT_EQ(rpr::jacobians(p, join<6>({L, m.pose}), J), Status::ok);
    const ref::Mat3 want = ref::jacobian(rp, m.pose);
    // Γ_i = |P_i − B_i|² − L_i²: ∂Γ_i/∂pose = 2 L_i J_i, ∂Γ_i/∂L_j = −2 L_i δ_ij
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        worst = std::max(worst, std::fabs(J[3 * i + j] / (2 * L[i]) - want(i, j)));
        worst = std::max(worst, std::fabs(J[9 + 3 * i + j] - (i == j ? -2 * L[i] : 0.0)));
      }
  }
  EXPECT_LE(worst, kTolerance);
}

TEST(Planar3rprVsReference, VelocityAndAccelerationMaps) {
  double worst[4] = {0, 0, 0, 0};
  for (const ref::Motion& m : random_motions(4)) {
    const Vec3 L = ref::leg_lengths(rp, m.pose), L_d = ref::leg_rates(rp, m), L_dd = ref::leg_accelerations(rp, m);
    std::array<double, 3> out{};
    ASSERT_EQ(rpr::inverse_velocity(p, join<6>({m.pose, m.rate}), out), Status::ok);
    worst[0] = std::max(worst[0], relative(out, L_d));
    ASSERT_EQ(rpr::forward_velocity(p, join<9>({L, m.pose, L_d}), out), Status::ok);
    worst[1] = std::max(worst[1], relative(out, ref::pose_rates(rp, m.pose, L_d)));
    ASSERT_EQ(rpr::inverse_acceleration(p, join<9>({m.pose, m.rate, m.acc}), out), Status::ok);
    worst[2] = std::max(worst[2], relative(out, L_dd));
    ASSERT_EQ(rpr::forward_acceleration(p, join<12>({L, m.pose, L_d, L_dd}), out), Status::ok);
    worst[3] = std::max(worst[3], relative(out, ref::pose_accelerations(rp, m.pose, m.rate, L_dd)));
  }
  std::printf("inverse/forward velocity, inverse/forward acceleration: %.3g %.3g %.3g %.3g\n", worst[0], worst[1],
              worst[2], worst[3]);
  for (double w : worst) EXPECT_LE(w, kTolerance);
}

/// The multipliers of Γ_i = |P_i − B_i|² − L_i²: the leg's actuated row gives Q_i = 2 L_i λ_i (no
/// mass depends on L_i alone), so λ_i = Q_i / (2 L_i).
Vec3 multipliers(const Vec3& Q, const Vec3& L) { return Q.cwiseQuotient(2 * L); }

TEST(Planar3rprVsReference, InverseDynamicsFullTaskAndJointState) {
  double worst[3] = {0, 0, 0};
  for (const ref::Motion& m : random_motions(5)) {
    const Vec3 L = ref::leg_lengths(rp, m.pose), L_d = ref::leg_rates(rp, m), L_dd = ref::leg_accelerations(rp, m);
    const ref::Forces want = ref::actuator_forces(rp, m);
    const Vec3 lambda = multipliers(want.Q, L);
    std::array<double, 6> full{};
    ASSERT_EQ(rpr::inverse_dynamics(p, join<18>({L, m.pose, L_d, m.rate, L_dd, m.acc}), full), Status::ok);
    worst[0] = std::max({worst[0], relative(full, want.Q), relative(full, lambda, 3)});
    std::array<double, 6> task{};
    ASSERT_EQ(rpr::inverse_dynamics_task(p, join<9>({m.pose, m.rate, m.acc}), task), Status::ok);
    worst[1] = std::max({worst[1], relative(task, want.Q), relative(task, lambda, 3)});
    std::array<double, 12> joint{};  // Q, Q_platform, Q_legs, λ
    ASSERT_EQ(rpr::inverse_dynamics_joint(p, join<9>({L, L_d, L_dd}), as_array(m.pose), joint), Status::ok);
    worst[2] = std::max({worst[2], relative(joint, want.Q), relative(joint, want.Q_platform, 3),
                         relative(joint, want.Q_legs, 6), relative(joint, lambda, 9)});
  }
  std::printf("inverse_dynamics full, task, joint: %.3g %.3g %.3g\n", worst[0], worst[1], worst[2]);
  for (double w : worst) EXPECT_LE(w, kTolerance);
}

TEST(Planar3rprVsReference, StaticForcesRodTensionsAndEnergy) {
  double worst[3] = {0, 0, 0};
  for (const ref::Motion& m : random_motions(6)) {
    const Vec3 L = ref::leg_lengths(rp, m.pose), L_d = ref::leg_rates(rp, m);
    std::array<double, 3> Q{};
    ASSERT_EQ(rpr::static_forces(p, as_array(m.pose), Q), Status::ok);
    worst[0] = std::max(worst[0], relative(Q, ref::actuator_forces(rp, {m.pose, Vec3::Zero(), Vec3::Zero()}).Q));
    // the leg is the actuator: its tension is minus the actuator's force
    std::array<double, 3> tension{};
    ASSERT_EQ(rpr::rod_tension(p, join<9>({m.pose, m.rate, m.acc}), tension), Status::ok);
    worst[1] = std::max(worst[1], relative(tension, -ref::actuator_forces(rp, m).Q));
    std::array<double, 2> e{};
    ASSERT_EQ(rpr::energy(p, join<12>({L, m.pose, L_d, m.rate}), e), Status::ok);
    const ref::Energy want = ref::energy(rp, m.pose, m.rate);
    worst[2] = std::max(worst[2], std::max(std::fabs(e[0] - want.T), std::fabs(e[1] - want.U)) /
                                      std::max({1.0, std::fabs(want.T), std::fabs(want.U)}));
  }
  std::printf("static_forces, rod_tension, energy: %.3g %.3g %.3g\n", worst[0], worst[1], worst[2]);
  for (double w : worst) EXPECT_LE(w, kTolerance);
}

TEST(Planar3rprVsReference, ForwardDynamicsInvertsTheReferencesInverseDynamics) {
  // the reference's Q is affine in L̈ (through p̈ = J⁻¹ (L̈ − c)): Q = A L̈ + b, solved for L̈
  double worst = 0;
  for (const ref::Motion& m : random_motions(7)) {
    const Vec3 L = ref::leg_lengths(rp, m.pose), L_d = ref::leg_rates(rp, m);
    auto Q_of = [&](const Vec3& L_dd) {
      return ref::actuator_forces(rp, {m.pose, m.rate, ref::pose_accelerations(rp, m.pose, m.rate, L_dd)}).Q;
    };
    const Vec3 b = Q_of(Vec3::Zero());
    ref::Mat3 A;
    for (int j = 0; j < 3; ++j) A.col(j) = Q_of(Vec3::Unit(j)) - b;
    const Vec3 Q(3.0, -2.0, 5.0);
    const Vec3 want = A.fullPivLu().solve(Q - b);
    std::array<double, 6> out{};  // L̈, λ
    ASSERT_EQ(rpr::forward_dynamics_joint(p, join<9>({L, L_d, Q}), as_array(m.pose), out), Status::ok);
    worst = std::max(worst, relative(out, want));
  }
  std::printf("forward_dynamics_joint: %.3g\n", worst);
  EXPECT_LE(worst, kTolerance);
}

/// Σ Q_i L̇_i = d(T + U)/dt along a smooth motion, the right side by a fourth-order central
/// difference of the reference's energy, Q from the emitted inverse_dynamics_task.
TEST(Planar3rprVsReference, EnergyBalanceAlongASmoothMotion) {
  const double w = 2 * ref::kPi;
  auto motion = [&](double t) {
    ref::Motion m;
    m.pose << 0.06 * std::sin(w * t), 0.04 * std::sin(2 * w * t + 0.3), 0.4 * std::sin(w * t + 1);
    m.rate << 0.06 * w * std::cos(w * t), 0.08 * w * std::cos(2 * w * t + 0.3), 0.4 * w * std::cos(w * t + 1);
    m.acc << -0.06 * w * w * std::sin(w * t), -0.16 * w * w * std::sin(2 * w * t + 0.3),
        -0.4 * w * w * std::sin(w * t + 1);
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
    std::array<double, 6> f{};
    ASSERT_EQ(rpr::inverse_dynamics_task(p, join<9>({m.pose, m.rate, m.acc}), f), Status::ok);
    const Vec3 L_d = ref::leg_rates(rp, m);
    const double power = f[0] * L_d[0] + f[1] * L_d[1] + f[2] * L_d[2];
    const double rate = (-E(t + 2 * h) + 8 * E(t + h) - 8 * E(t - h) + E(t - 2 * h)) / (12 * h);
    peak = std::max(peak, std::fabs(power));
    worst = std::max(worst, std::fabs(power - rate));
  }
  std::printf("peak power %.4g W, largest |Qᵀ L̇ − d(T+U)/dt| %.3g W\n", peak, worst);
  EXPECT_GT(peak, 1.0);
  EXPECT_LE(worst, 1e-8 * peak);
}

TEST(Planar3rprStatus, LegsTooShortToAssembleDoNotConverge) {
  // |P_i − B_i| ≥ R_b − r_p = 0.4 m on every pose: legs of 0.2 m reach no pose
  std::array<double, 3> pose{};
  const Status s = rpr::forward_kinematics(p, {0.2, 0.2, 0.2}, pose);
  std::printf("forward_kinematics at L = 0.2 m: status %d\n", static_cast<int>(s));
  EXPECT_NE(s, Status::ok);
  std::array<double, 12> joint{};
  EXPECT_NE(rpr::inverse_dynamics_joint(p, {0.2, 0.2, 0.2, 0, 0, 0, 0, 0, 0}, joint), Status::ok);
}

}  // namespace

namespace {

/// The largest magnitude of the first `count` outputs.
template <size_t N>
double largest(const std::array<double, N>& a, size_t count = N) {
  double m = 0;
  for (size_t i = 0; i < count; ++i) m = std::max(m, std::fabs(a[i]));
  return m;
}

const char* status_name(Status s) {
  switch (s) {
    case Status::ok: return "ok";
    case Status::outside_workspace: return "outside_workspace";
    case Status::singular: return "singular";
    case Status::not_converged: return "not_converged";
    case Status::non_finite: return "non_finite";
    case Status::wrong_assembly: return "wrong_assembly";
  }
  return "?";
}

/// The platform centred and turned by 60°: every leg points at the centre, the three legs'
/// lines meet there and the legs exert no moment about it (a singularity of the direct
/// kinematics: det Γ_dep = 0 up to rounding, the cosines and sines of 60° being rounded). An
/// angular acceleration needs a moment no leg force gives: the exact Q is infinite. At rest under
/// gravity the load passes through the meeting point: Q is not unique (the legs can pull against
/// each other). Either way every force kernel must return `singular` (issue 12): Γ_dep's Hadamard
/// ratio is a few units of rounding, far below the threshold √ε (before, they returned ok with
/// |Q| of order 1e15, or one of the non-unique Q at rest).
TEST(Planar3rprStatus, ForceKernelsAtTheSingularPoseWhereTheLegsLinesMeet) {
  const Vec3 pose(0, 0, ref::kPi / 3), rest = Vec3::Zero(), spin(0, 0, 1);
  const Vec3 L = ref::leg_lengths(rp, pose);
  EXPECT_NEAR(L[0], rp.R_b - rp.r_p, 1e-15);
  std::array<double, 3> det{}, det_home{};
  ASSERT_EQ(rpr::singularity(p, join<6>({L, pose}), det), Status::ok);
  ASSERT_EQ(rpr::singularity(p, join<6>({ref::leg_lengths(rp, rest), rest}), det_home), Status::ok);
  EXPECT_LE(std::fabs(det[0]), 1e-14 * std::fabs(det_home[0])) << "det Γ_dep vanishes up to rounding";
  struct Row {
    const char* kernel;
    Status status;
    double largest;
  };
  std::vector<Row> rows;
  std::array<double, 6> six{};
  std::array<double, 3> three{};
  std::array<double, 12> twelve{};
  rows.push_back({"inverse_dynamics_task", rpr::inverse_dynamics_task(p, join<9>({pose, rest, spin}), six), largest(six, 3)});
  rows.push_back({"inverse_dynamics", rpr::inverse_dynamics(p, join<18>({L, pose, rest, rest, rest, spin}), six), largest(six, 3)});
  rows.push_back({"rod_tension", rpr::rod_tension(p, join<9>({pose, rest, spin}), three), largest(three)});
  const Status at_rest = rpr::static_forces(p, as_array(pose), three);
  const double at_rest_largest = largest(three);
  rows.push_back({"inverse_dynamics_joint", rpr::inverse_dynamics_joint(p, join<9>({L, rest, rest}), as_array(pose), twelve),
                  largest(twelve, 3)});
  rows.push_back({"forward_dynamics_joint", rpr::forward_dynamics_joint(p, join<9>({L, rest, Vec3(1, 1, 1)}), as_array(pose), six),
                  largest(six, 3)});
  std::printf("singular pose: det_Gamma_dep %.3g (%.3g at home), det_Gamma_ind %.3g\n", det[0], det_home[0], det[1]);
  std::printf("  static_forces (at rest, Q not unique) %s, max |Q| %.3g\n", status_name(at_rest), at_rest_largest);
  EXPECT_EQ(at_rest, Status::singular) << "static_forces, max |Q| " << at_rest_largest;
  for (const Row& r : rows) {
    std::printf("  %-22s %-14s max |out| %.3g\n", r.kernel, status_name(r.status), r.status == Status::ok ? r.largest : 0.0);
    EXPECT_EQ(r.status, Status::singular) << r.kernel << ", max |out| " << r.largest;
  }
}

}  // namespace

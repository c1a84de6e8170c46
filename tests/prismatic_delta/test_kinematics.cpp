// The prismatic delta's emitted kinematics against the hand-written reference of paper 001
// (eqs. 2–8, trilateration): check_ tier on 1000 seeded random states in the print volume,
// exam_ tier for statuses at unreachable and singular poses.
#include <prismatic_delta/prismatic_delta.hpp>
#include <prismatic_delta/mechgen_prismatic_delta.h>

#include "prismatic_delta_reference.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <random>

namespace {

namespace delta = mechgen::prismatic_delta;
namespace ref = reference::prismatic_delta;
using mechgen::Status;
using Vec3 = Eigen::Vector3d;

std::array<double, 3> arr(const Vec3& v) { return {v[0], v[1], v[2]}; }
Vec3 vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }
template <size_t N>
std::array<double, N> cat(const Vec3& a, const Vec3& b, const Vec3& c = Vec3::Zero()) {
  std::array<double, N> r{};
  for (int i = 0; i < 3; ++i) {
    r[i] = a[i];
    r[3 + i] = b[i];
    if (N > 6) r[6 + i] = c[i];
  }
  return r;
}

double relative(const Vec3& got, const Vec3& want) {
  return (got - want).cwiseAbs().maxCoeff() / std::max(want.cwiseAbs().maxCoeff(), 1e-300);
}

/// Seeded consistent states in the Kossel's print volume: |(x, y)| ≤ 85 mm, z ∈ [30, 130] mm.
std::vector<ref::State> states(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1, 1), height(0.03, 0.13);
  const ref::Params p;
  std::vector<ref::State> result;
  while (static_cast<int>(result.size()) < count) {
    const double r = 0.085 * std::sqrt(0.5 * (unit(rng) + 1)), phi = M_PI * unit(rng);
    const Vec3 x(r * std::cos(phi), r * std::sin(phi), height(rng));
    const Vec3 xd(0.5 * unit(rng), 0.5 * unit(rng), 0.5 * unit(rng));
    const Vec3 xdd(10 * unit(rng), 10 * unit(rng), 10 * unit(rng));
    ref::State s;
    if (ref::state_from_task(p, x, xd, xdd, s)) result.push_back(s);
  }
  return result;
}

const delta::Params<double> p{};

TEST(PrismaticDeltaKinematics, InverseKinematicsMatchesEq6) {
  for (const ref::State& s : states(1000, 1)) {
    std::array<double, 3> q{};
    ASSERT_EQ(delta::inverse_kinematics(p, arr(s.x), q), Status::ok);
    EXPECT_LE(relative(vec(q), s.q), 1e-12) << "x = " << s.x.transpose();
  }
}

TEST(PrismaticDeltaKinematics, ForwardKinematicsMatchesTrilaterationWithin1e12Metres) {
  for (const ref::State& s : states(1000, 2)) {
    std::array<double, 3> x{};
    ASSERT_EQ(delta::forward_kinematics(p, arr(s.q), x), Status::ok) << "q = " << s.q.transpose();
    EXPECT_LE((vec(x) - s.x).cwiseAbs().maxCoeff(), 1e-12) << "q = " << s.q.transpose();
    // and from a warm start one step away, as firmware calls it
    std::array<double, 3> warm{};
    ASSERT_EQ(delta::forward_kinematics(p, arr(s.q), arr(s.x + Vec3(1e-3, -1e-3, 2e-3)), warm), Status::ok);
    EXPECT_LE((vec(warm) - s.x).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(PrismaticDeltaKinematics, VelocitiesAndAccelerationsMatchEqs4578) {
  for (const ref::State& s : states(1000, 3)) {
    std::array<double, 3> qd{}, xd{}, qdd{}, xdd{};
    ASSERT_EQ(delta::inverse_velocity(p, cat<6>(s.x, s.xd), qd), Status::ok);
    EXPECT_LE(relative(vec(qd), s.qd), 1e-10);
    std::array<double, 9> fv{};
    for (int i = 0; i < 3; ++i) fv[i] = s.q[i], fv[3 + i] = s.x[i], fv[6 + i] = s.qd[i];
    ASSERT_EQ(delta::forward_velocity(p, fv, xd), Status::ok);
    EXPECT_LE(relative(vec(xd), s.xd), 1e-10);
    ASSERT_EQ(delta::inverse_acceleration(p, cat<9>(s.x, s.xd, s.xdd), qdd), Status::ok);
    EXPECT_LE(relative(vec(qdd), s.qdd), 1e-10);
    std::array<double, 12> fa{};
    for (int i = 0; i < 3; ++i)
      fa[i] = s.q[i], fa[3 + i] = s.x[i], fa[6 + i] = s.qd[i], fa[9 + i] = s.qdd[i];
    ASSERT_EQ(delta::forward_acceleration(p, fa, xdd), Status::ok);
    EXPECT_LE(relative(vec(xdd), s.xdd), 1e-10);
  }
}

TEST(PrismaticDeltaKinematics, JacobiansAndSingularityMeasuresMatchTheReference) {
  for (const ref::State& s : states(1000, 4)) {
    std::array<double, 18> J{};
    ASSERT_EQ(delta::jacobians(p, cat<6>(s.q, s.x), J), Status::ok);
    const Eigen::Matrix3d Jx = ref::jacobian_x(ref::Params{}, s.q, s.x), Jq = ref::jacobian_q(ref::Params{}, s.q, s.x);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        EXPECT_NEAR(J[3 * i + j], Jx(i, j), 1e-14);
        EXPECT_NEAR(J[9 + 3 * i + j], Jq(i, j), 1e-14);
      }
    std::array<double, 3> det{};
    ASSERT_EQ(delta::singularity(p, cat<6>(s.q, s.x), det), Status::ok);
    EXPECT_NEAR(det[0], Jx.determinant(), 1e-12 * std::fabs(Jx.determinant()));
    EXPECT_NEAR(det[1], Jq.determinant(), 1e-12 * std::fabs(Jq.determinant()));
  }
}

TEST(PrismaticDeltaKinematics, JacobiansAreCentralDifferencesOfTheClosure) {
  const double h = 1e-6;
  for (const ref::State& s : states(200, 5)) {
    std::array<double, 18> J{};
    ASSERT_EQ(delta::jacobians(p, cat<6>(s.q, s.x), J), Status::ok);
    for (int j = 0; j < 6; ++j) {
      std::array<double, 6> plus = cat<6>(s.q, s.x), minus = plus;
      plus[j] += h;
      minus[j] -= h;
      std::array<double, 3> gp{}, gm{};
      ASSERT_EQ(delta::closure(p, plus, gp), Status::ok);
      ASSERT_EQ(delta::closure(p, minus, gm), Status::ok);
      for (int i = 0; i < 3; ++i) {
        const double derivative = (gp[i] - gm[i]) / (2 * h);
        // J_x = ½ ∂Γ/∂x, J_q = −½ ∂Γ/∂q (paper 001, eq. 3)
        const double emitted = j < 3 ? -2 * J[9 + 3 * i + j] : 2 * J[3 * i + (j - 3)];
        EXPECT_NEAR(emitted, derivative, 1e-8);
      }
    }
  }
}

TEST(PrismaticDeltaKinematics, RoundTripsCloseUp) {
  for (const ref::State& s : states(1000, 6)) {
    std::array<double, 3> q{}, x{}, qd{}, xd{}, qdd{}, xdd{};
    ASSERT_EQ(delta::inverse_kinematics(p, arr(s.x), q), Status::ok);
    ASSERT_EQ(delta::forward_kinematics(p, q, x), Status::ok);
    EXPECT_LE((vec(x) - s.x).cwiseAbs().maxCoeff(), 1e-12);
    ASSERT_EQ(delta::inverse_velocity(p, cat<6>(s.x, s.xd), qd), Status::ok);
    std::array<double, 9> fv{};
    for (int i = 0; i < 3; ++i) fv[i] = q[i], fv[3 + i] = x[i], fv[6 + i] = qd[i];
    ASSERT_EQ(delta::forward_velocity(p, fv, xd), Status::ok);
    EXPECT_LE(relative(vec(xd), s.xd), 1e-10);
    ASSERT_EQ(delta::inverse_acceleration(p, cat<9>(s.x, s.xd, s.xdd), qdd), Status::ok);
    std::array<double, 12> fa{};
    for (int i = 0; i < 3; ++i) fa[i] = q[i], fa[3 + i] = x[i], fa[6 + i] = qd[i], fa[9 + i] = qdd[i];
    ASSERT_EQ(delta::forward_acceleration(p, fa, xdd), Status::ok);
    EXPECT_LE(relative(vec(xdd), s.xdd), 1e-9);
  }
}

TEST(PrismaticDeltaKinematics, FloatStaysWithinItsMeasuredBound) {
  const delta::Params<float> pf{};
  double worst_ik = 0, worst_fk = 0;
  for (const ref::State& s : states(1000, 7)) {
    std::array<float, 3> q{}, x{};
    const std::array<float, 3> xf{float(s.x[0]), float(s.x[1]), float(s.x[2])};
    const std::array<float, 3> qf{float(s.q[0]), float(s.q[1]), float(s.q[2])};
    ASSERT_EQ(delta::inverse_kinematics(pf, xf, q), Status::ok);
    ASSERT_EQ(delta::forward_kinematics(pf, qf, x), Status::ok);
    for (int i = 0; i < 3; ++i) {
      worst_ik = std::max(worst_ik, std::fabs(double(q[i]) - s.q[i]));
      worst_fk = std::max(worst_fk, std::fabs(double(x[i]) - s.x[i]));
    }
  }
  std::printf("float error over the print volume: IK %.2f µm, FK %.2f µm\n", worst_ik * 1e6, worst_fk * 1e6);
  EXPECT_LE(worst_ik, 0.2e-6) << "inverse kinematics in float, metres";
  EXPECT_LE(worst_fk, 2e-6) << "forward kinematics in float, metres";
}

TEST(PrismaticDeltaKinematics, UnreachablePosesReturnAStatusAndLeaveOutputsAlone) {
  std::array<double, 3> q{7, 7, 7};
  EXPECT_EQ(delta::inverse_kinematics(p, {0.5, 0.0, 0.05}, q), Status::outside_workspace);
  EXPECT_EQ(q, (std::array<double, 3>{7, 7, 7}));
  std::array<double, 3> x{7, 7, 7};
  const Status far_apart = delta::forward_kinematics(p, {0.0, 0.6, 0.2}, x);
  EXPECT_NE(far_apart, Status::ok);
  EXPECT_EQ(x, (std::array<double, 3>{7, 7, 7}));
  const double nan = std::nan("");
  // a NaN input fails the first check it reaches: here the root's domain (outputs untouched);
  // mechgen eval reports such a row as non_finite before calling the kernel
  EXPECT_EQ(delta::inverse_kinematics(p, {nan, 0.0, 0.05}, q), Status::outside_workspace);
  EXPECT_EQ(delta::inverse_kinematics(p, {0.0, 0.0, HUGE_VAL}, q), Status::non_finite);
  EXPECT_EQ(q, (std::array<double, 3>{7, 7, 7}));
  EXPECT_EQ(delta::closure(p, {nan, 0, 0, 0, 0, 0}, q), Status::non_finite);
}

TEST(PrismaticDeltaKinematics, AnUnreachablePoseLeavesErrnoAlone) {
  // Computing straight through, the kernels take the root of a negative number outside the
  // workspace; their sqrt (mechgen/scalar.hpp) must not set errno there, as <cmath>'s does
  // unless the build says -fno-math-errno (this one does not).
  const std::array<double, 3> far = {0.5, 0.0, 0.05};
  std::array<double, 3> q{}, x{};
  std::array<double, 6> forces{};
  std::array<float, 3> q_f{};
  errno = 0;
  EXPECT_EQ(delta::inverse_kinematics(p, far, q), Status::outside_workspace);
  EXPECT_EQ(delta::inverse_kinematics(delta::Params<float>{}, {0.5f, 0.0f, 0.05f}, q_f), Status::outside_workspace);
  EXPECT_NE(delta::forward_kinematics(p, {0.0, 0.6, 0.2}, x), Status::ok);
  EXPECT_EQ(delta::inverse_dynamics_task(p, cat<9>(vec(far), Vec3::Zero(), Vec3::Zero()), forces),
            Status::outside_workspace);
  EXPECT_EQ(errno, 0) << std::strerror(errno);
}

TEST(PrismaticDeltaKinematics, SingularPosesReturnSingular) {
  // Rods horizontal (z = q_i): with s_B = s_P every leg starts on the Z axis, and at
  // x = l, y = 0 the argument l² − x² − y² of each root is exactly 0 in binary (l = 0.25),
  // so q_i = z and the inverse velocity would divide by z − q_i = 0.
  delta::Params<double> horizontal;
  horizontal.s_B = horizontal.s_P = 0.05;
  horizontal.l = 0.25;
  std::array<double, 3> q{};
  ASSERT_EQ(delta::inverse_kinematics(horizontal, {0.25, 0.0, 0.05}, q), Status::ok);
  EXPECT_EQ(q, (std::array<double, 3>{0.05, 0.05, 0.05}));
  std::array<double, 3> qd{7, 7, 7};
  EXPECT_EQ(delta::inverse_velocity(horizontal, {0.25, 0.0, 0.05, 0.01, 0.0, 0.0}, qd), Status::singular);
  EXPECT_EQ(qd, (std::array<double, 3>{7, 7, 7}));
  // All rods in the base plane: det J_x = 0, and the forward maps report it.
  std::array<double, 9> flat{};
  std::array<double, 3> det{};
  for (int i = 0; i < 3; ++i) flat[i] = 0.1, flat[3 + i] = 0, flat[6 + i] = 0.01;
  flat[5] = 0.1;  // z = q_i: every rod horizontal (not assembled, but the map must not divide by 0)
  ASSERT_EQ(delta::singularity(p, {0.1, 0.1, 0.1, 0, 0, 0.1}, det), Status::ok);
  EXPECT_EQ(det[0], 0.0);
  std::array<double, 3> xd{7, 7, 7};
  EXPECT_EQ(delta::forward_velocity(p, flat, xd), Status::singular);
  EXPECT_EQ(xd, (std::array<double, 3>{7, 7, 7}));
}

TEST(PrismaticDeltaKinematics, FlatCAbiMatchesTheTemplates) {
  for (const ref::State& s : states(100, 8)) {
    const double in[3] = {s.x[0], s.x[1], s.x[2]};
    double out[3];
    ASSERT_EQ(mechgen_prismatic_delta_inverse_kinematics_d(nullptr, in, out), MECHGEN_OK);
    std::array<double, 3> q{};
    ASSERT_EQ(delta::inverse_kinematics(p, arr(s.x), q), Status::ok);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(out[i], q[i]);
    double params[MECHGEN_PRISMATIC_DELTA_N_PARAMS];
    for (int i = 0; i < MECHGEN_PRISMATIC_DELTA_N_PARAMS; ++i) params[i] = mechgen_prismatic_delta_param_defaults[i];
    params[2] = 0.25;  // l
    ref::Params longer;
    longer.l = 0.25;
    Vec3 q_ref;
    ASSERT_TRUE(ref::inverse_kinematics(longer, s.x, q_ref));
    ASSERT_EQ(mechgen_prismatic_delta_inverse_kinematics_d(params, in, out), MECHGEN_OK);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(out[i], q_ref[i], 1e-14);
  }
}

}  // namespace

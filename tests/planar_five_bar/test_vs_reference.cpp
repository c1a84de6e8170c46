// The planar five-bar's emitted kernels (generated/planar_five_bar/) against the independent
// long-double reference (tests/reference/planar_five_bar_reference.hpp): 500 seeded random
// consistent states per kernel family, to 1e-9 relative; the energy balance along a smooth
// motion; statuses outside the workspace.
#include <planar_five_bar/planar_five_bar.hpp>

#include "planar_five_bar_reference.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <random>
#include <vector>

namespace {

namespace fb = mechgen::planar_five_bar;
namespace ref = reference::planar_five_bar;
using mechgen::Status;
using Real = ref::Real;
using Vec2 = ref::Vec2;

const double tolerance = 1e-9;  // relative, to the largest entry of the reference's vector

/// Seeded consistent states: P in the box |x| ≤ 0.12 m, 0.22 m ≤ y ≤ 0.40 m (well inside the
/// elbows-out workspace), rates in a 1 m/s square, accelerations in a 10 m/s² square.
std::vector<ref::State> states(const ref::Params& q, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1, 1), height(0.22, 0.40);
  std::vector<ref::State> result;
  while (static_cast<int>(result.size()) < count) {
    const Vec2 p(0.12 * unit(rng), height(rng));
    const Vec2 pd(unit(rng), unit(rng)), pdd(10 * unit(rng), 10 * unit(rng));
    ref::State s;
    if (ref::state_from_task(q, p, pd, pdd, s)) result.push_back(s);
  }
  return result;
}

/// The kernel's inputs: blocks of two from the state, in the order given, then `extra`.
template <size_t N>
std::array<double, N> pack(std::initializer_list<Vec2> blocks) {
  std::array<double, N> in{};
  size_t at = 0;
  for (const Vec2& b : blocks) in[at] = static_cast<double>(b[0]), in[at + 1] = static_cast<double>(b[1]), at += 2;
  return in;
}

/// Largest |got − want| over the largest |want| (absolute below 1e-300).
template <class A>
double relative(const A& got, size_t from, const Vec2& want) {
  double worst = 0;
  for (int i = 0; i < 2; ++i) worst = std::max(worst, std::fabs(got[from + i] - static_cast<double>(want[i])));
  return worst / std::max(1e-300, static_cast<double>(want.cwiseAbs().maxCoeff()));
}

/// The same for angles, modulo 2π (the kernel's th1 is the reference's minus 2π).
template <class A>
double relative_angle(const A& got, const Vec2& want) {
  double worst = 0;
  for (int i = 0; i < 2; ++i)
    worst = std::max(worst, std::fabs(std::remainder(got[i] - static_cast<double>(want[i]), 2 * M_PI)));
  return worst / static_cast<double>(want.cwiseAbs().maxCoeff());
}

std::array<double, 12> full_input(const ref::State& s) { return pack<12>({s.th, s.p, s.thd, s.pd, s.thdd, s.pdd}); }

/// λ of Γ_i = |P − E_i|² − L_d² from the tensions: the rod pulls P with T_i (E_i − P)/L_d, the
/// constraint force is ∂Γ_i/∂P λ_i = 2 (P − E_i) λ_i, so T_i = −2 L_d λ_i.
Vec2 multipliers(const ref::Params& q, const ref::Forces& f) { return -f.tension / (2 * q.L_d); }

TEST(PlanarFiveBarVsReference, KinematicsOn500States) {
  const ref::Params q;
  const fb::Params<double> p;
  double worst[6] = {0, 0, 0, 0, 0, 0};
  for (const ref::State& s : states(q, 500, 1)) {
    std::array<double, 2> out{};
    ASSERT_EQ(fb::inverse_kinematics(p, pack<2>({s.p}), out), Status::ok);
    worst[0] = std::max(worst[0], relative_angle(out, s.th));
    Vec2 pose;  // the reference's two-circle intersection (the state's P up to rounding)
    ASSERT_TRUE(ref::forward_kinematics(q, s.th, pose));
    ASSERT_EQ(fb::forward_kinematics(p, pack<2>({s.th}), out), Status::ok);
    worst[1] = std::max(worst[1], relative(out, 0, pose));
    ASSERT_EQ(fb::inverse_velocity(p, pack<4>({s.p, s.pd}), out), Status::ok);
    worst[2] = std::max(worst[2], relative(out, 0, s.thd));
    ASSERT_EQ(fb::forward_velocity(p, pack<6>({s.th, s.p, s.thd}), out), Status::ok);
    worst[3] = std::max(worst[3], relative(out, 0, s.pd));
    ASSERT_EQ(fb::inverse_acceleration(p, pack<6>({s.p, s.pd, s.pdd}), out), Status::ok);
    worst[4] = std::max(worst[4], relative(out, 0, s.thdd));
    ASSERT_EQ(fb::forward_acceleration(p, pack<8>({s.th, s.p, s.thd, s.thdd}), out), Status::ok);
    worst[5] = std::max(worst[5], relative(out, 0, s.pdd));
  }
  const char* names[] = {"inverse_kinematics", "forward_kinematics", "inverse_velocity",
                         "forward_velocity", "inverse_acceleration", "forward_acceleration"};
  for (int k = 0; k < 6; ++k) {
    std::printf("%-22s largest relative difference %.2g\n", names[k], worst[k]);
    EXPECT_LE(worst[k], tolerance) << names[k];
  }
}

TEST(PlanarFiveBarVsReference, JacobiansOn500States) {
  const ref::Params q;
  const fb::Params<double> p;
  double worst = 0, worst_det = 0;
  for (const ref::State& s : states(q, 500, 2)) {
    std::array<double, 8> J{};
    ASSERT_EQ(fb::jacobians(p, pack<4>({s.th, s.p}), J), Status::ok);
    const ref::Mat2 Jp = ref::jacobian_p(q, s.th, s.p);
    const Vec2 jt = ref::jacobian_th(q, s.th, s.p);
    const double scale = static_cast<double>(std::max(Jp.cwiseAbs().maxCoeff(), jt.cwiseAbs().maxCoeff()));
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) {
        worst = std::max(worst, std::fabs(J[2 * i + j] - static_cast<double>(Jp(i, j))) / scale);
        worst = std::max(worst, std::fabs(J[4 + 2 * i + j] - (i == j ? static_cast<double>(jt[i]) : 0.0)) / scale);
      }
    std::array<double, 3> det{};
    ASSERT_EQ(fb::singularity(p, pack<4>({s.th, s.p}), det), Status::ok);
    worst_det = std::max({worst_det, std::fabs(det[0] - static_cast<double>(Jp.determinant())) / (scale * scale),
                          std::fabs(det[1] - static_cast<double>(jt[0] * jt[1])) / (scale * scale)});
  }
  std::printf("jacobians largest relative difference %.2g, singularity %.2g\n", worst, worst_det);
  EXPECT_LE(worst, tolerance);
  EXPECT_LE(worst_det, tolerance);
}

TEST(PlanarFiveBarVsReference, DynamicsOn500States) {
  const ref::Params q;
  const fb::Params<double> p;
  double worst[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  for (const ref::State& s : states(q, 500, 3)) {
    const ref::Forces f = ref::inverse_dynamics(q, s);
    const Vec2 lambda = multipliers(q, f);
    std::array<double, 4> out{};
    ASSERT_EQ(fb::inverse_dynamics(p, full_input(s), out), Status::ok);
    worst[0] = std::max(worst[0], relative(out, 0, f.Q));
    worst[1] = std::max(worst[1], relative(out, 2, lambda));
    ASSERT_EQ(fb::inverse_dynamics_task(p, pack<6>({s.p, s.pd, s.pdd}), out), Status::ok);
    worst[2] = std::max({worst[2], relative(out, 0, f.Q), relative(out, 2, lambda)});
    ASSERT_EQ(fb::inverse_dynamics_joint(p, pack<6>({s.th, s.thd, s.thdd}), out), Status::ok);
    worst[3] = std::max({worst[3], relative(out, 0, f.Q), relative(out, 2, lambda)});
    // forward dynamics from the reference's torques: the reference's accelerations back
    ASSERT_EQ(fb::forward_dynamics(p, pack<10>({s.th, s.p, s.thd, s.pd, f.Q}), out), Status::ok);
    worst[4] = std::max({worst[4], relative(out, 0, s.thdd), relative(out, 2, lambda)});
    ASSERT_EQ(fb::forward_dynamics_joint(p, pack<6>({s.th, s.thd, f.Q}), out), Status::ok);
    worst[4] = std::max({worst[4], relative(out, 0, s.thdd), relative(out, 2, lambda)});
    std::array<double, 2> two{};
    ASSERT_EQ(fb::rod_tension(p, pack<6>({s.p, s.pd, s.pdd}), two), Status::ok);
    worst[5] = std::max(worst[5], relative(two, 0, f.tension));
    ASSERT_EQ(fb::static_forces(p, pack<2>({s.p}), two), Status::ok);
    worst[6] = std::max(worst[6], relative(two, 0, ref::static_forces(q, s.p)));
    std::array<double, 2> TU{};
    ASSERT_EQ(fb::energy(p, pack<8>({s.th, s.p, s.thd, s.pd}), TU), Status::ok);
    const Real T = ref::kinetic_energy(q, s), U = ref::potential_energy(q, s);
    worst[7] = std::max(worst[7], static_cast<double>(std::max(std::fabs(TU[0] - T), std::fabs(TU[1] - U)) /
                                                      std::max(std::fabs(T), std::fabs(U))));
    std::array<double, 4> M{};
    ASSERT_EQ(fb::mass_matrix(p, pack<4>({s.th, s.p}), M), Status::ok);
    const ref::Mat2 Mr = ref::reduced_mass_matrix(q, s.th, s.p);
    for (int k = 0; k < 4; ++k)
      worst[8] = std::max(worst[8], std::fabs(M[k] - static_cast<double>(Mr(k / 2, k % 2))) /
                                        static_cast<double>(Mr.cwiseAbs().maxCoeff()));
  }
  const char* names[] = {"inverse_dynamics Q", "inverse_dynamics lambda", "inverse_dynamics_task",
                         "inverse_dynamics_joint", "forward_dynamics(_joint)", "rod_tension",
                         "static_forces", "energy", "mass_matrix"};
  for (int k = 0; k < 9; ++k) {
    std::printf("%-24s largest relative difference %.2g\n", names[k], worst[k]);
    EXPECT_LE(worst[k], tolerance) << names[k];
  }
}

/// Along a smooth task motion the actuators' power Qᵀθ̇ (Q from the emitted inverse_dynamics_task)
/// (and the emitted power) equals d(T + U)/dt from the reference's energies by a fourth-order central difference in t.
TEST(PlanarFiveBarVsReference, EnergyBalanceAlongASmoothMotion) {
  const ref::Params q;
  const fb::Params<double> p;
  // a Lissajous figure about (0, 0.31): p(t) = c + (A sin ωx t, B sin ωy t)
  const Real A = 0.1L, B = 0.07L, wx = 3, wy = 4;
  auto state_at = [&](Real t, ref::State& s) {
    const Vec2 pos(A * std::sin(wx * t), 0.31L + B * std::sin(wy * t));
    const Vec2 vel(A * wx * std::cos(wx * t), B * wy * std::cos(wy * t));
    const Vec2 acc(-A * wx * wx * std::sin(wx * t), -B * wy * wy * std::sin(wy * t));
    return ref::state_from_task(q, pos, vel, acc, s);
  };
  auto energy = [&](Real t) {
    ref::State s;
    EXPECT_TRUE(state_at(t, s));
    return ref::kinetic_energy(q, s) + ref::potential_energy(q, s);
  };
  double peak = 0, worst = 0;
  const Real h = 1e-4L;
  for (int k = 0; k <= 2000; ++k) {
    const Real t = Real(k) * 2 * ref::pi() / 2000;
    ref::State s;
    ASSERT_TRUE(state_at(t, s));
    std::array<double, 4> out{};
    ASSERT_EQ(fb::inverse_dynamics_task(p, pack<6>({s.p, s.pd, s.pdd}), out), Status::ok);
    std::array<double, 1> power{};
    ASSERT_EQ(fb::power(p, full_input(s), power), Status::ok);  // P = Qᵀθ̇ from the full state
    const double qthd = out[0] * static_cast<double>(s.thd[0]) + out[1] * static_cast<double>(s.thd[1]);
    EXPECT_LE(std::fabs(power[0] - qthd), 1e-12 * std::max(1.0, std::fabs(qthd)));
    const Real dE = (-energy(t + 2 * h) + 8 * energy(t + h) - 8 * energy(t - h) + energy(t - 2 * h)) / (12 * h);
    peak = std::max(peak, std::fabs(qthd));
    worst = std::max(worst, std::fabs(qthd - static_cast<double>(dE)));
  }
  std::printf("peak power %.4g W, largest |Qᵀθ̇ − d(T+U)/dt| %.3g W (%.2g of peak)\n", peak, worst, worst / peak);
  EXPECT_GT(peak, 0.1);
  EXPECT_LE(worst, 1e-8 * peak);
}

TEST(PlanarFiveBarVsReference, UnreachablePosesAreOutsideTheWorkspace) {
  const ref::Params q;
  const fb::Params<double> p;
  // too far from a pivot (reach L_p + L_d = 0.5 m), too near one (L_d − L_p = 0.1 m), aside
  for (const Vec2& pose : {Vec2(0, 0.6L), Vec2(-0.1L, 0.05L), Vec2(0.12L, -0.03L), Vec2(0.7L, 0.1L)}) {
    Vec2 th;
    ASSERT_FALSE(ref::inverse_kinematics(q, pose, th)) << pose.transpose();
    std::array<double, 2> out{1, 2};
    EXPECT_EQ(fb::inverse_kinematics(p, pack<2>({pose}), out), Status::outside_workspace) << pose.transpose();
    EXPECT_EQ(out, (std::array<double, 2>{1, 2})) << "outputs are written only on ok";
    EXPECT_EQ(fb::static_forces(p, pack<2>({pose}), out), Status::outside_workspace);
    std::array<double, 4> forces{};
    EXPECT_EQ(fb::inverse_dynamics_task(p, pack<6>({pose, Vec2::Zero(), Vec2::Zero()}), forces),
              Status::outside_workspace);
  }
  // cranks pointing away from each other (th1 = π + 0.3, th2 = −0.3): with distal links of
  // 0.25 m the elbows, 0.58 m apart, are more than 2 L_d from each other
  ref::Params short_q;
  short_q.L_d = 0.25L;
  fb::Params<double> short_p;
  short_p.L_d = 0.25;
  const Vec2 apart(ref::pi() + 0.3L, -0.3L);
  Vec2 pose;
  ASSERT_FALSE(ref::forward_kinematics(short_q, apart, pose));
  std::array<double, 2> out{};
  EXPECT_EQ(fb::forward_kinematics(short_p, pack<2>({apart}), out), Status::outside_workspace);
  std::array<double, 4> forces{};
  EXPECT_EQ(fb::inverse_dynamics_joint(short_p, pack<6>({apart, Vec2::Zero(), Vec2::Zero()}), forces),
            Status::outside_workspace);
}

}  // namespace

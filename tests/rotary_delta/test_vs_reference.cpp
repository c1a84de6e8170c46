// The rotary delta's emitted kernels (generated/rotary_delta/) against the independent
// long-double reference (tests/reference/rotary_delta_reference.hpp): check_ tier on 500
// seeded random consistent states per kernel family, to 1e-9 relative; the energy balance along
// a smooth motion; statuses outside the workspace.
#include <rotary_delta/rotary_delta.hpp>

#include "rotary_delta_reference.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace {

namespace rd = mechgen::rotary_delta;
namespace ref = reference::rotary_delta;
using mechgen::Status;
using Real = ref::Real;
using Vec3 = ref::Vec3;

const double tolerance = 1e-9;  // relative, to the largest entry of the reference's vector

/// Seeded consistent states: the platform centre in a cylinder of radius 0.25 m from z = −0.95 m
/// to −0.6 m (well inside the workspace), rates in a 1 m/s cube, accelerations in a 10 m/s² cube.
std::vector<ref::State> states(const ref::Params& q, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1, 1), height(-0.95, -0.6);
  std::vector<ref::State> result;
  while (static_cast<int>(result.size()) < count) {
    const double r = 0.25 * std::sqrt(0.5 * (unit(rng) + 1)), phi = M_PI * unit(rng);
    const Vec3 p(r * std::cos(phi), r * std::sin(phi), height(rng));
    const Vec3 pd(unit(rng), unit(rng), unit(rng)), pdd(10 * unit(rng), 10 * unit(rng), 10 * unit(rng));
    ref::State s;
    if (ref::state_from_task(q, p, pd, pdd, s)) result.push_back(s);
  }
  return result;
}

template <size_t N>
void put(std::array<double, N>& in, size_t at, const Vec3& v) {
  for (int i = 0; i < 3; ++i) in[at + i] = static_cast<double>(v[i]);
}

/// The kernel's inputs: blocks of three from the state, in the order given.
template <size_t N>
std::array<double, N> pack(std::initializer_list<Vec3> blocks) {
  std::array<double, N> in{};
  size_t at = 0;
  for (const Vec3& b : blocks) put(in, at, b), at += 3;
  return in;
}

/// Largest |got − want| over the largest |want| (absolute below 1e-300).
template <class A>
double relative(const A& got, size_t from, const Vec3& want) {
  double worst = 0;
  for (int i = 0; i < 3; ++i) worst = std::max(worst, std::fabs(got[from + i] - static_cast<double>(want[i])));
  return worst / std::max(1e-300, static_cast<double>(want.cwiseAbs().maxCoeff()));
}

std::array<double, 18> full_input(const ref::State& s) {
  return pack<18>({s.th, s.p, s.thd, s.pd, s.thdd, s.pdd});
}

TEST(RotaryDeltaVsReference, KinematicsOn500States) {
  const ref::Params q;
  const rd::Params<double> p;
  double worst[6] = {0, 0, 0, 0, 0, 0};
  for (const ref::State& s : states(q, 500, 1)) {
    std::array<double, 3> out{};
    ASSERT_EQ(rd::inverse_kinematics(p, pack<3>({s.p}), out), Status::ok);
    worst[0] = std::max(worst[0], relative(out, 0, s.th));
    ASSERT_EQ(rd::forward_kinematics(p, pack<3>({s.th}), out), Status::ok);
    worst[1] = std::max(worst[1], relative(out, 0, s.p));
    ASSERT_EQ(rd::inverse_velocity(p, pack<6>({s.p, s.pd}), out), Status::ok);
    worst[2] = std::max(worst[2], relative(out, 0, s.thd));
    ASSERT_EQ(rd::forward_velocity(p, pack<9>({s.th, s.p, s.thd}), out), Status::ok);
    worst[3] = std::max(worst[3], relative(out, 0, s.pd));
    ASSERT_EQ(rd::inverse_acceleration(p, pack<9>({s.p, s.pd, s.pdd}), out), Status::ok);
    worst[4] = std::max(worst[4], relative(out, 0, s.thdd));
    ASSERT_EQ(rd::forward_acceleration(p, pack<12>({s.th, s.p, s.thd, s.thdd}), out), Status::ok);
    worst[5] = std::max(worst[5], relative(out, 0, s.pdd));
  }
  const char* names[] = {"inverse_kinematics", "forward_kinematics", "inverse_velocity",
                         "forward_velocity", "inverse_acceleration", "forward_acceleration"};
  for (int k = 0; k < 6; ++k) {
    std::printf("%-22s largest relative difference %.2g\n", names[k], worst[k]);
    EXPECT_LE(worst[k], tolerance) << names[k];
  }
}

TEST(RotaryDeltaVsReference, JacobiansOn500States) {
  const ref::Params q;
  const rd::Params<double> p;
  double worst = 0;
  for (const ref::State& s : states(q, 500, 2)) {
    std::array<double, 18> J{};
    ASSERT_EQ(rd::jacobians(p, pack<6>({s.th, s.p}), J), Status::ok);
    const ref::Mat3 Jp = ref::jacobian_p(q, s.th, s.p);
    const Vec3 jt = ref::jacobian_th(q, s.th, s.p);
    const double scale = static_cast<double>(std::max(Jp.cwiseAbs().maxCoeff(), jt.cwiseAbs().maxCoeff()));
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        worst = std::max(worst, std::fabs(J[3 * i + j] - static_cast<double>(Jp(i, j))) / scale);
        worst = std::max(worst, std::fabs(J[9 + 3 * i + j] - (i == j ? static_cast<double>(jt[i]) : 0.0)) / scale);
      }
  }
  std::printf("jacobians largest relative difference %.2g\n", worst);
  EXPECT_LE(worst, tolerance);
}

TEST(RotaryDeltaVsReference, DynamicsOn500States) {
  const ref::Params q;
  const rd::Params<double> p;
  double worst[7] = {0, 0, 0, 0, 0, 0, 0};
  for (const ref::State& s : states(q, 500, 3)) {
    const ref::Forces f = ref::inverse_dynamics(q, s);
    const Vec3 lambda = -f.tension / (2 * q.L_b);  // tension = −2 L λ (Γ = |b − a|² − L²)
    std::array<double, 6> out{};
    ASSERT_EQ(rd::inverse_dynamics(p, full_input(s), out), Status::ok);
    worst[0] = std::max({worst[0], relative(out, 0, f.Q)});
    worst[1] = std::max({worst[1], relative(out, 3, lambda)});
    ASSERT_EQ(rd::inverse_dynamics_task(p, pack<9>({s.p, s.pd, s.pdd}), out), Status::ok);
    worst[2] = std::max({worst[2], relative(out, 0, f.Q), relative(out, 3, lambda)});
    ASSERT_EQ(rd::inverse_dynamics_joint(p, pack<9>({s.th, s.thd, s.thdd}), out), Status::ok);
    worst[3] = std::max({worst[3], relative(out, 0, f.Q), relative(out, 3, lambda)});
    std::array<double, 3> three{};
    ASSERT_EQ(rd::rod_tension(p, pack<9>({s.p, s.pd, s.pdd}), three), Status::ok);
    worst[4] = std::max(worst[4], relative(three, 0, f.tension));
    ASSERT_EQ(rd::static_forces(p, pack<3>({s.p}), three), Status::ok);
    worst[5] = std::max(worst[5], relative(three, 0, ref::static_forces(q, s.p)));
    std::array<double, 2> TU{};
    ASSERT_EQ(rd::energy(p, pack<12>({s.th, s.p, s.thd, s.pd}), TU), Status::ok);
    const Real T = ref::kinetic_energy(q, s), U = ref::potential_energy(q, s);
    worst[6] = std::max(worst[6], static_cast<double>(std::max(std::fabs(TU[0] - T), std::fabs(TU[1] - U)) /
                                                      std::max(std::fabs(T), std::fabs(U))));
  }
  const char* names[] = {"inverse_dynamics Q", "inverse_dynamics lambda", "inverse_dynamics_task",
                         "inverse_dynamics_joint", "rod_tension", "static_forces", "energy"};
  for (int k = 0; k < 7; ++k) {
    std::printf("%-24s largest relative difference %.2g\n", names[k], worst[k]);
    EXPECT_LE(worst[k], tolerance) << names[k];
  }
}

/// Along a smooth task motion the actuators' power Qᵀθ̇ (Q from the emitted inverse_dynamics_task)
/// equals d(T + U)/dt from the reference's energies by a fourth-order central difference in t.
TEST(RotaryDeltaVsReference, EnergyBalanceAlongASmoothMotion) {
  const ref::Params q;
  const rd::Params<double> p;
  // a Lissajous figure about (0, 0, −0.8): p(t) = c + (A sin ωx t, A sin ωy t, A_z sin ωz t)
  const Real A = 0.2L, Az = 0.12L, wx = 3, wy = 4, wz = 5;
  auto state_at = [&](Real t, ref::State& s) {
    const Vec3 pos(A * std::sin(wx * t), A * std::sin(wy * t), -0.8L + Az * std::sin(wz * t));
    const Vec3 vel(A * wx * std::cos(wx * t), A * wy * std::cos(wy * t), Az * wz * std::cos(wz * t));
    const Vec3 acc(-A * wx * wx * std::sin(wx * t), -A * wy * wy * std::sin(wy * t), -Az * wz * wz * std::sin(wz * t));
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
    std::array<double, 6> out{};
    ASSERT_EQ(rd::inverse_dynamics_task(p, pack<9>({s.p, s.pd, s.pdd}), out), Status::ok);
    double power = 0;
    for (int i = 0; i < 3; ++i) power += out[i] * static_cast<double>(s.thd[i]);
    const Real dE = (-energy(t + 2 * h) + 8 * energy(t + h) - 8 * energy(t - h) + energy(t - 2 * h)) / (12 * h);
    peak = std::max(peak, std::fabs(power));
    worst = std::max(worst, std::fabs(power - static_cast<double>(dE)));
  }
  std::printf("peak power %.4g W, largest |Qᵀθ̇ − d(T+U)/dt| %.3g W (%.2g of peak)\n", peak, worst, worst / peak);
  EXPECT_GT(peak, 1.0);
  EXPECT_LE(worst, 1e-8 * peak);
}

TEST(RotaryDeltaVsReference, UnreachablePosesAreOutsideTheWorkspace) {
  const ref::Params q;
  const rd::Params<double> p;
  // too far (every leg's reach is L_a + L_b = 1.1 m), too near the base (L_b − L_a = 0.5 m), aside
  for (const Vec3& pose : {Vec3(0, 0, -1.2L), Vec3(0, 0, -0.3L), Vec3(0.9L, 0, -0.5L), Vec3(0, -0.9L, -0.7L)}) {
    Vec3 th;
    ASSERT_FALSE(ref::inverse_kinematics(q, pose, th)) << pose.transpose();
    std::array<double, 3> out{1, 2, 3};
    EXPECT_EQ(rd::inverse_kinematics(p, pack<3>({pose}), out), Status::outside_workspace) << pose.transpose();
    EXPECT_EQ(out, (std::array<double, 3>{1, 2, 3})) << "outputs are written only on ok";
    EXPECT_EQ(rd::static_forces(p, pack<3>({pose}), out), Status::outside_workspace);
    std::array<double, 6> forces{};
    EXPECT_EQ(rd::inverse_dynamics_task(p, pack<9>({pose, Vec3::Zero(), Vec3::Zero()}), forces),
              Status::outside_workspace);
  }
  // with the default geometry every set of shoulder angles assembles (the shifted elbows' circle
  // is at most 0.5 m wide, the forearms 0.8 m long); with forearms of 0.2 m and the arms
  // horizontal the three spheres (0.45 m from the axis) do not meet
  ref::Params short_q;
  short_q.L_b = 0.2L;
  rd::Params<double> short_p;
  short_p.L_b = 0.2;
  Vec3 pose;
  ASSERT_FALSE(ref::forward_kinematics(short_q, Vec3::Zero(), pose));
  std::array<double, 3> out{};
  EXPECT_EQ(rd::forward_kinematics(short_p, pack<3>({Vec3::Zero()}), out), Status::outside_workspace);
}

}  // namespace

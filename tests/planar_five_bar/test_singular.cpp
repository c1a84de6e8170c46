// The planar five-bar at its singularities, where the kernels must return `singular` rather
// than huge numbers with `ok`.
//
// Direct-kinematics (type 2) singularity: both distal links on one line through P. With the
// test's geometry d = L_p = L_d = 1/4 m (dyadic) and both cranks at θ = π/2 (sin = 1 exactly in
// double) the elbows are (∓1/4 + ε, 1/4) and P = (ε, 1/4) lies between them on the line y = 1/4:
// the y column of Γ_dep = 2 (P − E_i)ᵀ is exactly zero, so det Γ_dep = 0 in double.
//
// Inverse-kinematics (type 1) singularity: leg 1 fully stretched. With d = 1/8, L_p = 1/4,
// L_d = 1/2 and P = (5/8, 0), L_p + L_d to the right of the left pivot, B_1 = −2 L_p y = 0 and
// −C_1/√(A_1² + B_1²) = −1 exactly; the crank and its distal link are aligned along +X. (Leg 1
// stretched straight up would put P out of leg 2's reach.)
#include <planar_five_bar/planar_five_bar.hpp>

#include "planar_five_bar_reference.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>

namespace {

namespace fb = mechgen::planar_five_bar;
namespace ref = reference::planar_five_bar;
using mechgen::Status;

TEST(PlanarFiveBarSingular, ForceKernelsReturnSingularWhereTheDistalLinksAreAligned) {
  fb::Params<double> p;
  p.d = 0.25, p.L_p = 0.25, p.L_d = 0.25;
  ref::Params q;
  q.d = 0.25L, q.L_p = 0.25L, q.L_d = 0.25L;
  const double th = M_PI_2, x = p.L_p * std::cos(th), y = p.L_p * std::sin(th);
  const std::array<double, 4> pose{th, th, x, y};
  // assembled, and singular: the reference's ∂Γ/∂P has a zero column
  std::array<double, 2> gamma{};
  ASSERT_EQ(fb::closure(p, pose, gamma), Status::ok);
  for (const double g : gamma) EXPECT_LE(std::fabs(g), 1e-15);
  const ref::Mat2 Jp = ref::jacobian_p(q, ref::Vec2(th, th), ref::Vec2(x, y));
  EXPECT_LE(std::fabs(static_cast<double>(Jp.determinant())), 1e-16);
  std::array<double, 3> det{1, 1, 1};
  ASSERT_EQ(fb::singularity(p, pose, det), Status::ok);
  EXPECT_EQ(det[0], 0.0) << "det Γ_dep";

  std::array<double, 12> full{th, th, x, y};  // at rest
  std::array<double, 4> out{};
  EXPECT_EQ(fb::inverse_dynamics(p, full, out), Status::singular);
  std::array<double, 10> with_forces{th, th, x, y};
  EXPECT_EQ(fb::forward_dynamics(p, with_forces, out), Status::singular);
  std::array<double, 4> M{};
  EXPECT_EQ(fb::mass_matrix(p, pose, M), Status::singular);
  std::array<double, 6> rates{th, th, x, y, 0.1, 0};
  std::array<double, 2> pd{};
  EXPECT_EQ(fb::forward_velocity(p, rates, pd), Status::singular);
  std::array<double, 1> power{};
  EXPECT_EQ(fb::power(p, full, power), Status::singular);
  // through the direct kinematics the elbows are 2 L_d apart: the two circles touch
  std::array<double, 6> joint{th, th, 0, 0, 0, 0};
  const Status s_joint = fb::inverse_dynamics_joint(p, joint, out);
  const Status s_fdj = fb::forward_dynamics_joint(p, joint, out);
  // through the inverse kinematics (P → θ, then Γ_dep at the reconstructed pose)
  std::array<double, 2> task_pose{x, y}, two{};
  const Status s_static = fb::static_forces(p, task_pose, two);
  std::array<double, 6> task{x, y, 0, 0, 0, 0};
  const Status s_task = fb::inverse_dynamics_task(p, task, out);
  const Status s_rod = fb::rod_tension(p, task, two);
  std::printf("at the type-2 singularity: inverse_dynamics_joint %s, forward_dynamics_joint %s, static_forces %s, "
              "inverse_dynamics_task %s, rod_tension %s\n",
              mechgen::to_string(s_joint), mechgen::to_string(s_fdj), mechgen::to_string(s_static),
              mechgen::to_string(s_task), mechgen::to_string(s_rod));
  for (const Status s : {s_joint, s_fdj, s_static, s_task, s_rod}) EXPECT_NE(s, Status::ok);
}

// Issue 12, "singularity for any size": the inverse kinematics returns th1 = −2π (rounded),
// whose sine is 2.4e-16, not 0, so ∂Γ_1/∂θ_1 is a few units of rounding instead of exactly zero;
// with exact-zero checks inverse_dynamics_task returned ok with Q1 ≈ −1.0e12 N m
// (inverse_velocity ok, θ̇_1 = 0.1333). The pivot over its closure row is far below √ε: `singular`.
TEST(PlanarFiveBarSingular, TaskKernelsReturnSingularWhereALegIsStretched) {
  fb::Params<double> p;
  p.d = 0.125, p.L_p = 0.25, p.L_d = 0.5;
  const std::array<double, 2> pose{0.625, 0};
  std::array<double, 2> th{};
  const Status s_ik = fb::inverse_kinematics(p, pose, th);
  std::array<double, 4> rates{0.625, 0, 0, 0.1};
  std::array<double, 2> thd{};
  const Status s_vel = fb::inverse_velocity(p, rates, thd);
  std::array<double, 6> task{0.625, 0, 0, 0.1, 0, 0};
  std::array<double, 4> out{};
  const Status s_task = fb::inverse_dynamics_task(p, task, out);
  std::array<double, 2> two{};
  const Status s_static = fb::static_forces(p, pose, two);
  std::printf("leg 1 stretched: inverse_kinematics %s (th1 = %.17g), inverse_velocity %s, inverse_dynamics_task %s, "
              "static_forces %s\n",
              mechgen::to_string(s_ik), th[0], mechgen::to_string(s_vel), mechgen::to_string(s_task),
              mechgen::to_string(s_static));
  EXPECT_EQ(s_ik, Status::ok);  // the stretched leg is reachable: acos(−1) = π
  EXPECT_EQ(s_vel, Status::singular) << "θ̇_1 = " << thd[0];
  EXPECT_EQ(s_task, Status::singular) << "Q1 = " << out[0];
}

}  // namespace

namespace {

// Issue 14: the status priority, outside_workspace before singular before non_finite, whatever
// the order of the checks in the kernel. With the pivots 1 m apart (d = 0.5) and P on the left
// pivot, leg 1's √(A² + B²) is exactly 0 (a divisor: singular) and P is out of leg 2's reach
// (L_p + L_d = 0.5 m < 1 m: outside_workspace). The state is both, and the status is
// outside_workspace; leg 1's acos argument, 0/0, is the singular division's NaN and does not
// count as outside (a state with only that is singular, below).
TEST(PlanarFiveBarStatusPriority, OutsideTheWorkspaceComesBeforeSingular) {
  fb::Params<double> p;
  p.d = 0.5;
  ASSERT_LT(p.L_p + p.L_d, 2 * p.d);
  std::array<double, 2> th{7, 7};
  EXPECT_EQ(fb::inverse_kinematics(p, {-p.d, 0}, th), Status::outside_workspace);
  std::array<double, 2> thd{7, 7};
  EXPECT_EQ(fb::inverse_velocity(p, {-p.d, 0, 0.1, 0}, thd), Status::outside_workspace);
  std::array<double, 4> out{};
  EXPECT_EQ(fb::inverse_dynamics_task(p, {-p.d, 0, 0, 0.1, 0, 0}, out), Status::outside_workspace);
  EXPECT_EQ(th, (std::array<double, 2>{7, 7}));
  EXPECT_EQ(thd, (std::array<double, 2>{7, 7}));
  // the default pivots, 0.2 m apart: P on the left pivot is within leg 2's reach, and only singular
  const fb::Params<double> near;
  EXPECT_EQ(fb::inverse_kinematics(near, {-near.d, 0}, th), Status::singular);
}

}  // namespace

// The rotary delta at a direct-kinematics (type 2) singularity: with R_b − r_p − L_a = 0 and
// legs 1 and 2 at θ = π (cos π = −1 exactly in double), both shifted elbows E_i − r_p u_i are the
// point (0, 0, −L_a sin θ), so for any platform centre at distance L_b from it the forearms 1
// and 2 are parallel and Γ_dep = ∂Γ/∂p has two parallel rows. With dyadic lengths the kernels'
// det Γ_dep comes out exactly zero for the direction below, and every kernel that solves with
// Γ_dep must return `singular`.
#include <rotary_delta/rotary_delta.hpp>

#include "rotary_delta_reference.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace {

namespace rd = mechgen::rotary_delta;
namespace ref = reference::rotary_delta;
using mechgen::Status;
using Vec3 = ref::Vec3;

struct SingularPose {
  ref::Params q;
  rd::Params<double> p;
  std::array<double, 6> pose{};  // th1 th2 th3 x y z
};

/// Legs 1 and 2 at θ = π, the platform L_b from their common shifted elbow along `direction`,
/// leg 3 from the reference's inverse kinematics.
SingularPose singular_pose(const Vec3& direction) {
  SingularPose s;
  s.q.R_b = 0.375L, s.q.r_p = 0.125L, s.q.L_a = 0.25L;  // R_b − r_p − L_a = 0, exactly
  s.p.R_b = 0.375, s.p.r_p = 0.125, s.p.L_a = 0.25;
  const double pi = M_PI;
  const Vec3 centre(0, 0, -s.q.L_a * std::sin(static_cast<ref::Real>(pi)));
  const Vec3 platform = centre + s.q.L_b * direction.normalized();
  Vec3 th;
  EXPECT_TRUE(ref::inverse_kinematics(s.q, platform, th));
  s.pose = {pi, pi, static_cast<double>(th[2]), static_cast<double>(platform[0]), static_cast<double>(platform[1]),
            static_cast<double>(platform[2])};
  return s;
}

TEST(RotaryDeltaSingular, ForceKernelsReturnSingularWhereTwoForearmsAreParallel) {
  const SingularPose s = singular_pose(Vec3(0.25L, 0, -1));
  // the pose is assembled, and it is singular: the reference's ∂Γ/∂p has two parallel rows
  std::array<double, 3> gamma{};
  ASSERT_EQ(rd::closure(s.p, s.pose, gamma), Status::ok);
  for (const double g : gamma) EXPECT_LE(std::fabs(g), 1e-15);
  const ref::Mat3 Jp = ref::jacobian_p(s.q, Vec3(s.pose[0], s.pose[1], s.pose[2]), Vec3(s.pose[3], s.pose[4], s.pose[5]));
  EXPECT_LE(std::fabs(static_cast<double>(Jp.row(0).cross(Jp.row(1)).norm())), 1e-15);
  std::array<double, 3> det{1, 1, 1};
  ASSERT_EQ(rd::singularity(s.p, s.pose, det), Status::ok);
  EXPECT_EQ(det[0], 0.0) << "det Γ_dep";

  std::array<double, 18> full{};  // at rest
  for (int i = 0; i < 6; ++i) full[i] = s.pose[i];
  std::array<double, 6> out{};
  EXPECT_EQ(rd::inverse_dynamics(s.p, full, out), Status::singular);
  std::array<double, 15> with_forces{};
  for (int i = 0; i < 6; ++i) with_forces[i] = s.pose[i];
  EXPECT_EQ(rd::forward_dynamics(s.p, with_forces, out), Status::singular);
  std::array<double, 9> joint{s.pose[0], s.pose[1], s.pose[2], 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(rd::inverse_dynamics_joint(s.p, joint, out), Status::singular);
  std::array<double, 9> M{};
  EXPECT_EQ(rd::mass_matrix(s.p, s.pose, M), Status::singular);
  std::array<double, 9> rates{s.pose[0], s.pose[1], s.pose[2], s.pose[3], s.pose[4], s.pose[5], 0.1, 0, 0};
  std::array<double, 3> pd{};
  EXPECT_EQ(rd::forward_velocity(s.p, rates, pd), Status::singular);
}

// Issue 12, "singularity for any size": a few units of rounding away from the same singularity
// (another direction, det Γ_dep ≈ 1.4e-16 instead of 0) inverse_dynamics returned ok with
// Q ≈ 4e15 N m and λ ≈ 1e16 while the kernels tested divisors for exact zero only; Hadamard's
// ratio is far below the threshold √ε (docs/architecture.md): `singular`.
TEST(RotaryDeltaSingular, ForceKernelsReturnSingularNextToTheSingularity) {
  const SingularPose s = singular_pose(Vec3(0.5L, 0, -1));
  std::array<double, 18> full{};
  for (int i = 0; i < 6; ++i) full[i] = s.pose[i];
  std::array<double, 6> out{};
  EXPECT_EQ(rd::inverse_dynamics(s.p, full, out), Status::singular) << "Q1 = " << out[0];
}

}  // namespace

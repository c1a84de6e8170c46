// The Gough–Stewart platform's direct kinematics from the leg lengths alone (no warm start: the
// kernel starts from home) over 1000 random poses within ±0.4 m and ±1.2 rad of home. A pose
// whose lengths the kernel maps to another pose while saying `ok` is a wrong assembly; the test
// counts those and every other status, and fails on any wrong assembly returned as `ok`.
#include <gough_stewart/forward_kinematics.hpp>
#include <gough_stewart/inverse_kinematics.hpp>
#include <mechgen/status.h>

#include "gough_stewart_reference.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>

namespace {

namespace gs = mechgen::gough_stewart;
namespace ref = reference::gough_stewart;
using mechgen::Status;
using ref::Vec6;

/// What the cold forward kinematics does over 1000 random poses near home.
struct Counts {
  int right = 0;                ///< ok, and the true pose
  int another_pose = 0;         ///< ok, but another pose with the same leg lengths
  int truth_in_home_mode = 0;   ///< ... of which the true pose is in home's mode
  int ok_in_other_mode = 0;     ///< ok with det J of the other sign than home's
  int truth_in_other_mode = 0;  ///< poses whose det J has the other sign than home's
  int refused_in_home_mode = 0;  ///< not ok, with the truth in home's mode
  std::map<int, int> statuses;
};

const Counts& cold_start_counts() {
  static const Counts counts = [] {
    const ref::Params rp;
    const gs::Params<double> p;
    std::mt19937 rng(12);
    std::uniform_real_distribution<double> offset(-0.4, 0.4), angle(-1.2, 1.2);
    const double det_home = ref::jacobian(rp, ref::home()).determinant();
    Counts c;
    for (int i = 0; i < 1000; ++i) {
      Vec6 pose = ref::home();
      for (int k = 0; k < 3; ++k) pose[k] += offset(rng), pose[3 + k] += angle(rng);
      const bool truth_in_home_mode = ref::jacobian(rp, pose).determinant() * det_home > 0;
      if (!truth_in_home_mode) ++c.truth_in_other_mode;
      std::array<double, 6> truth{}, lengths{}, solved{};
      for (int k = 0; k < 6; ++k) truth[k] = pose[k];
      if (gs::inverse_kinematics(p, truth, lengths) != Status::ok) ADD_FAILURE() << "inverse kinematics";
      const Status s = gs::forward_kinematics(p, lengths, solved);
      ++c.statuses[static_cast<int>(s)];
      if (s != Status::ok) {
        if (truth_in_home_mode) ++c.refused_in_home_mode;
        continue;
      }
      double error = 0;
      for (int k = 0; k < 6; ++k) error = std::max(error, std::fabs(solved[k] - truth[k]));
      if (error < 1e-8) {
        ++c.right;
        continue;
      }
      ++c.another_pose;
      if (truth_in_home_mode) ++c.truth_in_home_mode;
      Vec6 got;
      for (int k = 0; k < 6; ++k) got[k] = solved[k];
      if (ref::jacobian(rp, got).determinant() * det_home <= 0) ++c.ok_in_other_mode;
    }
    std::printf("1000 poses within 0.4 m, 1.2 rad of home (%d of them in the other mode than home's): ok and right %d, "
                "ok but another pose %d (%d of them with the truth in home's mode), ok in the other mode %d; statuses:",
                c.truth_in_other_mode, c.right, c.another_pose, c.truth_in_home_mode, c.ok_in_other_mode);
    for (const auto& [status, count] : c.statuses) std::printf(" %s %d", mechgen_status_string(status), count);
    std::printf(" (not ok with the truth in home's mode: %d)\n", c.refused_in_home_mode);
    return c;
  }();
  return counts;
}

/// What the kernel guarantees: `ok` only in home's assembly mode (the sign of det Γ_dep). Where
/// the true pose is in the other mode, the leg lengths have a solution in home's too, and that is
/// the one the kernel returns.
TEST(GoughStewartAssemblyMode, ColdForwardKinematicsReturnsOkOnlyInHomesMode) {
  const Counts& c = cold_start_counts();
  EXPECT_EQ(c.ok_in_other_mode, 0);
  EXPECT_GT(c.right, 700);
}

// Issue 12: no pose of home's mode comes back as another solution with `ok`. The sign of
// det Γ_dep tells two modes apart, not the up to 40 assemblies of a Gough–Stewart platform;
// what keeps the cold start on home's branch is the continuation from home (a solution far
// from the start is trusted only when Newton converged monotonically) and the ambiguity check
// (runtime/mechgen/newton.hpp, solve_in_home_assembly). Poses where the kernel cannot be sure
// come back as not_converged or wrong_assembly, counted in the line printed above.
TEST(GoughStewartAssemblyMode, ColdForwardKinematicsNeverReturnsAnotherPoseOfHomesModeAsOk) {
  EXPECT_EQ(cold_start_counts().truth_in_home_mode, 0);
}

}  // namespace

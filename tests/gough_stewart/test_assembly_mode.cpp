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

TEST(GoughStewartAssemblyMode, DISABLED_ColdForwardKinematicsNeverReturnsAWrongAssemblyAsOk) {
  const ref::Params rp;
  const gs::Params<double> p;
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> offset(-0.4, 0.4), angle(-1.2, 1.2);
  int right = 0, wrong_ok = 0, other_sign = 0;
  std::map<int, int> statuses;
  for (int i = 0; i < 1000; ++i) {
    Vec6 pose = ref::home();
    for (int k = 0; k < 3; ++k) pose[k] += offset(rng), pose[3 + k] += angle(rng);
    const double det = ref::jacobian(rp, pose).determinant(), det_home = ref::jacobian(rp, ref::home()).determinant();
    if (det * det_home < 0) ++other_sign;
    std::array<double, 6> truth{}, lengths{}, solved{};
    for (int k = 0; k < 6; ++k) truth[k] = pose[k];
    ASSERT_EQ(gs::inverse_kinematics(p, truth, lengths), Status::ok);
    const Status s = gs::forward_kinematics(p, lengths, solved);
    ++statuses[static_cast<int>(s)];
    if (s != Status::ok) continue;
    double error = 0;
    for (int k = 0; k < 6; ++k) error = std::max(error, std::fabs(solved[k] - truth[k]));
    (error < 1e-8 ? right : wrong_ok)++;
  }
  std::printf("1000 poses (%d with det J of the other sign than home's): ok and right %d, ok but another pose %d;",
              other_sign, right, wrong_ok);
  for (const auto& [status, count] : statuses) std::printf(" %s %d", mechgen_status_string(status), count);
  std::printf("\n");
  EXPECT_EQ(wrong_ok, 0);
}

}  // namespace

// calibration/levenberg_marquardt.hpp with providers written here by hand: an exponential fitted
// exactly, Rosenbrock's valley, a straight line through noisy points (against the closed-form
// least squares and its textbook standard errors), a rank-deficient fit, a provider that fails.
#include "levenberg_marquardt.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

using mechgen::calibration::FitResult;
using mechgen::calibration::levenberg_marquardt;
using mechgen::calibration::ResidualProvider;

TEST(LevenbergMarquardt, FitsAnExponentialExactly) {
  // y = a e^(−b t) + c at 20 points, from a far start
  const double a = 2.5, b = 0.7, c = -0.3;
  const ResidualProvider provider = [&](const Eigen::VectorXd& p, Eigen::VectorXd& r, Eigen::MatrixXd& J, std::string&) {
    r.resize(20);
    J.resize(20, 3);
    for (int k = 0; k < 20; ++k) {
      const double t = 0.25 * k, e = std::exp(-p[1] * t);
      r[k] = p[0] * e + p[2] - (a * std::exp(-b * t) + c);
      J(k, 0) = e;
      J(k, 1) = -p[0] * t * e;
      J(k, 2) = 1;
    }
    return true;
  };
  const FitResult fit = levenberg_marquardt(provider, Eigen::Vector3d(1, 2, 0));
  ASSERT_TRUE(fit.converged) << fit.why_not;
  EXPECT_NEAR(fit.parameters[0], a, 1e-12);
  EXPECT_NEAR(fit.parameters[1], b, 1e-12);
  EXPECT_NEAR(fit.parameters[2], c, 1e-12);
  EXPECT_LT(fit.residuals_after.norm(), 1e-12);
  EXPECT_GT(fit.residuals_before.norm(), 1);
  EXPECT_EQ(fit.rank, 3);
}

TEST(LevenbergMarquardt, FollowsRosenbrocksValley) {
  const ResidualProvider provider = [](const Eigen::VectorXd& p, Eigen::VectorXd& r, Eigen::MatrixXd& J, std::string&) {
    r = Eigen::Vector2d(10 * (p[1] - p[0] * p[0]), 1 - p[0]);
    J.resize(2, 2);
    J << -20 * p[0], 10, -1, 0;
    return true;
  };
  const FitResult fit = levenberg_marquardt(provider, Eigen::Vector2d(-1.2, 1));
  ASSERT_TRUE(fit.converged) << fit.why_not;
  // the first Gauss–Newton step leaves the valley (y = −3.84) and is refused: damping takes over
  EXPECT_GT(fit.evaluations, fit.iterations + 1);
  EXPECT_NEAR(fit.parameters[0], 1, 1e-12);
  EXPECT_NEAR(fit.parameters[1], 1, 1e-12);
}

TEST(LevenbergMarquardt, LineThroughNoisyPointsHasTheTextbookStandardErrors) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.1);
  const int m = 30;
  Eigen::VectorXd t(m), y(m);
  for (int k = 0; k < m; ++k) t[k] = k * 0.1, y[k] = 1 + 2 * t[k] + noise(rng);
  const ResidualProvider provider = [&](const Eigen::VectorXd& p, Eigen::VectorXd& r, Eigen::MatrixXd& J, std::string&) {
    r = (p[0] + p[1] * t.array()).matrix() - y;
    J.resize(m, 2);
    J.col(0).setOnes();
    J.col(1) = t;
    return true;
  };
  const FitResult fit = levenberg_marquardt(provider, Eigen::Vector2d(0, 0));
  ASSERT_TRUE(fit.converged) << fit.why_not;
  // closed form: slope = Sxy/Sxx, intercept = ȳ − slope t̄; se(slope) = s/√Sxx,
  // se(intercept) = s √(1/m + t̄²/Sxx), corr = −t̄/√(Sxx/m + t̄²) (e.g. Draper & Smith, ch. 1)
  const double tm = t.mean(), ym = y.mean();
  const double Sxx = (t.array() - tm).square().sum(), Sxy = ((t.array() - tm) * (y.array() - ym)).sum();
  const double slope = Sxy / Sxx, intercept = ym - slope * tm;
  const double s2 = ((y.array() - intercept - slope * t.array()).square().sum()) / (m - 2);
  EXPECT_NEAR(fit.parameters[0], intercept, 1e-12);
  EXPECT_NEAR(fit.parameters[1], slope, 1e-12);
  EXPECT_NEAR(fit.standard_errors[1], std::sqrt(s2 / Sxx), 1e-12);
  EXPECT_NEAR(fit.standard_errors[0], std::sqrt(s2 * (1.0 / m + tm * tm / Sxx)), 1e-12);
  EXPECT_NEAR(fit.correlation(0, 1), -tm / std::sqrt(Sxx / m + tm * tm), 1e-12);
  EXPECT_NEAR(fit.correlation(1, 0), fit.correlation(0, 1), 1e-15);
  EXPECT_EQ(fit.correlation(0, 0), 1);
}

TEST(LevenbergMarquardt, ReportsARankDeficientFit) {
  // only p0 + p1 matters
  const ResidualProvider provider = [](const Eigen::VectorXd& p, Eigen::VectorXd& r, Eigen::MatrixXd& J, std::string&) {
    r.resize(3);
    J.resize(3, 2);
    for (int k = 0; k < 3; ++k) r[k] = (k + 1) * (p[0] + p[1] - 1), J(k, 0) = J(k, 1) = k + 1;
    return true;
  };
  const FitResult fit = levenberg_marquardt(provider, Eigen::Vector2d(0, 0));
  EXPECT_EQ(fit.rank, 1);
  EXPECT_NEAR(fit.parameters[0] + fit.parameters[1], 1, 1e-12);
}

TEST(LevenbergMarquardt, SaysWhyTheProviderFailed) {
  const ResidualProvider provider = [](const Eigen::VectorXd&, Eigen::VectorXd&, Eigen::MatrixXd&, std::string& why) {
    why = "probe 3 out of reach";
    return false;
  };
  const FitResult fit = levenberg_marquardt(provider, Eigen::Vector2d(0, 0));
  EXPECT_FALSE(fit.converged);
  EXPECT_EQ(fit.why_not, "at the start values: probe 3 out of reach");
}

TEST(LevenbergMarquardt, RefusesFewerResidualsThanParameters) {
  const ResidualProvider provider = [](const Eigen::VectorXd& p, Eigen::VectorXd& r, Eigen::MatrixXd& J, std::string&) {
    r = Eigen::VectorXd::Constant(1, p.sum());
    J = Eigen::MatrixXd::Ones(1, 2);
    return true;
  };
  const FitResult fit = levenberg_marquardt(provider, Eigen::Vector2d(0, 0));
  EXPECT_FALSE(fit.converged);
  EXPECT_EQ(fit.why_not, "1 residuals cannot fix 2 parameters");
}

}  // namespace

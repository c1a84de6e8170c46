#include "levenberg_marquardt.hpp"

#include <algorithm>
#include <cmath>

namespace mechgen::calibration {

double rms(const Eigen::VectorXd& r) { return r.size() ? std::sqrt(r.squaredNorm() / static_cast<double>(r.size())) : 0.0; }
double max_abs(const Eigen::VectorXd& r) { return r.size() ? r.cwiseAbs().maxCoeff() : 0.0; }

namespace {

/// Standard errors and correlation from J at the solution (Gauss–Newton covariance
/// σ² (JᵀJ)⁻¹, through the QR of J: (JᵀJ)⁻¹ = R⁻¹ R⁻ᵀ with the column permutation undone).
void statistics(const Eigen::MatrixXd& J, const Eigen::VectorXd& r, FitResult& result) {
  const Eigen::Index m = J.rows(), n = J.cols();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(J);
  result.rank = static_cast<int>(qr.rank());
  result.standard_errors = Eigen::VectorXd::Zero(n);
  result.correlation = Eigen::MatrixXd::Identity(n, n);
  if (result.rank < n) return;
  const Eigen::MatrixXd R = qr.matrixR().topLeftCorner(n, n).triangularView<Eigen::Upper>();
  const Eigen::MatrixXd R_inverse = R.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(n, n));
  const Eigen::MatrixXd permuted = R_inverse * R_inverse.transpose();
  const auto& P = qr.colsPermutation();
  const Eigen::MatrixXd inverse = P * permuted * P.transpose();
  const double sigma2 = m > n ? r.squaredNorm() / static_cast<double>(m - n) : 0.0;
  for (Eigen::Index i = 0; i < n; ++i) result.standard_errors[i] = std::sqrt(sigma2 * inverse(i, i));
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      result.correlation(i, j) = inverse(i, j) / std::sqrt(inverse(i, i) * inverse(j, j));
}

}  // namespace

FitResult levenberg_marquardt(const ResidualProvider& provider, const Eigen::VectorXd& p0, const FitOptions& options) {
  FitResult result;
  Eigen::VectorXd p = p0, r, trial_r;
  Eigen::MatrixXd J, trial_J;
  std::string why;
  ++result.evaluations;
  if (!provider(p, r, J, why)) {
    result.why_not = "at the start values: " + why;
    result.parameters = p;
    return result;
  }
  result.residuals_before = r;
  const Eigen::Index m = r.size(), n = p.size();
  if (m < n) {
    result.why_not = std::to_string(m) + " residuals cannot fix " + std::to_string(n) + " parameters";
    result.parameters = p;
    result.residuals_after = r;
    return result;
  }
  double cost = 0.5 * r.squaredNorm();
  double lambda = options.initial_damping;
  while (result.iterations < options.max_iterations) {
    if (cost <= options.cost_tolerance) {
      result.converged = true;
      break;
    }
    const Eigen::VectorXd scale2 = J.colwise().squaredNorm().transpose().cwiseMax(1e-300);
    bool accepted = false, small_step = false;
    for (int attempt = 0; attempt < 60 && !accepted; ++attempt) {
      Eigen::MatrixXd A(m + n, n);
      A.topRows(m) = J;
      A.bottomRows(n) = (lambda * scale2).cwiseSqrt().asDiagonal();
      Eigen::VectorXd b = Eigen::VectorXd::Zero(m + n);
      b.head(m) = -r;
      const Eigen::VectorXd step = A.colPivHouseholderQr().solve(b);
      small_step = true;
      for (Eigen::Index j = 0; j < n; ++j)
        if (std::abs(step[j]) > options.step_tolerance * (std::abs(p[j]) + 1e-3)) small_step = false;
      const Eigen::VectorXd trial = p + step;
      ++result.evaluations;
      const bool evaluated = provider(trial, trial_r, trial_J, why);
      if (evaluated && 0.5 * trial_r.squaredNorm() <= cost) {
        p = trial;
        r = trial_r;
        J = trial_J;
        cost = 0.5 * r.squaredNorm();
        lambda = lambda / 10 < 1e-12 ? 0.0 : lambda / 10;
        accepted = true;
        ++result.iterations;
      } else {
        // no lower cost within rounding of p, or of the cost itself: a minimum
        if (evaluated && 0.5 * trial_r.squaredNorm() <= cost * (1 + options.cost_rounding)) small_step = true;
        if (small_step) break;
        lambda = lambda == 0 ? 1e-4 : lambda * 10;
      }
    }
    if (small_step || !accepted) {
      result.converged = small_step;
      if (!accepted && !small_step) result.why_not = "no step lowered the cost (λ = " + std::to_string(lambda) + ")";
      break;
    }
  }
  if (!result.converged && result.why_not.empty())
    result.why_not = "not converged in " + std::to_string(options.max_iterations) + " iterations";
  result.parameters = p;
  result.residuals_after = r;
  statistics(J, r, result);
  return result;
}

}  // namespace mechgen::calibration

#include "evaluate/identification.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <stdexcept>

namespace mechgen {

Identification identify_least_squares(const std::vector<double>& Y, const std::vector<double>& b, int parameters,
                                      double relative_threshold) {
  if (parameters <= 0 || b.empty() || Y.size() != b.size() * static_cast<size_t>(parameters))
    throw std::invalid_argument("identify_least_squares: shape mismatch");
  const Eigen::Index rows = static_cast<Eigen::Index>(b.size()), k = parameters;
  const Eigen::MatrixXd A = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(Y.data(), rows, k);
  const Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(b.data(), rows);
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  qr.setThreshold(relative_threshold);
  const Eigen::Index r = qr.rank();
  Identification result;
  result.rows = static_cast<int>(rows);
  result.parameters = parameters;
  result.rank = static_cast<int>(r);
  if (r == 0) return result;
  const Eigen::VectorXi pivots = qr.colsPermutation().indices();
  const Eigen::MatrixXd R11 = qr.matrixR().topLeftCorner(r, r).triangularView<Eigen::Upper>();
  const Eigen::VectorXd Qty = qr.householderQ().adjoint() * y;
  // θ₁ + R₁₁⁻¹ R₁₂ θ₂ = R₁₁⁻¹ (Qᵀ y)₁: what the data fix, whatever θ₂ is
  const Eigen::VectorXd base = R11.triangularView<Eigen::Upper>().solve(Qty.head(r));
  // R₁₁⁻¹ R₁₂ (none when every column counts: Eigen's solve of an empty block reads a null pointer)
  Eigen::MatrixXd coupling(r, k - r);
  if (k > r) coupling = R11.triangularView<Eigen::Upper>().solve(qr.matrixR().topRightCorner(r, k - r).eval());
  // the residual of the solution with θ₂ = 0
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(k);
  for (Eigen::Index i = 0; i < r; ++i) theta[pivots[i]] = base[i];
  const Eigen::VectorXd residual = y - A * theta;
  result.residual_rms = std::sqrt(residual.squaredNorm() / static_cast<double>(rows));
  result.residual_max = residual.cwiseAbs().maxCoeff();
  // Cov = σ² (R₁₁ᵀ R₁₁)⁻¹ with σ² = |residual|² / (rows − rank)
  const double variance = rows > r ? residual.squaredNorm() / static_cast<double>(rows - r) : 0.0;
  const Eigen::MatrixXd R11_inverse =
      R11.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(r, r));
  const Eigen::VectorXd diagonal = (R11_inverse * R11_inverse.transpose()).diagonal();
  std::vector<IdentifiedQuantity> pivoted;
  for (Eigen::Index i = 0; i < r; ++i) {
    IdentifiedQuantity q;
    q.coefficients.assign(static_cast<size_t>(k), 0.0);
    q.coefficients[static_cast<size_t>(pivots[i])] = 1;
    for (Eigen::Index j = 0; j < k - r; ++j) q.coefficients[static_cast<size_t>(pivots[r + j])] = coupling(i, j);
    q.value = base[i];
    q.standard_error = std::sqrt(variance * diagonal[i]);
    pivoted.push_back(q);
  }
  if (r == k) {  // in the parameters' order
    result.quantities.resize(static_cast<size_t>(k));
    for (Eigen::Index i = 0; i < k; ++i) result.quantities[static_cast<size_t>(pivots[i])] = pivoted[static_cast<size_t>(i)];
  } else {
    result.quantities = pivoted;
  }
  return result;
}

}  // namespace mechgen

// Linear least squares for parameter identification (`mechgen identify`): the measured forces
// y = y0 + Y θ, with Y the regressor (the forces' derivatives with respect to the parameters
// θ, in which they are linear), solved by Householder QR with column pivoting.
#pragma once

#include <string>
#include <vector>

namespace mechgen {

/// One identified quantity: a parameter, or (rank-deficient data) a combination of parameters.
struct IdentifiedQuantity {
  std::vector<double> coefficients;  ///< over the fitted parameters (a unit vector for a parameter)
  double value = 0;
  double standard_error = 0;  ///< from the residual's variance, σ² (R₁₁ᵀ R₁₁)⁻¹
};

struct Identification {
  int rows = 0, parameters = 0, rank = 0;
  /// rank == parameters: one per parameter, in order; otherwise the base parameters: for the
  /// pivoted QR Y P = Q [R₁₁ R₁₂], θ₁ + R₁₁⁻¹ R₁₂ θ₂ (θ₁ the rank columns QR picked first).
  std::vector<IdentifiedQuantity> quantities;
  double residual_rms = 0, residual_max = 0;
};

/// Solves min |Y θ − b| (Y row-major, rows × parameters); a column's rank counts when its
/// pivot is above `relative_threshold` of the largest.
Identification identify_least_squares(const std::vector<double>& Y, const std::vector<double>& b, int parameters,
                                      double relative_threshold = 1e-10);

}  // namespace mechgen

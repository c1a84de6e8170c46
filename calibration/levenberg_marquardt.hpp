// Levenberg–Marquardt least squares for `mechgen calibrate` (issue 16): minimises ½|r(p)|² from a
// provider of the residuals r and their Jacobian ∂r/∂p, and reports the statistics of the fit.
// No model knowledge: the provider is whatever computes r and J (the sensitivity kernels in the
// command line, a hand-written function in tests/calibration/test_levenberg_marquardt.cpp).
#pragma once

#include <Eigen/Dense>

#include <functional>
#include <string>

namespace mechgen::calibration {

/// Fills residuals (m) and jacobian (m × n) at parameters p (n); returns false with a reason in
/// `why` when it cannot (a probe out of reach of the geometry p, say).
using ResidualProvider =
    std::function<bool(const Eigen::VectorXd& p, Eigen::VectorXd& residuals, Eigen::MatrixXd& jacobian, std::string& why)>;

struct FitOptions {
  int max_iterations = 100;
  /// stop when every |Δp_j| ≤ this · (|p_j| + 1e-3): in metres, 1e-10 · (|p| + 1 mm), i.e.
  /// 1e-10 · (|p| + 1) in millimetres — 3e-13 m for a 2 mm trim
  double step_tolerance = 1e-10;
  double cost_tolerance = 1e-30;      ///< stop when ½|r|² ≤ this (an exact fit)
  /// stop when a refused step's cost is within this relative amount of the current one: the
  /// cost cannot be lowered beyond its rounding (MINPACK's ftol criterion). The residuals are
  /// heights of ~0.2 m rounded to ~1e-17 m, so with 10 µm residuals the cost is known only to
  /// ~1e-12 relative.
  double cost_rounding = 1e-10;
  /// λ of the first step, relative to diag(JᵀJ). 0: the first step is Gauss–Newton's, which
  /// converges quadratically on a small-residual problem such as probing; damping starts
  /// (at 1e-4, then tenfold) only when a step does not lower the cost.
  double initial_damping = 0;
};

struct FitResult {
  bool converged = false;
  std::string why_not;          ///< when not converged or failed: why
  int iterations = 0;           ///< accepted Gauss–Newton/LM steps
  int evaluations = 0;          ///< calls of the provider
  Eigen::VectorXd parameters;   ///< the fitted p
  Eigen::VectorXd residuals_before, residuals_after;
  Eigen::VectorXd standard_errors;   ///< √diag(σ² (JᵀJ)⁻¹), σ² = |r|²/(m − n); NaN-free: 0 when m = n
  Eigen::MatrixXd correlation;       ///< cov_ij / √(cov_ii cov_jj)
  int rank = 0;                      ///< the numerical rank of J at the solution
};

/// RMS and largest magnitude of a residual vector.
double rms(const Eigen::VectorXd& r);
double max_abs(const Eigen::VectorXd& r);

/// Fits p from p0. Each step solves the damped system [J; √λ D] Δ = [−r; 0] by QR (not the normal
/// equations, whose condition number is the square of J's), D² = diag(JᵀJ) (Marquardt's scaling,
/// which makes the step independent of the parameters' units); λ shrinks tenfold on a step that
/// lowers the cost (to 0 below 1e-12) and grows tenfold on one that does not.
FitResult levenberg_marquardt(const ResidualProvider& provider, const Eigen::VectorXd& p0,
                              const FitOptions& options = {});

}  // namespace mechgen::calibration

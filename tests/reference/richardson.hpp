// The derivative of a vector function of one scalar by Richardson-extrapolated central
// differences (two steps, h and h/2: the h² error term cancels, leaving O(h⁴)). For the reference
// side of the sensitivity tests: it differentiates the hand-written references, never generated
// or generator code.
#pragma once

#include <Eigen/Dense>

#include <functional>

namespace reference {

/// d f/d p at p0: (4 D(h/2) − D(h))/3 with D(s) = (f(p0 + s) − f(p0 − s))/(2 s). f returns false
/// where it is undefined (then so does this).
inline bool richardson_derivative(const std::function<bool(double, Eigen::VectorXd&)>& f, double p0, double h,
                                  Eigen::VectorXd& derivative) {
  Eigen::VectorXd plus, minus, plus_half, minus_half;
  if (!f(p0 + h, plus) || !f(p0 - h, minus) || !f(p0 + h / 2, plus_half) || !f(p0 - h / 2, minus_half)) return false;
  const Eigen::VectorXd coarse = (plus - minus) / (2 * h), fine = (plus_half - minus_half) / h;
  derivative = (4 * fine - coarse) / 3;
  return true;
}

}  // namespace reference

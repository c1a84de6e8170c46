// The comparison the sensitivity tests share: a <kernel>_sensitivity kernel's derivative outputs
// d<o>_d<p>, found by name, against a matrix of expected derivatives (rows: base outputs, columns:
// parameters), relative to the largest expected derivative of the state.
#pragma once

#include <Eigen/Dense>

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace sensitivity_check {

/// Index of `name` in the kernel's output names, or −1.
template <size_t N>
int index_of(const char* const (&names)[N], const std::string& name) {
  for (size_t i = 0; i < N; ++i)
    if (name == names[i]) return static_cast<int>(i);
  return -1;
}

/// The derivatives the kernel wrote, as a matrix (outputs × parameters), looked up by name.
template <size_t N, typename Out>
Eigen::MatrixXd derivatives(const char* const (&names)[N], const Out& out, int base_outputs,
                            const std::vector<std::string>& parameters) {
  Eigen::MatrixXd D(base_outputs, static_cast<int>(parameters.size()));
  for (int o = 0; o < base_outputs; ++o)
    for (size_t j = 0; j < parameters.size(); ++j) {
      const int i = index_of(names, "d" + std::string(names[o]) + "_d" + parameters[j]);
      EXPECT_GE(i, 0) << "no output d" << names[o] << "_d" << parameters[j];
      D(o, static_cast<int>(j)) = i < 0 ? NAN : out[static_cast<size_t>(i)];
    }
  return D;
}

/// The largest |got − want| relative to the largest |want| of its row (one output's derivatives
/// share a unit), a row's scale at least 1e-3 of the whole matrix's (a row of zeros: absolute).
inline double relative_error(const Eigen::MatrixXd& got, const Eigen::MatrixXd& want) {
  const double overall = std::max(want.cwiseAbs().maxCoeff(), 1e-300);
  double worst = 0;
  for (int r = 0; r < want.rows(); ++r) {
    const double scale = std::max(want.row(r).cwiseAbs().maxCoeff(), 1e-3 * overall);
    worst = std::max(worst, (got.row(r) - want.row(r)).cwiseAbs().maxCoeff() / scale);
  }
  return std::isnan((got - want).sum()) ? INFINITY : worst;
}

}  // namespace sensitivity_check

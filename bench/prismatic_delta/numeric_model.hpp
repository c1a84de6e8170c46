// The prismatic delta (paper 001) as the generic numeric path sees it: the geometry coded as
// plain functions of q = [q1 q2 q3 x y z] — carts A_i = B_i + q_i ẑ, platform joints
// P_i = P + p_i, closure Γ_i = |P_i − A_i|² − l² (eq. 2) — and the lumped masses of the paper's
// Fig. 2 as point masses. Written from the paper and docs/architecture.md, independent of the generator and of
// tests/reference; generic_numeric::Mechanism derives everything else numerically.
#pragma once

#include <Eigen/Dense>

#include <cmath>

namespace bench::prismatic_delta {

/// Geometry [m], masses [kg] and gravity [m/s²] of the delta, and its numeric description.
class NumericModel {
 public:
  static constexpr int actuated_count = 3;   ///< q1 q2 q3: cart heights [m]
  static constexpr int dependent_count = 3;  ///< x y z: platform centre [m]
  /// Point masses: carts A_1..3 (m_cart), the rods' cart ends A_1..3 and platform ends
  /// P_1..3 (half of each leg's two rods, m_link each), the platform centre P (m_plat).
  static constexpr int point_count = 10;

  using Coordinates = Eigen::Matrix<double, 6, 1>;
  using Residual = Eigen::Matrix<double, 3, 1>;
  using Points = Eigen::Matrix<double, 3, point_count>;

  NumericModel(double s_B, double s_P, double l, double m_cart, double m_link, double m_plat, double g)
      : l_(l), m_cart_(m_cart), m_link_(m_link), m_plat_(m_plat), g_(g) {
    // vertex i of an equilateral triangle of side s centred at the origin, X from vertex 1 to 2
    const double r3 = std::sqrt(3.0);
    const double vx[3] = {-0.5, 0.5, 0.0}, vy[3] = {-0.5 / r3, -0.5 / r3, 1.0 / r3};
    for (int i = 0; i < 3; ++i) {
      base_[i] = Eigen::Vector3d(s_B * vx[i], s_B * vy[i], 0);
      platform_[i] = Eigen::Vector3d(s_P * vx[i], s_P * vy[i], 0);
    }
    inward_ = std::sqrt(l * l - (s_B - s_P) * (s_B - s_P) / 3);  // cart height above a centred platform
  }

  double rod_length() const { return l_; }

  /// Γ_i = |P_i − A_i|² − l² [m²] (eq. 2).
  void closure(const Coordinates& q, Residual& gamma) const {
    const Eigen::Vector3d P = q.tail<3>();
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d A = base_[i] + q[i] * Eigen::Vector3d::UnitZ();
      gamma[i] = (P + platform_[i] - A).squaredNorm() - l_ * l_;
    }
  }

  /// Positions [m] of the point masses, in the order of masses().
  void points(const Coordinates& q, Points& p) const {
    const Eigen::Vector3d P = q.tail<3>();
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d A = base_[i] + q[i] * Eigen::Vector3d::UnitZ();
      p.col(i) = A;                     // cart i
      p.col(3 + i) = A;                 // rods of leg i, cart end
      p.col(6 + i) = P + platform_[i];  // rods of leg i, platform end
    }
    p.col(9) = P;  // platform
  }

  Eigen::Matrix<double, point_count, 1> masses() const {
    Eigen::Matrix<double, point_count, 1> m;
    m << m_cart_, m_cart_, m_cart_, m_link_, m_link_, m_link_, m_link_, m_link_, m_link_, m_plat_;
    return m;
  }

  Eigen::Vector3d gravity() const { return Eigen::Vector3d(0, 0, -g_); }

  /// Start of Newton for the platform, the same as the model file's initial guess: the pose of a
  /// centred platform at the carts' mean height.
  Eigen::Vector3d platform_guess(const Eigen::Vector3d& q) const {
    return Eigen::Vector3d(0, 0, q.mean() - inward_);
  }

  /// Start of Newton for the carts: rods vertical, above the platform (Newton then descends
  /// monotonically to the + branch of eq. 6).
  Eigen::Vector3d cart_guess(const Eigen::Vector3d& x) const { return Eigen::Vector3d::Constant(x[2] + l_); }

 private:
  Eigen::Vector3d base_[3], platform_[3];
  double l_, m_cart_, m_link_, m_plat_, g_;
  double inward_;
};

}  // namespace bench::prismatic_delta

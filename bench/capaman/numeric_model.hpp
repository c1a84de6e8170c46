// The Cassino Parallel Manipulator (paper 002) as the generic numeric path sees it: the geometry
// of docs/capaman.md coded as plain functions of
// q = [α1 α2 α3 | x y z yaw pitch roll s1 s2 s3] — ball joints on the legs
// H_k = O_k + s_k X_k + b cos α_k Y_k + (b sin α_k + h) Z, on the platform H + R r_p X_k,
// closure Γ_k = (platform joint) − (leg joint) (9 equations, the sign the emitted kernels use), and the
// bodies as point masses. Independent of the generator and of tests/reference; generic_numeric::
// Mechanism derives everything else numerically.
//
// Rigid bodies become dynamically equivalent point clouds (same mass, centre, inertia):
//  * platform (mass m, thin disc of radius r_p, assumed as in the model file): four points m/4 at
//    ±r_p/√2 along its own x and y axes (second moments m r_p²/4, m r_p²/4, 0);
//  * crank / follower k (mass m_b, I_Gb about X_k at its centre pivot + (b/2) r_k): two points
//    m_b/2 at ±√(I_Gb/m_b) along r_k (it only turns about X_k, so only that moment matters);
//  * coupler k (translates): one point m_c at its middle O_k + b r_k.
#pragma once

#include <Eigen/Dense>

#include <cmath>

namespace bench::capaman {

class NumericModel {
 public:
  static constexpr int actuated_count = 3;   ///< α1 α2 α3 [rad]
  static constexpr int dependent_count = 9;  ///< x y z [m], yaw pitch roll [rad], s1 s2 s3 [m]
  static constexpr int platform_points = 4;  ///< the first points are the platform's
  static constexpr int point_count = platform_points + 3 * 5;

  using Coordinates = Eigen::Matrix<double, 12, 1>;
  using Residual = Eigen::Matrix<double, 9, 1>;
  using Points = Eigen::Matrix<double, 3, point_count>;

  NumericModel(double b, double h, double c, double r_p, double r_b, double m, double m_b, double m_d, double m_c,
               double I_Gb, double I_Gd, double g)
      : b_(b), h_(h), c_(c), r_p_(r_p), r_b_(r_b), g_(g) {
    const double pi = 3.14159265358979323846;
    for (int k = 0; k < 3; ++k) {
      const double delta = 2 * pi * k / 3;
      X_[k] = Eigen::Vector3d(std::cos(delta), std::sin(delta), 0);
      Y_[k] = Eigen::Vector3d(-std::sin(delta), std::cos(delta), 0);
    }
    masses_.setZero();
    for (int i = 0; i < platform_points; ++i) masses_[i] = m / 4;
    for (int k = 0; k < 3; ++k) {
      const int first = platform_points + 5 * k;
      masses_[first + 0] = masses_[first + 1] = m_b / 2;  // crank
      masses_[first + 2] = masses_[first + 3] = m_d / 2;  // follower
      masses_[first + 4] = m_c;                           // coupler
    }
    crank_arm_ = std::sqrt(I_Gb / m_b);
    follower_arm_ = std::sqrt(I_Gd / m_d);
  }

  double r_p() const { return r_p_; }

  /// R = Rz(yaw) Ry(pitch) Rx(roll).
  static Eigen::Matrix3d rotation(double yaw, double pitch, double roll) {
    return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
        .toRotationMatrix();
  }

  /// Γ_k = (H + R r_p X_k) − H_k(α_k, s_k) [m].
  void closure(const Coordinates& q, Residual& gamma) const {
    const Eigen::Vector3d H = q.segment<3>(3);
    const Eigen::Matrix3d R = rotation(q[6], q[7], q[8]);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d leg = (r_b_ + q[9 + k]) * X_[k] + b_ * std::cos(q[k]) * Y_[k] +
                                  (b_ * std::sin(q[k]) + h_) * Eigen::Vector3d::UnitZ();
      gamma.segment<3>(3 * k) = H + R * (r_p_ * X_[k]) - leg;
    }
  }

  /// Positions [m] of the point masses, in the order of masses().
  void points(const Coordinates& q, Points& p) const {
    const Eigen::Vector3d H = q.segment<3>(3);
    const Eigen::Matrix3d R = rotation(q[6], q[7], q[8]);
    const double d = r_p_ / std::sqrt(2.0);
    p.col(0) = H + R * Eigen::Vector3d(d, 0, 0);
    p.col(1) = H + R * Eigen::Vector3d(-d, 0, 0);
    p.col(2) = H + R * Eigen::Vector3d(0, d, 0);
    p.col(3) = H + R * Eigen::Vector3d(0, -d, 0);
    for (int k = 0; k < 3; ++k) {
      const int first = platform_points + 5 * k;
      const Eigen::Vector3d O = r_b_ * X_[k];
      const Eigen::Vector3d r = std::cos(q[k]) * Y_[k] + std::sin(q[k]) * Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d crank = O - c_ / 2 * Y_[k] + b_ / 2 * r, follower = O + c_ / 2 * Y_[k] + b_ / 2 * r;
      p.col(first + 0) = crank + crank_arm_ * r;
      p.col(first + 1) = crank - crank_arm_ * r;
      p.col(first + 2) = follower + follower_arm_ * r;
      p.col(first + 3) = follower - follower_arm_ * r;
      p.col(first + 4) = O + b_ * r;  // coupler's middle
    }
  }

  Eigen::Matrix<double, point_count, 1> masses() const { return masses_; }
  Eigen::Vector3d gravity() const { return Eigen::Vector3d(0, 0, -g_); }

  /// Start of Newton for the pose, the same as the model file's initial guess: the direct
  /// kinematics in closed form (its `cf_` definitions; eq. 1 corrected, in Z-Y-X angles).
  Eigen::Matrix<double, 9, 1> pose_guess(const Eigen::Vector3d& alpha) const {
    const double s1 = std::sin(alpha[0]), s2 = std::sin(alpha[1]), s3 = std::sin(alpha[2]);
    const double c1 = std::cos(alpha[0]), c2 = std::cos(alpha[1]), c3 = std::cos(alpha[2]);
    const double rp2 = r_p_ * r_p_, sqrt3 = std::sqrt(3.0);
    const double a = b_ * (s2 + s3 - 2 * s1) / 3, bb = b_ * (s2 - s3) / sqrt3;  // r_p sin pitch, r_p R32
    const double ra = std::sqrt(rp2 - a * a), rab = std::sqrt(rp2 - a * a - bb * bb);
    const double P = a * bb, Q = rp2 - a * a + r_p_ * rab;
    const double st = 2 * b_ * (c1 + c2 + c3) / 3, ct = std::sqrt((r_p_ + rab) * (r_p_ + rab) - st * st);
    const double yaw = std::atan2(P * ct + Q * st, Q * ct - P * st);
    const double sy = std::sin(yaw), cy = std::cos(yaw);
    const double R11 = cy * ra, R21 = sy * ra;  // r_p R
    const double R12 = (cy * P - sy * rab * r_p_) / ra, R22 = (sy * P + cy * rab * r_p_) / ra;
    const double x = b_ * (c3 - c2) / sqrt3 + (R11 - R22) / 2, y = b_ * c1 - R21;
    Eigen::Matrix<double, 9, 1> u;
    u << x, y, b_ * (s1 + s2 + s3) / 3 + h_, yaw, std::atan2(a, ra), std::atan2(bb, rab), 0, 0, 0;
    for (int k = 0; k < 3; ++k)  // s_k = X_k·(H + r_p R u_k) − r_b, u_k = X_k
      u[6 + k] = X_[k].x() * (x + R11 * X_[k].x() + R12 * X_[k].y()) +
                 X_[k].y() * (y + R21 * X_[k].x() + R22 * X_[k].y()) - r_b_;
    return u;
  }

 private:
  double b_, h_, c_, r_p_, r_b_, g_;
  Eigen::Vector3d X_[3], Y_[3];
  Eigen::Matrix<double, point_count, 1> masses_;
  double crank_arm_ = 0, follower_arm_ = 0;
};

}  // namespace bench::capaman

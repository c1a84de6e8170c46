// A hand-written closed-form inverse kinematics for the Gough–Stewart platform of
// models/gough_stewart.yaml: the textbook one, each leg length the norm of the leg vector
// p + R a_i − b_i, R = Rz(ψ) Ry(θ) Rx(φ) multiplied out once (six sines and cosines), the joint
// positions precomputed. Kept as the speed baseline for the generated kernel. Header-only C++17,
// templated on T (float, double), no heap, no exceptions, no Eigen. SI units; legs 0..5 are the
// model's 1..6.
#pragma once

#include <cmath>

namespace handwritten::gough_stewart {

template <class T>
struct Params {
  T R_b = T(0.5);  ///< [m] radius of the base joints' circle
  T r_p = T(0.3);  ///< [m] radius of the platform joints' circle
};

/// The joints, computed once from the parameters: base b_i and platform a_i (in its own frame;
/// both in the plane z = 0), at 120° k ∓ 15° and 120° k ∓ 45°.
template <class T>
struct Invariants {
  T bx[6], by[6], ax[6], ay[6];
};

template <class T>
Invariants<T> make_invariants(const Params<T>& p) {
  Invariants<T> k{};
  const double degree = 3.14159265358979323846 / 180;
  for (int i = 0; i < 6; ++i) {
    const double beta = (120.0 * (i / 2) + (i % 2 ? 15.0 : -15.0)) * degree;
    const double alpha = (120.0 * (i / 2) + (i % 2 ? 45.0 : -45.0)) * degree;
    k.bx[i] = p.R_b * T(std::cos(beta)), k.by[i] = p.R_b * T(std::sin(beta));
    k.ax[i] = p.r_p * T(std::cos(alpha)), k.ay[i] = p.r_p * T(std::sin(alpha));
  }
  return k;
}

/// The six leg lengths for the pose (x, y, z, ψ, θ, φ).
template <class T>
void leg_lengths(const Invariants<T>& k, const T pose[6], T L[6]) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T cz = cos(pose[3]), sz = sin(pose[3]), cy = cos(pose[4]), sy = sin(pose[4]);
  const T cx = cos(pose[5]), sx = sin(pose[5]);
  // the first two columns of R (a_i has no z component)
  const T r00 = cz * cy, r10 = sz * cy, r20 = -sy;
  const T r01 = cz * sy * sx - sz * cx, r11 = sz * sy * sx + cz * cx, r21 = cy * sx;
  for (int i = 0; i < 6; ++i) {
    const T dx = pose[0] + r00 * k.ax[i] + r01 * k.ay[i] - k.bx[i];
    const T dy = pose[1] + r10 * k.ax[i] + r11 * k.ay[i] - k.by[i];
    const T dz = pose[2] + r20 * k.ax[i] + r21 * k.ay[i];
    L[i] = sqrt(dx * dx + dy * dy + dz * dz);
  }
}

}  // namespace handwritten::gough_stewart

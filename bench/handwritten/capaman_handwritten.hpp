// Hand-written closed form for the Cassino Parallel Manipulator (CaPaMan) of Carvalho & Ceccarelli
// (paper 002): its direct kinematics, eq. 1 (with the typo in y corrected, see
// tests/reference/capaman_reference.hpp), as a firmware engineer would code it, kept as the speed
// baseline for the generated Newton kernel. Header-only C++17, templated on T (float, double), no
// heap, no exceptions, no Eigen. SI units. Legs 0..2 are the paper's 1..3.
//
// Frame and conventions as in docs/capaman.md: leg k at δ_k = 2πk/3, X_k radial, Y_k
// tangential, Z up; ball joint H_k = O_k + s_k X_k + b cos α_k Y_k + (b sin α_k + h) Z; platform
// joints at H + R r_p X_k. Eq. 1 gives the centre H and the rotation as Rz(θ)·Ry(β)·Rz(ψ) (β = π/2 − φ
// of the paper); the result is returned as the model's coordinates: x y z, Z-Y-X angles yaw pitch
// roll, and the slides s1 s2 s3.
//
// Operation counts per call (add/sub, mul, div, sqrt, trig; comparisons, negations, fabs not
// counted; make_invariants runs once and is not counted; checked with a counting scalar):
//   forward_kinematics      38 add, 61 mul, 2 div, 2 sqrt, 11 trig
#pragma once

#include <cmath>

namespace handwritten::capaman {

/// Geometry [m] of §4 (only what the kinematics needs).
template <class T>
struct Params {
  T b = T(0.080);     ///< [m] crank and follower length
  T h = T(0.116);     ///< [m] height of the rod CB
  T r_p = T(0.1095);  ///< [m] radius of the ball joints on the platform
  T r_b = T(0.1095);  ///< [m] radius of the legs' frame-link midpoints
};

/// Invariants computed once from the parameters.
template <class T>
struct Invariants {
  T b, h, r_p, r_b;
  T inv_r_p;        ///< [1/m]
  T inv_sqrt3;      ///< 1/√3
  T two_thirds_rp;  ///< [1/m] 2 / (3 r_p)
};

template <class T>
Invariants<T> make_invariants(const Params<T>& p) {
  Invariants<T> k{};
  k.b = p.b, k.h = p.h, k.r_p = p.r_p, k.r_b = p.r_b;
  k.inv_r_p = T(1) / p.r_p;
  k.inv_sqrt3 = T(1) / std::sqrt(T(3));
  k.two_thirds_rp = T(2) / (T(3) * p.r_p);
  return k;
}

/// Direct kinematics, eq. 1 (corrected): from the crank angles alpha [rad] the platform centre
/// x y z [m], its Z-Y-X angles yaw pitch roll [rad] and the slides s1 s2 s3 [m], in that order in
/// out[9]. False if the platform cannot close (|sin β| > 1 or |sin(θ + ψ)| > 1). Yaw ∈ (−π, π].
template <class T>
bool forward_kinematics(const Invariants<T>& k, const T alpha[3], T out[9]) {
  using std::asin;
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  // leg-plane coordinates of the ball joints: y_k = b cos α_k, z_k = b sin α_k + h
  const T y1 = k.b * cos(alpha[0]), y2 = k.b * cos(alpha[1]), y3 = k.b * cos(alpha[2]);
  const T z1 = k.b * sin(alpha[0]) + k.h, z2 = k.b * sin(alpha[1]) + k.h, z3 = k.b * sin(alpha[2]) + k.h;
  const T zc = (z1 + z2 + z3) * T(1.0 / 3.0);
  // (z − z1, (z2 − z3)/√3) = r_p sin β (cos ψ, sin ψ), ψ ∈ (−π/2, π/2]
  const T A = zc - z1, B = (z2 - z3) * k.inv_sqrt3;
  const T AB2 = A * A + B * B;
  if (!(AB2 <= k.r_p * k.r_p)) return false;  // sin² β ≤ 1
  T cpsi = T(1), spsi = T(0), sb = T(0);
  if (AB2 > T(0)) {
    const T r = sqrt(AB2), inv_r = T(1) / r;
    cpsi = A * inv_r, spsi = B * inv_r;
    sb = r * k.inv_r_p;
    if (cpsi < T(0) || (cpsi == T(0) && spsi < T(0))) cpsi = -cpsi, spsi = -spsi, sb = -sb;  // fold ψ
  }
  const T cb = sqrt(T(1) - sb * sb);  // cos β = sin φ ≥ 0
  const T st = k.two_thirds_rp * (y1 + y2 + y3) / (T(1) + cb);  // sin(θ + ψ)
  if (!(st >= T(-1) && st <= T(1))) return false;
  const T theta_plus_psi = asin(st);
  const T ctp = cos(theta_plus_psi);
  const T ct = ctp * cpsi + st * spsi, st_ = st * cpsi - ctp * spsi;  // cos θ, sin θ
  // centre H (eq. 1)
  const T cdiff = cpsi * ct + spsi * st_;  // cos(ψ − θ)
  const T x = (y3 - y2) * k.inv_sqrt3 - k.r_p * T(0.5) * (T(1) - cb) * cdiff;
  const T y = y1 - k.r_p * (spsi * ct + cpsi * cb * st_);
  // R = Rz(θ) Ry(β) Rz(ψ): the entries the Z-Y-X angles and the slides need
  const T R11 = ct * cb * cpsi - st_ * spsi, R12 = -ct * cb * spsi - st_ * cpsi;
  const T R21 = st_ * cb * cpsi + ct * spsi, R22 = -st_ * cb * spsi + ct * cpsi;
  const T R31 = -sb * cpsi, R32 = sb * spsi, R33 = cb;
  // slides: s_k = X_k·(H + R r_p X_k) − r_b, X_k = (cos δ_k, sin δ_k, 0)
  const T half = T(0.5), s3h = T(0.86602540378443864676);  // cos, sin of 120°
  const T c2 = -half, n2 = s3h, c3 = -half, n3 = -s3h;
  const T s1 = x + k.r_p * R11 - k.r_b;
  const T s2 = c2 * (x + k.r_p * (R11 * c2 + R12 * n2)) + n2 * (y + k.r_p * (R21 * c2 + R22 * n2)) - k.r_b;
  const T s3 = c3 * (x + k.r_p * (R11 * c3 + R12 * n3)) + n3 * (y + k.r_p * (R21 * c3 + R22 * n3)) - k.r_b;
  out[0] = x;
  out[1] = y;
  out[2] = zc;
  out[3] = atan2(R21, R11);   // yaw
  out[4] = asin(-R31);        // pitch
  out[5] = atan2(R32, R33);   // roll
  out[6] = s1;
  out[7] = s2;
  out[8] = s3;
  return true;
}

}  // namespace handwritten::capaman

// A hand-written closed-form inverse kinematics for the rotary (Clavel) delta of
// models/rotary_delta.yaml: the classic per-leg construction of delta-robot tutorials (rotate
// the target into the leg's plane, intersect the elbow's circle with the forearm's sphere through
// their radical line, one square root and one atan2 per leg), kept as the speed baseline for the
// generated kernel. Header-only C++17, templated on T (float, double), no heap, no exceptions,
// no Eigen. SI units; legs 0..2 are the model's 1..3.
//
// Conventions as in the model: leg i in the vertical plane at φ_i = 2πi/3, shoulder at R_b u_i,
// θ_i positive down, elbow E_i = shoulder + L_a (cos θ_i u_i − sin θ_i ẑ), platform joint
// P_i = p + r_p u_i. In leg i's plane (s along u_i, z up) the elbow (s, z) satisfies
//     (s − R_b)² + z² = L_a²   and   (s − j_s)² + j_t² + (z − j_z)² = L_b²,
// j = (u_i·p + r_p, t_i·p, p_z) the joint in leg coordinates. Their difference is the radical
// line z = α + β s (the platform is below the base: j_z ≠ 0); the circle then gives a quadratic in
// s, of which the elbow is the larger root (outside, the usual assembly).
#pragma once

#include <cmath>

namespace handwritten::rotary_delta {

template <class T>
struct Params {
  T R_b = T(0.2);   ///< [m] base radius
  T r_p = T(0.05);  ///< [m] platform radius
  T L_a = T(0.3);   ///< [m] upper arm
  T L_b = T(0.8);   ///< [m] forearm
};

/// Invariants computed once from the parameters.
template <class T>
struct Invariants {
  T c[3], s[3];  ///< cos φ_i, sin φ_i
  T R, r;        ///< [m] R_b, r_p
  T k;           ///< [m²] L_a² − L_b² − R_b²: the radical line's constant
  T a2;          ///< [m²] L_a²
};

template <class T>
Invariants<T> make_invariants(const Params<T>& p) {
  Invariants<T> k{};
  const T half_root3 = std::sqrt(T(3)) / T(2);
  const T c[3] = {T(1), T(-0.5), T(-0.5)}, s[3] = {T(0), half_root3, -half_root3};
  for (int i = 0; i < 3; ++i) k.c[i] = c[i], k.s[i] = s[i];
  k.R = p.R_b, k.r = p.r_p;
  k.k = p.L_a * p.L_a - p.L_b * p.L_b - p.R_b * p.R_b;
  k.a2 = p.L_a * p.L_a;
  return k;
}

/// θ of leg i for the platform centre (x, y, z); false where the leg cannot reach.
template <class T>
bool leg_angle(const Invariants<T>& k, int i, T x, T y, T z, T& theta) {
  using std::atan2;
  using std::sqrt;
  const T js = k.c[i] * x + k.s[i] * y + k.r, jt = k.c[i] * y - k.s[i] * x;
  // radical line: 2 (j_s − R) s + 2 j_z z = j_s² + j_t² + j_z² + L_a² − L_b² − R², z = α + β s
  const T inv = T(1) / (T(2) * z);
  const T alpha = (js * js + jt * jt + z * z + k.k) * inv, beta = T(2) * (k.R - js) * inv;
  // (1 + β²) s² + 2 (αβ − R) s + (R² + α² − L_a²) = 0, the larger root
  const T qa = T(1) + beta * beta, qb = alpha * beta - k.R, qc = k.R * k.R + alpha * alpha - k.a2;
  const T disc = qb * qb - qa * qc;
  if (!(disc >= T(0))) return false;
  const T s = (sqrt(disc) - qb) / qa;
  theta = atan2(-(alpha + beta * s), s - k.R);
  return true;
}

template <class T>
bool inverse_kinematics(const Invariants<T>& k, const T p[3], T theta[3]) {
  if (p[2] == T(0)) return false;
  for (int i = 0; i < 3; ++i)
    if (!leg_angle(k, i, p[0], p[1], p[2], theta[i])) return false;
  return true;
}

}  // namespace handwritten::rotary_delta

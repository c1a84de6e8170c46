// Hand-written closed forms for the prismatic (linear) delta robot of Colombo & Lentini
// (paper 001): what a careful firmware engineer writes by hand (Marlin / Klipper style), kept as
// the speed baseline for the generated kernels. Header-only C++17, templated on T (float, double),
// no heap, no exceptions, no Eigen. SI units. Indices 0..2 are the paper's 1..3.
//
// Frame and conventions as in models/prismatic_delta.yaml: X from B1 to B2, Y towards B3, Z up, carts above the
// platform. Every leg is reduced to one "tower" (a_i, b_i) = B_i − (platform joint offset): the
// platform centre x lies at distance l from (a_i, b_i, q_i).
//
// Operation counts per call (add/sub, mul, div, sqrt; comparisons and negations not counted):
//   inverse_kinematics      15 add,  6 mul, 0 div, 3 sqrt
//   forward_kinematics      20 add, 22 mul, 1 div, 1 sqrt
//   inverse_dynamics_task   52 add, 71 mul, 4 div, 3 sqrt
// (checked by PrismaticDeltaHandwritten.OperationCountsAsDocumented with a counting scalar;
// make_invariants runs once and is not counted).
#pragma once

#include <cmath>

namespace handwritten::prismatic_delta {

/// Geometry [m], masses [kg] and gravity [m/s²]; defaults: Anycubic Kossel geometry, paper's masses.
template <class T>
struct Params {
  T s_B = T(0.218);    ///< [m] side of the base triangle
  T s_P = T(0.050);    ///< [m] side of the platform triangle
  T l = T(0.218);      ///< [m] rod length
  T m_cart = T(0.25);  ///< [kg] each cart
  T m_link = T(0.02);  ///< [kg] each of the six rods
  T m_plat = T(0.5);   ///< [kg] platform
  T g = T(9.81);       ///< [m/s²]
};

/// Invariants computed once from the parameters (like Klipper's delta kinematics object).
template <class T>
struct Invariants {
  T tower_x[3], tower_y[3];  ///< [m] (a_i, b_i): rail XY minus the platform joint offset
  T l2;                      ///< [m²] l²
  T n11, n12, n21, n22;      ///< [1/m] inverse of 2 [[a1−a2, b1−b2], [a1−a3, b1−b3]] (radical planes)
  T k2, k3;                  ///< [m²] (a1² + b1²) − (a_i² + b_i²), zero for a symmetric layout
  T m_c;                     ///< [kg] lumped cart mass m_cart + m_link
  T half_M_p;                ///< [kg] half the lumped platform mass (m_plat + 3 m_link)/2
  T g;                       ///< [m/s²]
};

/// Builds the invariants: tower positions from the equilateral triangles of side s_B − s_P (eq. 2).
template <class T>
Invariants<T> make_invariants(const Params<T>& p) {
  Invariants<T> k{};
  const T d = p.s_B - p.s_P;
  using std::sqrt;
  const T r3 = sqrt(T(3));
  const T ax[3] = {-d / T(2), d / T(2), T(0)};
  const T ay[3] = {-d / (T(2) * r3), -d / (T(2) * r3), d / r3};
  for (int i = 0; i < 3; ++i) {
    k.tower_x[i] = ax[i];
    k.tower_y[i] = ay[i];
  }
  k.l2 = p.l * p.l;
  const T m11 = T(2) * (ax[0] - ax[1]), m12 = T(2) * (ay[0] - ay[1]);
  const T m21 = T(2) * (ax[0] - ax[2]), m22 = T(2) * (ay[0] - ay[2]);
  const T det = m11 * m22 - m12 * m21;
  k.n11 = m22 / det;
  k.n12 = -m12 / det;
  k.n21 = -m21 / det;
  k.n22 = m11 / det;
  const T r1 = ax[0] * ax[0] + ay[0] * ay[0];
  k.k2 = r1 - (ax[1] * ax[1] + ay[1] * ay[1]);
  k.k3 = r1 - (ax[2] * ax[2] + ay[2] * ay[2]);
  k.m_c = p.m_cart + p.m_link;
  k.half_M_p = (p.m_plat + T(3) * p.m_link) / T(2);
  k.g = p.g;
  return k;
}

/// Inverse kinematics (eq. 6, + branch), Marlin's delta IK: q_i [m] = z + √(l² − ρ_i²) from the
/// platform centre x [m]; false if a rod cannot reach. 15 add, 6 mul, 3 sqrt.
template <class T>
bool inverse_kinematics(const Invariants<T>& k, const T x[3], T q[3]) {
  using std::sqrt;
  T out[3];
  for (int i = 0; i < 3; ++i) {
    const T dx = x[0] - k.tower_x[i], dy = x[1] - k.tower_y[i];
    const T r = k.l2 - dx * dx - dy * dy;
    if (!(r > T(0))) return false;  // q is written only on success
    out[i] = x[2] + sqrt(r);
  }
  for (int i = 0; i < 3; ++i) q[i] = out[i];
  return true;
}

/// Forward kinematics: the three-spheres intersection of §3.1 in closed form. With w = z − q1 and
/// h_i = q_i − q1, sphere i minus sphere 1 is a plane 2(a1−a_i)x + 2(b1−b_i)y = k_i − h_i² + 2h_i w,
/// so (x, y) is affine in w; sphere 1 then gives A w² + 2B w + C = 0 with A ≥ 1; the platform hangs
/// below the carts, the lower root. x [m] from q [m]; false if the spheres do not meet or the lower
/// point is not below every cart. 20 add, 22 mul, 1 div, 1 sqrt.
template <class T>
bool forward_kinematics(const Invariants<T>& k, const T q[3], T x[3]) {
  using std::sqrt;
  const T h2 = q[1] - q[0], h3 = q[2] - q[0];
  const T r2 = k.k2 - h2 * h2, r3 = k.k3 - h3 * h3;
  const T x0 = k.n11 * r2 + k.n12 * r3, y0 = k.n21 * r2 + k.n22 * r3;  // (x, y) at w = 0
  const T x1 = T(2) * (k.n11 * h2 + k.n12 * h3);                       // dx/dw
  const T y1 = T(2) * (k.n21 * h2 + k.n22 * h3);                       // dy/dw
  const T ex = x0 - k.tower_x[0], ey = y0 - k.tower_y[0];
  const T A = T(1) + x1 * x1 + y1 * y1;
  const T B = ex * x1 + ey * y1;
  const T C = ex * ex + ey * ey - k.l2;
  const T disc = B * B - A * C;
  if (!(disc > T(0))) return false;
  const T w = -(B + sqrt(disc)) / A;
  if (!(w < T(0) && w < h2 && w < h3)) return false;
  x[0] = x0 + x1 * w;
  x[1] = y0 + y1 * w;
  x[2] = q[0] + w;
  return true;
}

/// Inverse dynamics of the lumped model from the platform motion x [m], xd [m/s], xdd [m/s²]:
/// eq. 6 (IK), eq. 7, eq. 8 (with its sign corrected, + w), λ by eq. 13, Q by eq. 14 — actuator
/// forces Q [N] along +Z and multipliers lambda [N/m]. Divides only by the three rod heights
/// s_i = q_i − z and by det J_x; false outside the workspace or at det J_x = 0.
/// 52 add, 71 mul, 4 div, 3 sqrt.
template <class T>
bool inverse_dynamics_task(const Invariants<T>& k, const T x[3], const T xd[3], const T xdd[3], T Q[3],
                           T lambda[3]) {
  using std::sqrt;
  T d[3][3];  // rows of J_x: d_i = (dx, dy, −s_i)
  T qdd[3];
  const T v2 = xd[0] * xd[0] + xd[1] * xd[1];
  for (int i = 0; i < 3; ++i) {
    const T dx = x[0] - k.tower_x[i], dy = x[1] - k.tower_y[i];
    const T r = k.l2 - dx * dx - dy * dy;
    if (!(r > T(0))) return false;
    const T s = sqrt(r);  // q_i − z (eq. 6)
    const T inv_s = T(1) / s;
    const T e = (dx * xd[0] + dy * xd[1]) * inv_s;  // ż − q̇_i  (eq. 7)
    // eq. 8: (z − q_i) q̈_i = d_i·ẍ + ẋ² + ẏ² + (ż − q̇_i)²
    qdd[i] = xdd[2] - (dx * xdd[0] + dy * xdd[1] + v2 + e * e) * inv_s;
    d[i][0] = dx;
    d[i][1] = dy;
    d[i][2] = -s;
  }
  // J_xᵀ⁻¹ = cof(J_x) / det J_x; row i of the cofactor matrix is d_{i+1} × d_{i+2}.
  T c[3][3];
  for (int i = 0; i < 3; ++i) {
    const T* a = d[(i + 1) % 3];
    const T* b = d[(i + 2) % 3];
    c[i][0] = a[1] * b[2] - a[2] * b[1];
    c[i][1] = a[2] * b[0] - a[0] * b[2];
    c[i][2] = a[0] * b[1] - a[1] * b[0];
  }
  const T det = d[0][0] * c[0][0] + d[0][1] * c[0][1] + d[0][2] * c[0][2];
  if (det == T(0)) return false;
  const T scale = k.half_M_p / det;
  const T fz = xdd[2] + k.g;  // ẍ + g ẑ
  for (int i = 0; i < 3; ++i) {
    lambda[i] = scale * (c[i][0] * xdd[0] + c[i][1] * xdd[1] + c[i][2] * fz);  // eq. 13
    Q[i] = k.m_c * (qdd[i] + k.g) + T(2) * lambda[i] * d[i][2];                 // eq. 14: 2 J_q λ
  }
  return true;
}

}  // namespace handwritten::prismatic_delta

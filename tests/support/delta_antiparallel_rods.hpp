// An exactly singular state of the (symmetric or zero-trim calibrated) prismatic delta, built
// from the independent reference's geometry (tests/reference/prismatic_delta_reference.hpp):
// the platform centre above the midpoint of columns 1 and 2 (where leg i's rod would be vertical,
// c_i = B_i − P_i), carriage 1 below the platform joints by dz and carriage 2 above by dz, so
// that rods 1 and 2 are antiparallel, d_2 = −d_1, and Γ_dep = 2 [d_1; d_2; d_3] has two parallel
// rows (a direct-kinematics singularity: a force along d_1 ⊥ … is carried by nothing, and
// det Γ_dep = 0). The √3 of the triangles is rounded, so the kernels' determinant comes out a
// few units of rounding, not 0: an exact-zero check lets it through with forces of order 1e14.
#pragma once

#include "prismatic_delta_reference.hpp"

#include <array>
#include <cmath>

namespace delta_singular {

/// q1 q2 q3 x y z of the state (the reference's default geometry), at rest.
inline std::array<double, 6> antiparallel_rods(const reference::prismatic_delta::Params& p, double z = 0.1) {
  namespace ref = reference::prismatic_delta;
  const Eigen::Vector3d c1 = ref::triangle_vertex(p.s_B, 0) - ref::triangle_vertex(p.s_P, 0);
  const Eigen::Vector3d c2 = ref::triangle_vertex(p.s_B, 1) - ref::triangle_vertex(p.s_P, 1);
  const Eigen::Vector3d c3 = ref::triangle_vertex(p.s_B, 2) - ref::triangle_vertex(p.s_P, 2);
  const Eigen::Vector3d centre = (c1 + c2) / 2;
  const double h = (centre - c1).norm(), h3 = (centre - c3).norm();
  const double dz = std::sqrt(p.l * p.l - h * h), dz3 = std::sqrt(p.l * p.l - h3 * h3);
  return {z - dz, z + dz, z + dz3, centre[0], centre[1], z};
}

}  // namespace delta_singular

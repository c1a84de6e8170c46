// One kernel through the C++ template, one through the C ABI, each checked against values
// worked out by hand from the model's geometry (consumer_3rpr.yaml: R_b = 0.4, r_p = 0.1):
// B1 = (0, 0.4), B2 = (-0.2*sqrt(3), -0.2), B3 = (0.2*sqrt(3), -0.2); at phi = 0 the platform
// joints sit at P1 = c + (0.05*sqrt(3), 0.05), P2 = c + (-0.05*sqrt(3), 0.05), P3 = c + (0, -0.1).
#include "acme_consumer_3rpr.h"
#include "check.hpp"
#include "inverse.hpp"

#include <cmath>
#include <cstdio>

int main() {
  bool ok = true;
  // C++ (inverse.cpp): the inverse kinematics at c = (0.05, 0), phi = 0.
  //   L1^2 = (0.05 + 0.05*sqrt(3))^2 + 0.35^2 = 0.01 + 0.005*sqrt(3) + 0.1225 = 0.1325 + 0.005*sqrt(3)
  //   L2^2 = (0.05 + 0.15*sqrt(3))^2 + 0.25^2 = 0.07 + 0.015*sqrt(3) + 0.0625 = 0.1325 + 0.015*sqrt(3)
  //   L3^2 = (0.05 - 0.2*sqrt(3))^2 + 0.1^2 = 0.1225 - 0.02*sqrt(3) + 0.01 = 0.1325 - 0.02*sqrt(3)
  const double s3 = std::sqrt(3.0);
  std::array<double, 3> lengths{};
  ok &= leg_lengths(0.05, 0.0, 0.0, lengths);
  ok &= close(lengths[0], std::sqrt(0.1325 + 0.005 * s3), "C++ inverse_kinematics L1");
  ok &= close(lengths[1], std::sqrt(0.1325 + 0.015 * s3), "C++ inverse_kinematics L2");
  ok &= close(lengths[2], std::sqrt(0.1325 - 0.02 * s3), "C++ inverse_kinematics L3");

  // C ABI: the forward kinematics from three legs of sqrt(0.13) (NULL: the model's parameters)
  // is the centred pose (0, 0, 0).
  const double legs[3] = {std::sqrt(0.13), std::sqrt(0.13), std::sqrt(0.13)};
  double pose[3] = {1, 1, 1};
  const int c_status = acme_consumer_3rpr_forward_kinematics_d(nullptr, legs, pose);
  ok &= c_status == MECHGEN_OK;
  ok &= close(pose[0], 0.0, "C forward_kinematics x");
  ok &= close(pose[1], 0.0, "C forward_kinematics y");
  ok &= close(pose[2], 0.0, "C forward_kinematics phi");
  std::printf("%s\n", ok ? "consumer: ok" : "consumer: FAILED");
  return ok ? 0 : 1;
}

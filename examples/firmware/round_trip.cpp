// The same robot through the C++ kernels: Params<float> holds the geometry (here the model's
// defaults), and the kernel is a template instantiated for float.
#include "round_trip.h"

#include <prismatic_delta/prismatic_delta.hpp>

#include <array>

extern "C" float round_trip_error(const float pose[3], const float carts[3]) {
  namespace delta = mechgen::prismatic_delta;
  const delta::Params<float> geometry{};
  const std::array<float, 3> q{carts[0], carts[1], carts[2]};
  std::array<float, 3> back{};
  if (delta::forward_kinematics(geometry, q, back) != mechgen::Status::ok) return 1.0f;
  float worst = 0.0f;
  for (int k = 0; k < 3; ++k) {
    const float d = back[k] > pose[k] ? back[k] - pose[k] : pose[k] - back[k];
    if (d > worst) worst = d;
  }
  return worst;
}

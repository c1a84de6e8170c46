#include "derive/strategies/strategies.hpp"

namespace mechgen {

ActuatedPairing pair_equations_with_actuated(const Derivation& d) {
  const size_t n = d.q_ind.size();
  if (d.closure.size() != n) return {{}, "as many closure equations as actuated coordinates are needed"};
  ActuatedPairing pairing;
  std::vector<bool> taken(n, false);
  for (size_t i = 0; i < n; ++i) {
    int which = -1;
    for (size_t j = 0; j < n; ++j) {
      if (!d.closure[i].has(d.q_ind[j])) continue;
      if (which >= 0) return {{}, "closure equation " + std::to_string(i + 1) + " couples several actuated coordinates"};
      which = static_cast<int>(j);
    }
    if (which < 0 || taken[which]) return {{}, "the closure equations do not pair off with the actuated coordinates"};
    taken[which] = true;
    pairing.coordinate_of_equation.push_back(static_cast<size_t>(which));
  }
  return pairing;
}

const std::vector<InverseKinematicsStrategy>& inverse_kinematics_strategies() {
  static const std::vector<InverseKinematicsStrategy> strategies = {
      try_quadratic_inverse,  // first: the models it solves keep their generated code
      try_trigonometric_inverse,
  };
  return strategies;
}

const std::vector<DirectKinematicsStrategy>& direct_kinematics_strategies() {
  static const std::vector<DirectKinematicsStrategy> strategies = {
      try_affine_difference_direct,
  };
  return strategies;
}

}  // namespace mechgen

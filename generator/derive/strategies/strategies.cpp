#include "derive/strategies/strategies.hpp"

namespace mechgen {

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

// Derivation strategies: closed forms that a class of mechanisms admits, each tried on the
// model's equations (never on its name). A new closed form is one new file in this folder
// and one line in the registry of its kind (strategies.cpp).
//
// Each strategy reads the Derivation's closure and coordinates and either returns its
// solution or says, in one sentence, why it does not apply (for `mechgen check`).
#pragma once

#include "derive/derivation.hpp"
#include "model/kernel.hpp"

#include <ginac/ginac.h>

#include <optional>
#include <string>
#include <vector>

namespace mechgen {

/// An inverse kinematics in closed form: q_ind as expressions of q_dep (and parameters).
struct InverseKinematicsResult {
  std::vector<GiNaC::ex> actuated;  ///< in q_ind order; empty when the strategy does not apply
  std::string why_not;              ///< when it does not apply
  std::string equation;             ///< what the kernel solves, for its header (when it applies)
};

using InverseKinematicsStrategy = InverseKinematicsResult (*)(const Derivation& d);

/// A direct kinematics in closed form: the dependent coordinates as the outputs of a
/// straight-line program of the actuated ones (its intermediates in `bindings`).
struct DirectKinematicsResult {
  std::vector<Binding> bindings;
  std::vector<GiNaC::ex> dependent;  ///< in q_dep order
};

/// Returns nullopt when the model does not ask for this closed form; throws ModelError (at
/// the model's request) when it asks and the closure does not allow it.
using DirectKinematicsStrategy = std::optional<DirectKinematicsResult> (*)(const Derivation& d);

/// In the order they are tried; the first that applies is taken.
const std::vector<InverseKinematicsStrategy>& inverse_kinematics_strategies();
const std::vector<DirectKinematicsStrategy>& direct_kinematics_strategies();

/// Each closure equation paired with the one actuated coordinate it holds, which a
/// closed-form inverse solves it for (coordinate_of_equation[i] = the index in q_ind), or why
/// the equations do not pair off that way.
struct ActuatedPairing {
  std::vector<size_t> coordinate_of_equation;
  std::string why_not;
};
ActuatedPairing pair_equations_with_actuated(const Derivation& d);

// The strategies (one file each).

/// Each closure equation holds one actuated coordinate, at most quadratically: the root on
/// the model's branch (quadratic_inverse.cpp).
InverseKinematicsResult try_quadratic_inverse(const Derivation& d);

/// Each closure equation holds one actuated angle θ as A cos θ + B sin θ + C: the root
/// atan2(B, A) ± acos(−C/√(A² + B²)) on the model's branch (trigonometric_inverse.cpp).
InverseKinematicsResult try_trigonometric_inverse(const Derivation& d);

/// Closure equations with one constant Hessian in the dependent coordinates (spheres of equal
/// radius): affine differences, then one quadratic (affine_difference_direct.cpp).
std::optional<DirectKinematicsResult> try_affine_difference_direct(const Derivation& d);

}  // namespace mechgen

// The derivation: a Model → closure Γ, its Jacobians, γ, the explicit inverse kinematics
// where it exists, the Lagrangian dynamics — and from them the list of kernels.
//
// Everything here is symbolic (GiNaC) and generic: nothing depends on which model it is.
// The mathematics is written up in docs/architecture.md ("The mathematics").
#pragma once

#include "model/kernel.hpp"
#include "model/model.hpp"

#include <optional>
#include <string>
#include <vector>

namespace mechgen {

/// The symbolic quantities of a model, derived once and shared by its kernels.
struct Derivation {
  const Model* model = nullptr;
  std::vector<GiNaC::symbol> q_ind, q_dep;        ///< coordinates (actuated, dependent)
  std::vector<GiNaC::symbol> q_ind_d, q_dep_d;    ///< their first derivatives (name_d)
  std::vector<GiNaC::symbol> q_ind_dd, q_dep_dd;  ///< their second derivatives (name_dd)
  std::vector<GiNaC::ex> closure;                 ///< Γ_i(q): one per distance, three per coincidence
  std::vector<size_t> constraint_row;             ///< the first closure row of each constraint
  GiNaC::matrix gamma_ind, gamma_dep;             ///< ∂Γ/∂q_ind (m×n), ∂Γ/∂q_dep (m×m)
  std::vector<GiNaC::ex> gamma2;                  ///< γ_i = Σ_jk ∂²Γ_i/∂q_j∂q_k q̇_j q̇_k
  /// q_ind as expressions of q_dep, when a closed-form strategy (derive/strategies/) solves
  /// the closure for them; empty otherwise (then there is no explicit IK).
  std::vector<GiNaC::ex> inverse_kinematics;
  std::string inverse_kinematics_equation;  ///< what the strategy that gave it solves
  std::string inverse_kinematics_note;  ///< why there is none, when there is none
  bool has_dynamics = false;
  GiNaC::ex kinetic_energy, potential_energy;  ///< T(q, q̇), U(q)
  /// E = d/dt ∂T/∂q̇ − ∂T/∂q + ∂U/∂q = M q̈ + h + ∂U/∂q, in [q_ind; q_dep] order.
  std::vector<GiNaC::ex> generalized_forces;
  /// The same per body group (model.groups() order); they sum to generalized_forces.
  std::vector<std::vector<GiNaC::ex>> group_forces;

  std::vector<Kernel> kernels;
  bool planned = false;  ///< the plan stage has chosen every linear system's pivots
};

/// Derives every quantity and kernel of the model. Throws std::runtime_error with the
/// model file's location when the model cannot be derived (e.g. a singular home pose).
Derivation derive(const Model& model);

/// All coordinates in [actuated; dependent] order, and likewise for rates and accelerations.
std::vector<GiNaC::symbol> all_coordinates(const Derivation& d);

}  // namespace mechgen

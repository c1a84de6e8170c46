// The generic kernel builder that build_kernels (kernels.hpp) runs: which coordinates are a
// kernel's inputs, what replaces the rest, and the symbolic kernels themselves. Internal to
// derive/: the kinematic kernels are built in kernels.cpp, the dynamics in dynamics_kernels.cpp.
#pragma once

#include "derive/derivation.hpp"

#include <initializer_list>
#include <string>
#include <vector>

namespace mechgen::kernel_building {

/// The unit of a coordinate, or of its rate (name_d) or acceleration (name_dd).
std::string unit_of(const Model& model, const std::string& name);

/// The inputs named by the symbols of the lists, in order, with their units.
std::vector<Variable> inputs(const Model& model, std::initializer_list<const std::vector<GiNaC::symbol>*> lists);

void add_outputs(const Model& model, Kernel& k, const std::vector<GiNaC::symbol>& names,
                 const std::vector<GiNaC::ex>& values);

/// Binds values[i] to targets[i] in k, in order.
void bind_all(Kernel& k, const std::vector<GiNaC::symbol>& targets, const std::vector<GiNaC::ex>& values);

/// The entries of A (scaled) as outputs NAME_i_j, row-major, 1-based.
void matrix_outputs(Kernel& k, const std::string& name, const GiNaC::matrix& A, const GiNaC::ex& scale);

/// A kernel with its name and the model's citation for it (from its `references`).
Kernel make_kernel(KernelId id, std::string summary, std::string equation, std::vector<Variable> inputs);

std::vector<Variable> join(std::vector<Variable> a, const std::vector<Variable>& b);

class KernelBuilder {
 public:
  explicit KernelBuilder(Derivation& d);
  void build();

 private:
  // kinematics (kernels.cpp)
  std::vector<Variable> task_pose() const;
  GiNaC::matrix gamma_ind() const;
  GiNaC::matrix gamma_dep() const;
  std::vector<GiNaC::ex> gamma2() const;
  void closure();
  void jacobians();
  void singularity();
  void inverse_kinematics();
  void make_newton(Kernel& k);
  void forward_kinematics();
  void bind_inverse_rates(Kernel& k);
  void bind_forward_rates(Kernel& k);
  std::vector<GiNaC::ex> inverse_accelerations(Kernel& k);
  std::vector<GiNaC::ex> forward_accelerations(Kernel& k);
  void inverse_velocity();
  void forward_velocity();
  void inverse_acceleration();
  void forward_acceleration();

  // inverse dynamics (dynamics_kernels.cpp)
  void dynamics();
  void rod_tension();
  std::vector<GiNaC::ex> add_forces(Kernel& k, const std::vector<GiNaC::ex>& E, const GiNaC::matrix& g_ind,
                                    const GiNaC::matrix& g_dep, bool with_multipliers, bool split = false);
  std::vector<GiNaC::ex> task_forces() const;
  std::vector<GiNaC::ex> bind_task_dynamics(Kernel& k);

  // forward dynamics (dynamics_kernels.cpp)
  void forward_dynamics_kernels();
  GiNaC::matrix bind_rate_map(Kernel& k);
  GiNaC::matrix reduced_mass_matrix(const GiNaC::matrix& G_dep);
  void bind_forward_dynamics(Kernel& k);

  Derivation& d_;
  const Model& model_;
  bool explicit_ik_ = false, square_ = false;
  GiNaC::exmap ik_;
  std::vector<GiNaC::symbol> forces_;  ///< Q1..Qn, the actuator forces forward dynamics takes
};

}  // namespace mechgen::kernel_building

// The kernels a model can have, by identity: every stage refers to a kernel by its KernelId,
// and only the command line (a user's text) and the emitted names go through strings.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

namespace mechgen {

enum class KernelId {
  closure,
  jacobians,
  singularity,
  inverse_kinematics,
  forward_kinematics,
  inverse_velocity,
  forward_velocity,
  inverse_acceleration,
  forward_acceleration,
  inverse_dynamics,
  inverse_dynamics_task,
  inverse_dynamics_joint,
  mass_matrix,
  forward_dynamics,
  forward_dynamics_joint,
  static_forces,
  energy,
  power,
  rod_tension,
};

/// The kernel's name in emitted code, file names and on the command line.
std::string_view kernel_name(KernelId id);

/// The kernel of that name, if there is one.
std::optional<KernelId> kernel_id(std::string_view name);

/// Every kernel, in the order a model's kernels are built and emitted.
const std::vector<KernelId>& all_kernel_ids();

}  // namespace mechgen

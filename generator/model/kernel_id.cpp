#include "model/kernel_id.hpp"

namespace mechgen {

namespace {

struct Entry {
  KernelId id;
  std::string_view name;
};

constexpr Entry entries[] = {
    {KernelId::closure, "closure"},
    {KernelId::jacobians, "jacobians"},
    {KernelId::singularity, "singularity"},
    {KernelId::inverse_kinematics, "inverse_kinematics"},
    {KernelId::forward_kinematics, "forward_kinematics"},
    {KernelId::inverse_velocity, "inverse_velocity"},
    {KernelId::forward_velocity, "forward_velocity"},
    {KernelId::inverse_acceleration, "inverse_acceleration"},
    {KernelId::forward_acceleration, "forward_acceleration"},
    {KernelId::inverse_dynamics, "inverse_dynamics"},
    {KernelId::inverse_dynamics_task, "inverse_dynamics_task"},
    {KernelId::inverse_dynamics_joint, "inverse_dynamics_joint"},
    {KernelId::mass_matrix, "mass_matrix"},
    {KernelId::forward_dynamics, "forward_dynamics"},
    {KernelId::forward_dynamics_joint, "forward_dynamics_joint"},
    {KernelId::static_forces, "static_forces"},
    {KernelId::energy, "energy"},
    {KernelId::power, "power"},
    {KernelId::rod_tension, "rod_tension"},
};

}  // namespace

std::string_view kernel_name(KernelId id) {
  for (const Entry& e : entries)
    if (e.id == id) return e.name;
  return "";
}

std::optional<KernelId> kernel_id(std::string_view name) {
  for (const Entry& e : entries)
    if (e.name == name) return e.id;
  return std::nullopt;
}

const std::vector<KernelId>& all_kernel_ids() {
  static const std::vector<KernelId> ids = [] {
    std::vector<KernelId> v;
    for (const Entry& e : entries) v.push_back(e.id);
    return v;
  }();
  return ids;
}

}  // namespace mechgen

#include "simulate_setup.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <stdexcept>

namespace mechgen::cli {

namespace {

std::vector<std::string> names_of(const std::vector<Coordinate>& coordinates, const std::string& suffix) {
  std::vector<std::string> names;
  for (const Coordinate& c : coordinates) names.push_back(c.name + suffix);
  return names;
}

std::vector<std::string> concatenated(std::initializer_list<std::vector<std::string>> parts) {
  std::vector<std::string> all;
  for (const auto& part : parts) all.insert(all.end(), part.begin(), part.end());
  return all;
}

std::string joined(const char* const* names, int n) {
  std::string text;
  for (int i = 0; i < n; ++i) text += (i ? " " : "") + std::string(names[i]);
  return text;
}

/// The slots' names: q, x, q_d, x_d, then the forces (forward_dynamics_joint's other inputs).
std::vector<std::string> slot_names(const Model& model, const std::vector<std::string>& forces) {
  return concatenated({names_of(model.actuated, ""), names_of(model.dependent, ""), names_of(model.actuated, "_d"),
                       names_of(model.dependent, "_d"), forces});
}

/// The compiled kernel `name`, each of whose inputs is one of `slots`, and whose outputs start
/// with `outputs` and number at least `min_outputs`; throws naming the library otherwise.
GatheredKernel simulation_kernel(const CompiledModel& compiled, const std::string& name,
                                 const std::vector<std::string>& slots, const std::vector<std::string>& outputs,
                                 int min_outputs = 1) {
  for (int k = 0; k < compiled.info->n_kernels; ++k) {
    const mechgen_kernel_info& kernel = compiled.info->kernels[k];
    if (name != kernel.name) continue;
    GatheredKernel gathered{&kernel, {}};
    bool fits = kernel.n_out >= static_cast<int>(outputs.size()) && kernel.n_out >= min_outputs;
    for (std::size_t i = 0; fits && i < outputs.size(); ++i) fits = outputs[i] == kernel.output_names[i];
    for (int i = 0; fits && i < kernel.n_in; ++i) {
      const auto slot = std::find(slots.begin(), slots.end(), kernel.input_names[i]);
      fits = slot != slots.end();
      gathered.from.push_back(static_cast<std::size_t>(slot - slots.begin()));
    }
    if (!fits)
      throw std::runtime_error(compiled.library + ": kernel " + name + " (inputs " +
                               joined(kernel.input_names, kernel.n_in) + "; outputs " +
                               joined(kernel.output_names, kernel.n_out) + ") is not the one simulate calls");
    return gathered;
  }
  throw std::runtime_error(compiled.library + " has no kernel " + name + ", which simulate needs");
}

/// forward_dynamics_joint's inputs besides the coordinates and rates: the n actuator forces.
std::vector<std::string> force_names(const CompiledModel& compiled, const Model& model) {
  const std::vector<std::string> state = slot_names(model, {});
  std::vector<std::string> forces;
  bool found = false;
  for (int k = 0; k < compiled.info->n_kernels; ++k) {
    const mechgen_kernel_info& kernel = compiled.info->kernels[k];
    if (std::string("forward_dynamics_joint") != kernel.name) continue;
    found = true;
    for (int i = 0; i < kernel.n_in; ++i)
      if (std::find(state.begin(), state.end(), kernel.input_names[i]) == state.end())
        forces.push_back(kernel.input_names[i]);
  }
  if (!found) throw std::runtime_error(compiled.library + " has no kernel forward_dynamics_joint, which simulate needs");
  if (forces.size() != model.actuated.size())
    throw std::runtime_error(compiled.library + ": forward_dynamics_joint takes " + std::to_string(forces.size()) +
                             " forces besides the coordinates and rates, not one per actuated coordinate");
  return forces;
}

SimulationKernels find_simulation_kernels(const CompiledModel& compiled, const Model& model,
                                          const std::vector<std::string>& slots) {
  SimulationKernels k;
  k.dynamics = simulation_kernel(compiled, "forward_dynamics_joint", slots, names_of(model.actuated, "_dd"));
  k.kinematics = simulation_kernel(compiled, "forward_kinematics", slots, names_of(model.dependent, ""));
  k.velocity = simulation_kernel(compiled, "forward_velocity", slots, names_of(model.dependent, "_d"));
  k.energy = simulation_kernel(compiled, "energy", slots, {"T", "U"});
  k.closure = simulation_kernel(compiled, "closure", slots, {});
  k.dynamics_warm = compiled_warm_kernel(compiled, "forward_dynamics_joint");
  k.kinematics_warm = compiled_warm_kernel(compiled, "forward_kinematics");
  return k;
}

/// --target NAME=VALUE for an actuated coordinate.
void apply_target(const Model& model, const std::string& assignment, std::vector<double>& target) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos) throw UsageError("--target expects NAME=VALUE, got '" + assignment + "'");
  const std::string name = assignment.substr(0, eq);
  const double value = real_value("--target " + name, assignment.substr(eq + 1));
  for (std::size_t i = 0; i < model.actuated.size(); ++i)
    if (model.actuated[i].name == name) return void(target[i] = value);
  throw UsageError("--target: the model has no actuated coordinate '" + name + "'");
}

/// --set-initial NAME=VALUE for an actuated coordinate (NAME) or its rate (NAME_d).
void apply_initial(const Model& model, const std::string& assignment, std::vector<double>& q, std::vector<double>& q_d) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos) throw UsageError("--set-initial expects NAME=VALUE, got '" + assignment + "'");
  const std::string name = assignment.substr(0, eq);
  const double value = real_value("--set-initial " + name, assignment.substr(eq + 1));
  for (std::size_t i = 0; i < model.actuated.size(); ++i) {
    if (model.actuated[i].name == name) return void(q[i] = value);
    if (model.actuated[i].name + "_d" == name) return void(q_d[i] = value);
  }
  for (const Coordinate& c : model.dependent)
    if (c.name == name || c.name + "_d" == name)
      throw UsageError("--set-initial " + name + ": a dependent coordinate follows from the actuated ones");
  throw UsageError("--set-initial: the model has no actuated coordinate or rate '" + name + "'");
}

/// The --forces table: a header `time,<force names in any order>` (other columns ignored), then
/// rows with strictly increasing times. Returns rows of time, Q1..Qn in the kernel's order.
std::vector<double> read_force_table(const std::string& path, const std::vector<std::string>& force_names) {
  std::ifstream file;
  if (path != "-") {
    file.open(path);
    if (!file) throw IoError("cannot read " + path + ": " + std::strerror(errno));
  }
  std::istream& in = path == "-" ? std::cin : file;
  const std::string where = path == "-" ? "<stdin>" : path;
  std::string line;
  if (!std::getline(in, line)) throw UsageError(where + ": the forces table is empty (it needs a header)");
  const std::vector<std::string> header = split_csv(line);
  std::vector<std::size_t> column;
  for (const std::string& wanted : concatenated({{"time"}, force_names})) {
    std::size_t found = header.size();
    for (std::size_t c = 0; c < header.size(); ++c)
      if (header[c] == wanted) found = c;
    if (found == header.size()) throw UsageError(where + ": the forces table has no column '" + wanted + "'");
    column.push_back(found);
  }
  std::vector<double> table;
  for (int row = 2; std::getline(in, line); ++row) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> fields = split_csv(line);
    const std::string at = where + ":" + std::to_string(row);
    for (std::size_t c : column) {
      if (c >= fields.size()) throw UsageError(at + ": too few columns");
      table.push_back(real_value(at + ", column '" + header[c] + "'", fields[c]));
    }
    const std::size_t stride = column.size();
    if (table.size() > stride && !(table[table.size() - stride] > table[table.size() - 2 * stride]))
      throw UsageError(at + ": the times must increase strictly");
  }
  if (table.empty()) throw UsageError(where + ": the forces table has no rows");
  return table;
}

/// The inputs of `kernel` gathered from the slot values.
std::vector<double> gather(const GatheredKernel& kernel, const std::vector<double>& slots) {
  std::vector<double> in;
  for (std::size_t from : kernel.from) in.push_back(slots[from]);
  return in;
}

/// --hold: the static forces at the initial pose (its dependent coordinates by forward
/// kinematics from the home pose), the feed-forward with which the PD law holds it without offset.
std::vector<double> hold_forces(const CompiledModel& compiled, const Model& model, const Setup& s,
                                const std::vector<std::string>& slots) {
  const std::size_t n = model.actuated.size(), m = model.dependent.size();
  const GatheredKernel statics = simulation_kernel(compiled, "static_forces", slots, {}, static_cast<int>(n));
  std::vector<double> values(3 * n + 2 * m, 0.0), pose(m), forces(static_cast<std::size_t>(statics.info->n_out));
  std::copy(s.initial_q.begin(), s.initial_q.end(), values.begin());
  std::vector<double> in = gather(s.kernels.kinematics, values);
  int code = s.kernels.kinematics_warm
                 ? s.kernels.kinematics_warm(s.parameters.data(), in.data(), s.home_dependent.data(), pose.data())
                 : s.kernels.kinematics.info->run_d(s.parameters.data(), in.data(), pose.data());
  if (code == MECHGEN_OK) {
    std::copy(pose.begin(), pose.end(), values.begin() + static_cast<long>(n));
    in = gather(statics, values);
    code = statics.info->run_d(s.parameters.data(), in.data(), forces.data());
  }
  if (code != MECHGEN_OK)
    throw UsageError(std::string("--hold: no static forces at the initial pose (") +
                     to_string(static_cast<Status>(code)) + ")");
  forces.resize(n);
  return forces;
}

}  // namespace

SimulateOptions parse_simulate_options(const std::vector<std::string>& args) {
  SimulateOptions o;
  std::vector<std::string> positional;
  int force_modes = 0;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--duration") o.duration = real_value(a, option_value(args, i));
    else if (a == "--dt") o.dt = real_value(a, option_value(args, i));
    else if (a == "--every") o.every = integer_value(a, option_value(args, i), 1, 1LL << 40);
    else if (a == "--kp") o.kp = real_value(a, option_value(args, i));
    else if (a == "--kd") o.kd = real_value(a, option_value(args, i));
    else if (a == "--free") o.forces = ForceMode::free, ++force_modes;
    else if (a == "--hold") o.forces = ForceMode::hold, ++force_modes;
    else if (a == "--forces") o.forces_file = option_value(args, i), o.forces = ForceMode::table, ++force_modes;
    else if (a == "--track") o.forces = ForceMode::track, ++force_modes;
    else if (a == "--target") o.targets.push_back(option_value(args, i));
    else if (a == "--move-time") o.move_time = real_value(a, option_value(args, i));
    else if (a == "--set") o.parameters.push_back(option_value(args, i));
    else if (a == "--set-initial") o.initial.push_back(option_value(args, i));
    else if (a == "--kernels") o.kernels = option_value(args, i);
    else if (a == "-o") o.output = option_value(args, i);
    else if (a == "--integrator") {
      const std::string name = option_value(args, i);
      if (name == "rk4") o.integrator = Integrator::rk4;
      else if (name == "semi_implicit_euler") o.integrator = Integrator::semi_implicit_euler;
      else throw UsageError("--integrator is rk4 or semi_implicit_euler, not '" + name + "'");
    } else if (!a.empty() && a[0] == '-' && a != "-") throw UsageError("unknown option " + a);
    else positional.push_back(a);
  }
  if (positional.size() != 1) throw UsageError("simulate needs one MODEL");
  o.model = positional[0];
  if (force_modes > 1) throw UsageError("--free, --forces, --hold and --track exclude each other");
  if (o.forces != ForceMode::track && (!o.targets.empty() || o.move_time >= 0))
    throw UsageError("--target and --move-time go with --track");
  if (!(o.dt > 0)) throw UsageError("--dt must be positive");
  if (!(o.duration >= 0)) throw UsageError("--duration must not be negative");
  if (o.duration / o.dt > 1e9) throw UsageError("--duration / --dt is over 10^9 steps");
  return o;
}

Setup prepare_simulation(const Model& model, const SimulateOptions& options) {
  const CompiledModel compiled = find_compiled_model(model, options.kernels);
  if (!compiled.info) throw std::runtime_error("simulate runs the compiled kernels: " + compiled.why_not);
  Setup s;
  s.options = options;
  const std::vector<std::string> forces = force_names(compiled, model);
  const std::vector<std::string> slots = slot_names(model, forces);
  s.kernels = find_simulation_kernels(compiled, model, slots);
  s.parameters = parameters_with(model, options.parameters);
  for (const Coordinate& c : model.actuated) s.initial_q.push_back(c.home.to_double());
  for (const Coordinate& c : model.dependent) s.home_dependent.push_back(c.home.to_double());
  s.initial_q_d.assign(s.initial_q.size(), 0.0);
  for (const std::string& a : options.initial) apply_initial(model, a, s.initial_q, s.initial_q_d);
  s.closure_count = static_cast<std::size_t>(s.kernels.closure.info->n_out);
  s.dependent_count = model.dependent.size();
  s.steps = std::lround(options.duration / options.dt);
  if (options.forces == ForceMode::table) s.force_table = read_force_table(options.forces_file, forces);
  if (options.forces == ForceMode::hold) s.hold_forces = hold_forces(compiled, model, s, slots);
  if (options.forces == ForceMode::track) {
    s.target_q = s.initial_q;
    for (const std::string& a : options.targets) apply_target(model, a, s.target_q);
    if (s.options.move_time < 0) s.options.move_time = options.duration;
    // its own slots q, q̇, q̈ (of the reference); its first outputs are the forces
    s.kernels.inverse_dynamics = simulation_kernel(
        compiled, "inverse_dynamics_joint",
        concatenated({names_of(model.actuated, ""), names_of(model.actuated, "_d"), names_of(model.actuated, "_dd")}),
        forces);
    s.kernels.inverse_dynamics_warm = compiled_warm_kernel(compiled, "inverse_dynamics_joint");
  }
  s.column_names = concatenated({{"time"}, names_of(model.actuated, ""), names_of(model.dependent, ""),
                                 names_of(model.actuated, "_d"), names_of(model.dependent, "_d"), forces,
                                 {"T", "U", "E", "closure"}});
  return s;
}

}  // namespace mechgen::cli

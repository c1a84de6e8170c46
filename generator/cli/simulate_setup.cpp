#include "simulate_setup.hpp"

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

/// The compiled kernel `name`, whose first inputs and outputs are the given names (its inputs all
/// of them unless `more_inputs` extra ones follow; its outputs at least these, and at least
/// `min_outputs`); throws naming the library otherwise.
const mechgen_kernel_info* simulation_kernel(const CompiledModel& compiled, const std::string& name,
                                             const std::vector<std::string>& inputs, std::size_t more_inputs,
                                             const std::vector<std::string>& outputs, int min_outputs = 1) {
  for (int k = 0; k < compiled.info->n_kernels; ++k) {
    const mechgen_kernel_info& kernel = compiled.info->kernels[k];
    if (name != kernel.name) continue;
    bool fits = kernel.n_in == static_cast<int>(inputs.size() + more_inputs) &&
                kernel.n_out >= static_cast<int>(outputs.size()) && kernel.n_out >= min_outputs;
    for (std::size_t i = 0; fits && i < inputs.size(); ++i) fits = inputs[i] == kernel.input_names[i];
    for (std::size_t i = 0; fits && i < outputs.size(); ++i) fits = outputs[i] == kernel.output_names[i];
    if (!fits)
      throw std::runtime_error(compiled.library + ": kernel " + name + " (inputs " +
                               joined(kernel.input_names, kernel.n_in) + "; outputs " +
                               joined(kernel.output_names, kernel.n_out) + ") is not the one simulate calls");
    return &kernel;
  }
  throw std::runtime_error(compiled.library + " has no kernel " + name + ", which simulate needs");
}

SimulationKernels find_simulation_kernels(const CompiledModel& compiled, const Model& model) {
  const auto q = names_of(model.actuated, ""), x = names_of(model.dependent, "");
  const auto q_d = names_of(model.actuated, "_d"), x_d = names_of(model.dependent, "_d");
  SimulationKernels k;
  // inputs q, q̇, then one force per actuated coordinate; outputs q̈ first (then the multipliers)
  k.dynamics = simulation_kernel(compiled, "forward_dynamics_joint", concatenated({q, q_d}), q.size(),
                                 names_of(model.actuated, "_dd"));
  k.kinematics = simulation_kernel(compiled, "forward_kinematics", q, 0, x);
  k.velocity = simulation_kernel(compiled, "forward_velocity", concatenated({q, x, q_d}), 0, x_d);
  k.energy = simulation_kernel(compiled, "energy", concatenated({q, x, q_d, x_d}), 0, {"T", "U"});
  k.closure = simulation_kernel(compiled, "closure", concatenated({q, x}), 0, {});
  k.dynamics_warm = compiled_warm_kernel(compiled, "forward_dynamics_joint");
  k.kinematics_warm = compiled_warm_kernel(compiled, "forward_kinematics");
  return k;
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

/// --hold: the static forces at the initial pose (its dependent coordinates by forward
/// kinematics from the home pose), the feed-forward with which the PD law holds it without offset.
std::vector<double> hold_forces(const CompiledModel& compiled, const Model& model, const Setup& s) {
  const auto q = names_of(model.actuated, ""), x = names_of(model.dependent, "");
  const mechgen_kernel_info* statics =
      simulation_kernel(compiled, "static_forces", concatenated({q, x}), 0, {}, static_cast<int>(q.size()));
  std::vector<double> in = s.initial_q, pose(x.size()), forces(static_cast<std::size_t>(statics->n_out));
  int code = s.kernels.kinematics_warm
                 ? s.kernels.kinematics_warm(s.parameters.data(), in.data(), s.home_dependent.data(), pose.data())
                 : s.kernels.kinematics->run_d(s.parameters.data(), in.data(), pose.data());
  if (code == MECHGEN_OK) {
    in.insert(in.end(), pose.begin(), pose.end());
    code = statics->run_d(s.parameters.data(), in.data(), forces.data());
  }
  if (code != MECHGEN_OK)
    throw UsageError(std::string("--hold: no static forces at the initial pose (") +
                     to_string(static_cast<Status>(code)) + ")");
  forces.resize(q.size());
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
  if (force_modes > 1) throw UsageError("--free, --forces and --hold exclude each other");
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
  s.kernels = find_simulation_kernels(compiled, model);
  s.parameters = parameters_with(model, options.parameters);
  for (const Coordinate& c : model.actuated) s.initial_q.push_back(c.home.to_double());
  for (const Coordinate& c : model.dependent) s.home_dependent.push_back(c.home.to_double());
  s.initial_q_d.assign(s.initial_q.size(), 0.0);
  for (const std::string& a : options.initial) apply_initial(model, a, s.initial_q, s.initial_q_d);
  s.closure_count = static_cast<std::size_t>(s.kernels.closure->n_out);
  s.steps = std::lround(options.duration / options.dt);
  const std::size_t n = s.initial_q.size();
  std::vector<std::string> forces;
  for (std::size_t i = 2 * n; i < 3 * n; ++i) forces.push_back(s.kernels.dynamics->input_names[i]);
  if (options.forces == ForceMode::table) s.force_table = read_force_table(options.forces_file, forces);
  if (options.forces == ForceMode::hold) s.hold_forces = hold_forces(compiled, model, s);
  s.column_names = concatenated({{"time"}, names_of(model.actuated, ""), names_of(model.dependent, ""),
                                 names_of(model.actuated, "_d"), names_of(model.dependent, "_d"), forces,
                                 {"T", "U", "E", "closure"}});
  return s;
}

}  // namespace mechgen::cli

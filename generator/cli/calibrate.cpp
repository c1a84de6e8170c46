// mechgen calibrate: fits named parameters of a model to probe measurements by Levenberg–
// Marquardt, with the Jacobian from the model's compiled forward_kinematics_sensitivity kernel
// (never finite differences), and prints the fit's statistics and — for a model the calibration
// units know (calibration/delta_firmware.hpp) — the firmware's configuration lines.
#include "evaluate/sampling.hpp"
#include "load/loader.hpp"
#include "cli.hpp"
#include "output_file.hpp"

#include "delta_firmware.hpp"
#include "levenberg_marquardt.hpp"
#include "probe_table.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

namespace mechgen::cli {

namespace {

const char* const sensitivity_kernel = "forward_kinematics_sensitivity";

struct CalibrateOptions {
  std::string model, probes, output = "-", kernels_dir, height_output, height_offset;
  std::vector<std::string> fit, assignments;
  std::optional<double> homed_height;
  int max_iterations = 100;
  bool no_height_offset = false;  ///< --height-offset -
};

CalibrateOptions parse_calibrate_options(const std::vector<std::string>& args) {
  CalibrateOptions o;
  std::vector<std::string> positional;
  bool offset_given = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--probes") o.probes = option_value(args, i);
    else if (a == "--fit") {
      for (const std::string& name : split_names(option_value(args, i))) o.fit.push_back(name);
    } else if (a == "--set") o.assignments.push_back(option_value(args, i));
    else if (a.rfind("--set=", 0) == 0) o.assignments.push_back(a.substr(6));
    else if (a == "--kernels") o.kernels_dir = option_value(args, i);
    else if (a == "-o" || a == "--output") o.output = option_value(args, i);
    else if (a == "--homed-height") o.homed_height = real_value(a, option_value(args, i));
    else if (a == "--max-iterations") o.max_iterations = static_cast<int>(integer_value(a, option_value(args, i), 1, 100000));
    else if (a == "--height") o.height_output = option_value(args, i);
    else if (a == "--height-offset") o.height_offset = option_value(args, i), offset_given = true;
    else if (a.size() > 1 && a[0] == '-') throw UsageError("unknown option " + a);
    else positional.push_back(a);
  }
  if (positional.empty()) throw UsageError("calibrate needs a MODEL");
  if (positional.size() > 1) throw UsageError("calibrate takes one MODEL; '" + positional[1] + "' is one too many");
  if (o.probes.empty()) throw UsageError("calibrate needs --probes FILE");
  if (o.fit.empty()) throw UsageError("calibrate needs --fit NAME,NAME,... (the parameters to fit)");
  if (offset_given && o.height_offset == "-") o.height_offset.clear(), o.no_height_offset = true;
  o.model = positional[0];
  return o;
}

const mechgen_kernel_info* table_kernel(const mechgen_model_info& info, const std::string& name) {
  for (int k = 0; k < info.n_kernels; ++k)
    if (name == info.kernels[k].name) return &info.kernels[k];
  return nullptr;
}

int output_index(const mechgen_kernel_info& kernel, const std::string& name) {
  for (int i = 0; i < kernel.n_out; ++i)
    if (name == kernel.output_names[i]) return i;
  return -1;
}

std::string number(double value, const char* pattern = "%.9g") {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot read " + path + ": " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw IoError("cannot read " + path);
  return text.str();
}

void print_report(std::ostream& out, const Model& model, const std::string& library,
                  const std::vector<std::size_t>& fitted, const std::vector<double>& start, std::size_t probes,
                  const calibration::FitResult& fit, const std::string& height_unit) {
  out << "calibrate " << model.name << ": " << probes << " probes, " << fitted.size() << " parameters, Jacobian from "
      << sensitivity_kernel << " (" << library << ")\n";
  out << "Levenberg-Marquardt: " << (fit.converged ? "converged" : "NOT converged") << " after " << fit.iterations
      << " iterations (" << fit.evaluations << " evaluations)";
  if (!fit.why_not.empty()) out << ": " << fit.why_not;
  out << "\n";
  out << "residuals [" << height_unit << "]  before: RMS " << number(calibration::rms(fit.residuals_before), "%.6e")
      << "  max " << number(calibration::max_abs(fit.residuals_before), "%.6e") << "\n";
  out << "                after:  RMS " << number(calibration::rms(fit.residuals_after), "%.6e") << "  max "
      << number(calibration::max_abs(fit.residuals_after), "%.6e") << "\n";
  if (fit.rank < static_cast<int>(fitted.size()))
    out << "the Jacobian has rank " << fit.rank << " < " << fitted.size()
        << ": these parameters cannot all be told apart from these probes (no standard errors)\n";
  out << "\nparameter                  start                 fitted         change     std. error  unit\n";
  for (std::size_t j = 0; j < fitted.size(); ++j) {
    const Parameter& p = model.parameters[fitted[j]];
    char line[256];
    std::snprintf(line, sizeof line, "%-12s %22.15g %22.15g %14.6g %14.3e  %s\n", p.name.c_str(), start[fitted[j]],
                  fit.parameters[static_cast<Eigen::Index>(j)], fit.parameters[static_cast<Eigen::Index>(j)] - start[fitted[j]],
                  fit.standard_errors[static_cast<Eigen::Index>(j)], p.unit.c_str());
    out << line;
  }
  out << "\ncorrelation of the fitted parameters\n" << std::string(12, ' ');
  for (std::size_t j = 0; j < fitted.size(); ++j) {
    char cell[16];
    std::snprintf(cell, sizeof cell, " %7.7s", model.parameters[fitted[j]].name.c_str());
    out << cell;
  }
  out << "\n";
  for (std::size_t i = 0; i < fitted.size(); ++i) {
    char cell[24];
    std::snprintf(cell, sizeof cell, "%-12s", model.parameters[fitted[i]].name.c_str());
    out << cell;
    for (std::size_t j = 0; j < fitted.size(); ++j) {
      std::snprintf(cell, sizeof cell, " %7.3f",
                    fit.correlation(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)));
      out << cell;
    }
    out << "\n";
  }
}

}  // namespace

int calibrate(const std::vector<std::string>& args) {
  const CalibrateOptions o = parse_calibrate_options(args);
  const Model model = load_model(o.model);
  std::vector<std::string> parameter_names;
  for (const Parameter& p : model.parameters) parameter_names.push_back(p.name);
  const bool delta = calibration::is_calibrated_delta(parameter_names);
  std::string height_output = o.height_output, height_offset = o.height_offset;
  if (delta) {
    const calibration::HeightDefinition h = calibration::calibrated_delta_height();
    if (height_output.empty()) height_output = h.height_output;
    if (height_offset.empty() && !o.no_height_offset) height_offset = h.height_offset;
  }
  if (height_output.empty())
    throw UsageError("which output is the measured height? give --height OUTPUT (and --height-offset PARAMETER)");

  std::vector<std::size_t> fitted;
  for (const std::string& name : o.fit) {
    std::size_t found = model.parameters.size();
    for (std::size_t i = 0; i < model.parameters.size(); ++i)
      if (model.parameters[i].name == name) found = i;
    if (found == model.parameters.size()) throw UsageError("--fit: the model has no parameter '" + name + "'");
    for (std::size_t f : fitted)
      if (f == found) throw UsageError("--fit: '" + name + "' is given twice");
    fitted.push_back(found);
  }
  std::optional<std::size_t> offset;
  if (!height_offset.empty()) {
    for (std::size_t i = 0; i < model.parameters.size(); ++i)
      if (model.parameters[i].name == height_offset) offset = i;
    if (!offset) throw UsageError("--height-offset: the model has no parameter '" + height_offset + "'");
  }
  const std::vector<double> start = parameters_with(model, o.assignments);

  // the forward kinematics' inputs are the actuated coordinates; then the measured height
  std::vector<std::string> columns;
  for (const Coordinate& q : model.actuated) columns.push_back(q.name);
  columns.push_back("height");
  calibration::ProbeTable table;
  try {
    table = calibration::parse_probe_table(o.probes, read_file(o.probes), columns);
  } catch (const calibration::ProbeFileError& error) {
    std::cerr << error.what() << "\n";
    return usage;
  }

  const CompiledModel compiled = find_compiled_model(model, o.kernels_dir);
  if (!compiled.info) {
    std::cerr << "mechgen: error: calibrate runs the compiled " << sensitivity_kernel << " kernel: " << compiled.why_not
              << "\n";
    return failure;
  }
  const mechgen_kernel_info* kernel = table_kernel(*compiled.info, sensitivity_kernel);
  if (!kernel) {
    std::cerr << "mechgen: error: " << compiled.library << " has no kernel " << sensitivity_kernel
              << ": list the parameters in the model's `sensitivities: {forward_kinematics: [...]}` and regenerate\n";
    return failure;
  }
  bool same_inputs = kernel->n_in == static_cast<int>(model.actuated.size());
  for (int i = 0; same_inputs && i < kernel->n_in; ++i) same_inputs = model.actuated[static_cast<std::size_t>(i)].name == kernel->input_names[i];
  if (!same_inputs) throw std::runtime_error(compiled.library + ": " + sensitivity_kernel + " does not take the actuated coordinates");
  const int height_index = output_index(*kernel, height_output);
  if (height_index < 0) throw UsageError("--height: " + std::string(sensitivity_kernel) + " has no output '" + height_output + "'");
  std::vector<int> derivative_index;
  for (std::size_t f : fitted) {
    const std::string name = "d" + height_output + "_d" + model.parameters[f].name;
    derivative_index.push_back(output_index(*kernel, name));
    if (derivative_index.back() < 0) {
      std::cerr << "mechgen: error: " << sensitivity_kernel << " has no output " << name << ": add "
                << model.parameters[f].name << " to the model's sensitivities and regenerate\n";
      return failure;
    }
  }

  // r_k = (height output − offset parameter)(q_k; p) − measured height_k, ∂r_k/∂p from the kernel
  const std::size_t n_in = static_cast<std::size_t>(kernel->n_in);
  const calibration::ResidualProvider provider = [&](const Eigen::VectorXd& p, Eigen::VectorXd& r, Eigen::MatrixXd& J,
                                                     std::string& why) {
    std::vector<double> parameters = start, outputs(static_cast<std::size_t>(kernel->n_out));
    for (std::size_t j = 0; j < fitted.size(); ++j) parameters[fitted[j]] = p[static_cast<Eigen::Index>(j)];
    const Eigen::Index m = static_cast<Eigen::Index>(table.rows.size());
    r.resize(m);
    J.resize(m, static_cast<Eigen::Index>(fitted.size()));
    for (Eigen::Index k = 0; k < m; ++k) {
      const std::vector<double>& row = table.rows[static_cast<std::size_t>(k)];
      const int status = kernel->run_d(parameters.data(), row.data(), outputs.data());
      if (status != 0) {
        why = "probe " + std::to_string(k + 1) + ": " + sensitivity_kernel + " returned " +
              to_string(static_cast<Status>(status));
        return false;
      }
      r[k] = outputs[static_cast<std::size_t>(height_index)] - (offset ? parameters[*offset] : 0.0) - row[n_in];
      for (std::size_t j = 0; j < fitted.size(); ++j)
        J(k, static_cast<Eigen::Index>(j)) = outputs[static_cast<std::size_t>(derivative_index[j])] -
                                             (offset && fitted[j] == *offset ? 1.0 : 0.0);
    }
    return true;
  };
  Eigen::VectorXd p0(static_cast<Eigen::Index>(fitted.size()));
  for (std::size_t j = 0; j < fitted.size(); ++j) p0[static_cast<Eigen::Index>(j)] = start[fitted[j]];
  calibration::FitOptions options;
  options.max_iterations = o.max_iterations;
  const calibration::FitResult fit = calibration::levenberg_marquardt(provider, p0, options);
  if (fit.residuals_before.size() == 0) {
    std::cerr << "mechgen: error: " << fit.why_not << "\n";
    return failure;
  }

  std::string height_unit = "";
  for (const Coordinate& v : model.dependent)
    if (v.name == height_output) height_unit = v.unit;
  OutputFile output(o.output);
  std::ostream& out = output.stream();
  print_report(out, model, compiled.library, fitted, start, table.rows.size(), fit, height_unit);
  if (delta) {
    std::map<std::string, double> nominal, result;
    for (std::size_t i = 0; i < model.parameters.size(); ++i) nominal[model.parameters[i].name] = result[model.parameters[i].name] = start[i];
    for (std::size_t j = 0; j < fitted.size(); ++j) result[model.parameters[fitted[j]].name] = fit.parameters[static_cast<Eigen::Index>(j)];
    const calibration::FirmwareLines lines = calibration::delta_firmware_lines(nominal, result, o.homed_height);
    out << "\nRepRapFirmware (config.g / config-override.g):\n";
    for (const std::string& line : lines.reprapfirmware) out << "  " << line << "\n";
    out << "Marlin:\n";
    for (const std::string& line : lines.marlin) out << "  " << line << "\n";
    if (!lines.not_mapped.empty()) {
      out << "not mapped:\n";
      for (const std::string& line : lines.not_mapped) out << "  " << line << "\n";
    }
  } else {
    out << "\n(no firmware mapping for this model's parameters)\n";
  }
  output.commit();
  return fit.converged ? success : failure;
}

}  // namespace mechgen::cli

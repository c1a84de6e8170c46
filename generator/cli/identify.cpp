// mechgen identify: parameters in which the joint inverse dynamics is linear (masses, inertias),
// fitted to measured (q, q̇, q̈, Q) rows by linear least squares on the regressor that the
// model's inverse_dynamics_joint_sensitivity kernel gives (docs/architecture.md, "Sensitivities").
#include "evaluate/evaluate.hpp"
#include "evaluate/identification.hpp"
#include "evaluate/sampling.hpp"
#include "load/loader.hpp"
#include "cli.hpp"
#include "output_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>

namespace mechgen::cli {

namespace {

const char* const regressor_kernel = "inverse_dynamics_joint_sensitivity";

/// Above this (relative to the largest force), Q(0) + Y θ does not reproduce Q(θ), or Y(0) θ
/// differs from Y(θ) θ: the forces are not linear in θ.
constexpr double linearity_tolerance = 1e-9;

struct IdentifyOptions {
  std::string model, data, output = "-", kernels_dir;
  std::vector<std::string> fit, assignments;
  bool symbolic = false;
};

IdentifyOptions parse_identify_options(const std::vector<std::string>& args) {
  IdentifyOptions o;
  std::vector<std::string> positional;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--data") o.data = option_value(args, i);
    else if (a == "--fit") {
      for (const std::string& name : split_names(option_value(args, i))) o.fit.push_back(name);
    } else if (a == "-o" || a == "--output") o.output = option_value(args, i);
    else if (a == "--set") o.assignments.push_back(option_value(args, i));
    else if (a.rfind("--set=", 0) == 0) o.assignments.push_back(a.substr(6));
    else if (a == "--kernels") o.kernels_dir = option_value(args, i);
    else if (a == "--symbolic") o.symbolic = true;
    else if (a.size() > 1 && a[0] == '-') throw UsageError("unknown option " + a);
    else positional.push_back(a);
  }
  if (positional.size() != 1) throw UsageError("identify takes one MODEL");
  if (o.data.empty()) throw UsageError("identify needs --data FILE (CSV of the joint motion and the forces)");
  if (o.fit.empty()) throw UsageError("identify needs --fit NAME[,NAME...]");
  o.model = positional[0];
  for (size_t i = 0; i < o.fit.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (o.fit[i] == o.fit[j]) throw UsageError("--fit names " + o.fit[i] + " twice");
  return o;
}

/// The regressor kernel and the index of each fitted parameter among the model's.
const Kernel& regressor(const Derivation& d, const IdentifyOptions& o, std::vector<size_t>& fitted) {
  const Kernel* k = find_kernel(d, regressor_kernel);
  if (!k)
    throw UsageError("the model has no " + std::string(regressor_kernel) +
                     " kernel: add `sensitivities: {inverse_dynamics_joint: [...]}` with the parameters to fit");
  for (const std::string& name : o.fit) {
    if (std::find(k->sensitivity_parameters.begin(), k->sensitivity_parameters.end(), name) ==
        k->sensitivity_parameters.end()) {
      std::string listed;
      for (const std::string& p : k->sensitivity_parameters) listed += " " + p;
      throw UsageError("--fit " + name + ": the model's sensitivities of inverse_dynamics_joint list only" + listed);
    }
    for (size_t i = 0; i < d.model->parameters.size(); ++i)
      if (d.model->parameters[i].name == name) fitted.push_back(i);
  }
  return *k;
}

size_t column_of(const std::vector<std::string>& header, const std::string& name, const std::string& data) {
  for (size_t c = 0; c < header.size(); ++c)
    if (header[c] == name) return c;
  throw UsageError(data + " has no column '" + name + "'");
}

double number_at(const std::vector<std::string>& fields, size_t c, const std::vector<std::string>& header, int row) {
  if (c >= fields.size()) throw UsageError("line " + std::to_string(row) + ": too few columns");
  char* end = nullptr;
  const double v = std::strtod(fields[c].c_str(), &end);
  if (fields[c].empty() || *end != '\0' || !std::isfinite(v))
    throw UsageError("line " + std::to_string(row) + ", column '" + header[c] + "': not a finite number: '" + fields[c] + "'");
  return v;
}

/// "m1 + m2", "m3 - 0.5*m1": a combination with its negligible terms left out.
std::string combination_text(const std::vector<double>& coefficients, const std::vector<std::string>& names) {
  std::string text;
  for (size_t j = 0; j < coefficients.size(); ++j) {
    const double c = coefficients[j];
    if (std::fabs(c) < 1e-9) continue;
    char magnitude[32];
    std::snprintf(magnitude, sizeof magnitude, "%.12g", std::fabs(c));
    const std::string factor = std::fabs(std::fabs(c) - 1) < 1e-12 ? "" : std::string(magnitude) + "*";
    text += (text.empty() ? (c < 0 ? "-" : "") : (c < 0 ? " - " : " + ")) + factor + names[j];
  }
  return text;
}

class Identifier {
 public:
  Identifier(const Model& model, const Kernel& kernel, const mechgen_kernel_info* compiled)
      : model_(model), kernel_(kernel), compiled_(compiled) {}

  Status run(const std::vector<double>& parameters, const std::vector<double>& in, std::vector<double>& out) const {
    out.assign(kernel_.outputs.size(), 0.0);
    if (compiled_) return static_cast<Status>(compiled_->run_d(parameters.data(), in.data(), out.data()));
    return evaluate_symbolic(model_, kernel_, parameters, in, out);
  }

 private:
  const Model& model_;
  const Kernel& kernel_;
  const mechgen_kernel_info* compiled_;
};

}  // namespace

int identify(const std::vector<std::string>& args) {
  const IdentifyOptions o = parse_identify_options(args);
  const Model model = load_model(o.model);
  const Derivation d = derive(model);
  std::vector<size_t> fitted;
  const Kernel& kernel = regressor(d, o, fitted);
  const std::vector<double> parameters = parameters_with(model, o.assignments);
  std::vector<double> zeroed = parameters;  // θ = 0: what the forces are without the fitted terms
  for (size_t i : fitted) zeroed[i] = 0;

  const mechgen_kernel_info* compiled = nullptr;
  if (!o.symbolic) {
    const CompiledModel library = find_compiled_model(model, o.kernels_dir);
    compiled = compiled_kernel(library, kernel);
    if (!compiled)
      std::cerr << "mechgen: note: " << o.model << ": "
                << (library.info ? library.library + " has no kernel " + kernel.name : library.why_not)
                << "; evaluating with GiNaC numerics\n";
  }
  const Identifier evaluate(model, kernel, compiled);

  // the forces: the base kernel's first outputs, one per actuated coordinate (Q1..Qn)
  const size_t n = model.actuated.size();
  std::vector<std::vector<size_t>> regressor_outputs(n);
  for (size_t i = 0; i < n; ++i)
    for (const std::string& name : o.fit) {
      const std::string wanted = "d" + kernel.outputs[i].name + "_d" + name;
      size_t index = 0;
      while (index < kernel.outputs.size() && kernel.outputs[index].name != wanted) ++index;
      if (index == kernel.outputs.size()) throw std::logic_error(kernel.name + " has no output " + wanted);
      regressor_outputs[i].push_back(index);
    }

  std::ifstream file(o.data, std::ios::binary);
  if (!file) throw IoError("cannot read " + o.data + ": " + std::strerror(errno));
  std::string line;
  if (!std::getline(file, line)) throw UsageError(o.data + " has no header line");
  const std::vector<std::string> header = split_csv(line);
  std::vector<size_t> input_column, force_column;
  for (const Variable& v : kernel.inputs) input_column.push_back(column_of(header, v.name, o.data));
  for (size_t i = 0; i < n; ++i) force_column.push_back(column_of(header, kernel.outputs[i].name, o.data));

  // The least squares use the kernel at the model's values θ: Y(θ), and Q(θ) − Y(θ) θ for what
  // the forces are without the fitted terms. Linear means that this is Q(0) and Y(0) = Y(θ).
  std::vector<double> Y, b;
  double nonlinearity = 0, force_scale = 0;
  std::string failed_at_zero;  // the status of the kernel at θ = 0, when it fails there
  int rows = 0;
  for (int row = 2; std::getline(file, line); ++row) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> fields = split_csv(line);
    std::vector<double> in;
    for (size_t c : input_column) in.push_back(number_at(fields, c, header, row));
    std::vector<double> at_zero, at_values;
    const Status status = evaluate.run(parameters, in, at_values);
    if (status != Status::ok)
      throw std::runtime_error(o.data + ":" + std::to_string(row) + ": " + kernel.name + " returned " + to_string(status));
    const Status zero_status = evaluate.run(zeroed, in, at_zero);
    if (zero_status != Status::ok && failed_at_zero.empty()) failed_at_zero = to_string(zero_status);
    for (size_t i = 0; i < n; ++i) {
      double without = at_values[i];  // Q(θ) − Y(θ) θ
      for (size_t j = 0; j < fitted.size(); ++j) {
        const double y = at_values[regressor_outputs[i][j]];
        Y.push_back(y);
        without -= y * parameters[fitted[j]];
        if (zero_status == Status::ok)
          nonlinearity = std::max(nonlinearity, std::fabs(at_zero[regressor_outputs[i][j]] - y) *
                                                    std::fabs(parameters[fitted[j]]));
      }
      if (zero_status == Status::ok) nonlinearity = std::max(nonlinearity, std::fabs(at_zero[i] - without));
      force_scale = std::max(force_scale, std::fabs(at_values[i]));
      b.push_back(number_at(fields, force_column[i], header, row) - without);
    }
    ++rows;
  }
  if (file.bad()) throw IoError("cannot read " + o.data);
  if (rows == 0) throw UsageError(o.data + " has no rows");
  const double relative_nonlinearity = nonlinearity / std::max(force_scale, 1e-300);
  const bool linear = failed_at_zero.empty() && relative_nonlinearity <= linearity_tolerance;

  const Identification fit = identify_least_squares(Y, b, static_cast<int>(fitted.size()));
  OutputFile output(o.output);
  std::ostream& out = output.stream();
  std::string fit_names;
  for (const std::string& name : o.fit) fit_names += (fit_names.empty() ? "" : ", ") + name;
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.2g", relative_nonlinearity);
  const std::string how = !failed_at_zero.empty()
                              ? "the kernel returns " + failed_at_zero + " with them set to zero"
                              : std::string("Q(0) + Y theta reproduces Q(theta) to ") + buffer + " of the largest force";
  out << "# mechgen identify: " << model.name << ", " << rows << " rows of " << n << " forces (" << rows * n
      << " equations), fitting " << fit_names << "\n"
      << "# regressor: " << kernel.name << (compiled ? " (compiled kernels)" : " (GiNaC numerics)") << "\n"
      << "# linear in the fitted parameters: " << (linear ? "yes" : "NO") << " (" << how
      << (linear ? "" : "; below, the least squares of the linearisation at the model's values") << ")\n"
      << "# rank: " << fit.rank << " of " << fitted.size()
      << (fit.rank < static_cast<int>(fitted.size())
              ? ": the data fix only these combinations of the parameters (the base parameters)"
              : "")
      << "\nquantity,value,standard_error\n";
  for (const IdentifiedQuantity& q : fit.quantities)
    out << combination_text(q.coefficients, o.fit) << ',' << csv_number(q.value) << ',' << csv_number(q.standard_error)
        << '\n';
  std::snprintf(buffer, sizeof buffer, "%.3g, max %.3g", fit.residual_rms, fit.residual_max);
  out << "# residual: rms " << buffer << "\n";
  output.commit();
  return linear ? success : failure;
}

}  // namespace mechgen::cli

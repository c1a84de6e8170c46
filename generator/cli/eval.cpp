// mechgen eval: CSV in (a header of input names), CSV out (output names, then status).
#include "emit/emitter.hpp"
#include "evaluate/evaluate.hpp"
#include "load/loader.hpp"
#include "evaluate/sampling.hpp"
#include "cli.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>

namespace mechgen::cli {

namespace {

bool all_finite(const std::vector<double>& values) {
  for (double v : values)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace

std::vector<double> parameters_with(const Model& model, const std::vector<std::string>& assignments) {
  std::vector<double> values = default_parameters(model);
  for (const std::string& a : assignments) {
    const auto eq = a.find('=');
    if (eq == std::string::npos) throw UsageError("--set expects NAME=VALUE, got '" + a + "'");
    const std::string name = a.substr(0, eq), text = a.substr(eq + 1);
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0') throw UsageError("--set " + name + ": not a number: '" + text + "'");
    bool found = false;
    for (size_t i = 0; i < model.parameters.size(); ++i)
      if (model.parameters[i].name == name) values[i] = v, found = true;
    if (!found) throw UsageError("--set: the model has no parameter '" + name + "'");
  }
  return values;
}

int eval(const std::vector<std::string>& args) {
  std::vector<std::string> positional, assignments;
  std::string kernels_dir;
  bool symbolic = false, keep_inputs = false;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--kernels") {
      kernels_dir = option_value(args, i);
    } else if (args[i] == "--set") {
      assignments.push_back(option_value(args, i));
    } else if (args[i].rfind("--set=", 0) == 0) {
      assignments.push_back(args[i].substr(6));
    } else if (args[i] == "--symbolic") {
      symbolic = true;
    } else if (args[i] == "--keep-inputs") {
      keep_inputs = true;
    } else if (!args[i].empty() && args[i][0] == '-') {
      throw UsageError("unknown option " + args[i]);
    } else {
      positional.push_back(args[i]);
    }
  }
  if (positional.size() != 2) throw UsageError("eval needs MODEL and KERNEL");
  const Model model = load_model(positional[0]);
  const Derivation d = derive(model);
  const Kernel* kernel = find_kernel(d, positional[1]);
  if (!kernel) {
    std::string names;
    for (const Kernel& k : d.kernels) names += " " + k.name;
    throw UsageError("the model has no kernel '" + positional[1] + "'; it has:" + names);
  }
  const std::vector<double> parameters = parameters_with(model, assignments);

  // The model's shared library when it was built from this very file; GiNaC numerics otherwise.
  const mechgen_kernel_info* compiled = nullptr;
  if (!symbolic) {
    const CompiledModel library = find_compiled_model(model, kernels_dir);
    compiled = compiled_kernel(library, *kernel);
    if (!library.info)
      std::cerr << "mechgen: note: " << positional[0] << ": " << library.why_not
                << "; evaluating with GiNaC numerics\n";
    else if (!compiled)
      std::cerr << "mechgen: note: " << library.library << " has no kernel " << kernel->name
                << "; evaluating with GiNaC numerics\n";
  }

  std::string line;
  if (!std::getline(std::cin, line)) throw UsageError("eval reads CSV with a header line from stdin");
  const std::vector<std::string> header = split_csv(line);
  std::vector<size_t> column;
  for (const Variable& in : kernel->inputs) {
    size_t found = header.size();
    for (size_t c = 0; c < header.size(); ++c)
      if (header[c] == in.name) found = c;
    if (found == header.size())
      throw UsageError("the input CSV has no column '" + in.name + "' (" + kernel->name + " reads " +
                       [&] {
                         std::string s;
                         for (const Variable& v : kernel->inputs) s += (s.empty() ? "" : " ") + v.name;
                         return s;
                       }() + ")");
    column.push_back(found);
  }
  // --keep-inputs: every input column first, as read (a time or a line number passes through)
  if (keep_inputs)
    for (const std::string& name : header) std::cout << name << ',';
  for (const Variable& out : kernel->outputs) std::cout << out.name << ',';
  std::cout << "status\n";
  int failures = 0;
  for (int row = 2; std::getline(std::cin, line); ++row) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> fields = split_csv(line);
    std::vector<double> inputs;
    for (size_t i = 0; i < column.size(); ++i) {
      if (column[i] >= fields.size())
        throw UsageError("line " + std::to_string(row) + ": too few columns");
      char* end = nullptr;
      const double v = std::strtod(fields[column[i]].c_str(), &end);
      if (fields[column[i]].empty() || *end != '\0')
        throw UsageError("line " + std::to_string(row) + ", column '" + header[column[i]] +
                         "': not a number: '" + fields[column[i]] + "'");
      inputs.push_back(v);
    }
    if (keep_inputs)
      for (size_t c = 0; c < header.size(); ++c) std::cout << (c < fields.size() ? fields[c] : "") << ',';
    std::vector<double> outputs(kernel->outputs.size(), 0.0);
    // A NaN or an infinity fails whichever check a kernel meets first; eval names it the same way
    // on both paths, before either runs (GiNaC has no number for it).
    Status status = Status::non_finite;
    const bool finite = all_finite(parameters) && all_finite(inputs);
    if (finite && compiled)
      status = static_cast<Status>(compiled->run_d(parameters.data(), inputs.data(), outputs.data()));
    else if (finite)
      status = evaluate_symbolic(model, *kernel, parameters, inputs, outputs);
    for (size_t i = 0; i < kernel->outputs.size(); ++i) {
      if (status == Status::ok) std::cout << csv_number(outputs[i]);
      std::cout << ',';
    }
    std::cout << to_string(status) << '\n';
    if (status != Status::ok) ++failures;
  }
  return failures ? failure : success;
}

}  // namespace mechgen::cli

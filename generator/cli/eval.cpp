// mechgen eval: CSV in (a header of input names), CSV out (output names, then status).
#include "emit/emitter.hpp"
#include "evaluate/evaluate.hpp"
#include "load/loader.hpp"
#include "evaluate/sampling.hpp"
#include "cli.hpp"
#include "output_file.hpp"
#include "progress.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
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

namespace {

struct EvalOptions {
  std::string model, kernel, input = "-", output = "-", kernels_dir;
  std::vector<std::string> assignments;
  bool symbolic = false, keep_inputs = false;
};

EvalOptions parse_eval_options(const std::vector<std::string>& args) {
  EvalOptions o;
  std::vector<std::string> positional;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--kernels") o.kernels_dir = option_value(args, i);
    else if (a == "-o" || a == "--output") o.output = option_value(args, i);
    else if (a == "--set") o.assignments.push_back(option_value(args, i));
    else if (a.rfind("--set=", 0) == 0) o.assignments.push_back(a.substr(6));
    else if (a == "--symbolic") o.symbolic = true;
    else if (a == "--keep-inputs") o.keep_inputs = true;
    else if (a.size() > 1 && a[0] == '-') throw UsageError("unknown option " + a);
    else positional.push_back(a);
  }
  if (positional.size() < 2) throw UsageError("eval needs MODEL and KERNEL (and an input FILE, or - or none for stdin)");
  if (positional.size() > 3)
    throw UsageError("eval takes MODEL, KERNEL and one input FILE; '" + positional[3] + "' is one too many");
  o.model = positional[0];
  o.kernel = positional[1];
  if (positional.size() == 3) o.input = positional[2];
  return o;
}

/// The compiled kernel when the model's library was built from this very file, else null (and
/// a note on stderr saying why the symbolic expressions are evaluated instead).
const mechgen_kernel_info* compiled_or_note(const Model& model, const Kernel& kernel, const EvalOptions& o) {
  if (o.symbolic) return nullptr;
  const CompiledModel library = find_compiled_model(model, o.kernels_dir);
  const mechgen_kernel_info* compiled = compiled_kernel(library, kernel);
  if (!library.info)
    std::cerr << "mechgen: note: " << o.model << ": " << library.why_not << "; evaluating with GiNaC numerics\n";
  else if (!compiled)
    std::cerr << "mechgen: note: " << library.library << " has no kernel " << kernel.name
              << "; evaluating with GiNaC numerics\n";
  return compiled;
}

/// The column of the header that holds each of the kernel's inputs.
std::vector<size_t> input_columns(const std::vector<std::string>& header, const Kernel& kernel) {
  std::vector<size_t> column;
  for (const Variable& in : kernel.inputs) {
    size_t found = header.size();
    for (size_t c = 0; c < header.size(); ++c)
      if (header[c] == in.name) found = c;
    if (found == header.size()) {
      std::string names;
      for (const Variable& v : kernel.inputs) names += (names.empty() ? "" : " ") + v.name;
      throw UsageError("the input CSV has no column '" + in.name + "' (" + kernel.name + " reads " + names + ")");
    }
    column.push_back(found);
  }
  return column;
}

/// The kernel's inputs read from one row (line `row` of the file).
std::vector<double> row_inputs(const std::vector<std::string>& fields, const std::vector<size_t>& column,
                               const std::vector<std::string>& header, int row) {
  std::vector<double> inputs;
  for (size_t c : column) {
    if (c >= fields.size()) throw UsageError("line " + std::to_string(row) + ": too few columns");
    char* end = nullptr;
    const double v = std::strtod(fields[c].c_str(), &end);
    if (fields[c].empty() || *end != '\0')
      throw UsageError("line " + std::to_string(row) + ", column '" + header[c] + "': not a number: '" + fields[c] + "'");
    inputs.push_back(v);
  }
  return inputs;
}

/// How many bytes a stream has in all, when it is a regular file (for the progress bar), else 0.
std::size_t size_of(const std::string& input) {
  struct stat s {};
  const int fd = input == "-" ? STDIN_FILENO : -1;
  if (fd >= 0 ? ::fstat(fd, &s) != 0 : ::stat(input.c_str(), &s) != 0) return 0;
  return S_ISREG(s.st_mode) ? static_cast<std::size_t>(s.st_size) : 0;
}

/// Reads the rows after the header, writes one output row each; returns how many failed.
int evaluate_rows(std::istream& in, std::ostream& out, const Model& model, const Kernel& kernel,
                  const mechgen_kernel_info* compiled, const std::vector<double>& parameters,
                  const std::string& header_line, const EvalOptions& o) {
  const std::vector<std::string> header = split_csv(header_line);
  const std::vector<size_t> column = input_columns(header, kernel);
  // --keep-inputs: every input column first, as read (a time or a line number passes through)
  if (o.keep_inputs)
    for (const std::string& name : header) out << name << ',';
  for (const Variable& v : kernel.outputs) out << v.name << ',';
  out << "status\n";
  // the fraction of the file's bytes read when its size is known (a file, or stdin redirected
  // from one), else the count of rows (a pipe)
  const std::size_t total = size_of(o.input);
  Progress progress("mechgen eval", total, "rows");
  std::size_t bytes = header_line.size() + 1, rows = 0;
  int failures = 0;
  std::string line;
  std::optional<SymbolicEvaluator> symbolic;  // each kernel's trees walked once, when the rows need them
  for (int row = 2; std::getline(in, line); ++row) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> fields = split_csv(line);
    const std::vector<double> inputs = row_inputs(fields, column, header, row);
    if (o.keep_inputs)
      for (size_t c = 0; c < header.size(); ++c) out << (c < fields.size() ? fields[c] : "") << ',';
    std::vector<double> outputs(kernel.outputs.size(), 0.0);
    // A NaN or an infinity fails whichever check a kernel meets first; eval names it the same way
    // on both paths, before either runs (GiNaC has no number for it).
    Status status = Status::non_finite;
    const bool finite = all_finite(parameters) && all_finite(inputs);
    if (finite && compiled)
      status = static_cast<Status>(compiled->run_d(parameters.data(), inputs.data(), outputs.data()));
    else if (finite) {
      if (!symbolic) symbolic.emplace(model, kernel);
      status = (*symbolic)(parameters, inputs, outputs);
    }
    for (size_t i = 0; i < kernel.outputs.size(); ++i) {
      if (status == Status::ok) out << csv_number(outputs[i]);
      out << ',';
    }
    out << to_string(status) << '\n';
    if (status != Status::ok) ++failures;
    bytes += line.size() + 1;
    progress.update(total > 0 ? bytes : ++rows);
  }
  return failures;
}

}  // namespace

int eval(const std::vector<std::string>& args) {
  const EvalOptions o = parse_eval_options(args);
  const Model model = load_model(o.model);
  const Derivation d = derive(model);
  const Kernel* kernel = find_kernel(d, o.kernel);
  if (!kernel) {
    std::string names;
    for (const Kernel& k : d.kernels) names += " " + k.name;
    throw UsageError("the model has no kernel '" + o.kernel + "'; it has:" + names);
  }
  const std::vector<double> parameters = parameters_with(model, o.assignments);
  // The model's shared library when it was built from this very file; GiNaC numerics otherwise.
  const mechgen_kernel_info* compiled = compiled_or_note(model, *kernel, o);

  std::ifstream file;
  if (o.input != "-") {
    file.open(o.input, std::ios::binary);
    if (!file) throw IoError("cannot read " + o.input + ": " + std::strerror(errno));
  }
  std::istream& in = o.input == "-" ? std::cin : file;
  std::string line;
  if (!std::getline(in, line))
    throw UsageError("eval reads CSV with a header line from " + (o.input == "-" ? std::string("stdin") : o.input));
  OutputFile output(o.output);
  const int failures = evaluate_rows(in, output.stream(), model, *kernel, compiled, parameters, line, o);
  if (in.bad()) throw IoError("cannot read " + (o.input == "-" ? std::string("stdin") : o.input));
  output.commit();
  return failures ? failure : success;
}

}  // namespace mechgen::cli

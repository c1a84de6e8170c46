// mechgen sample: seeded random consistent states of a model as CSV — test vectors for a
// kernel (its inputs, in its order) or whole states (every coordinate, rate, acceleration).
// The states are solved by the model's compiled kernels when its shared library was built from
// this very model file (microseconds a state), else by the symbolic expressions (milliseconds).
#include "load/loader.hpp"
#include "evaluate/evaluate.hpp"
#include "evaluate/sampling.hpp"
#include "cli.hpp"
#include "output_file.hpp"
#include "progress.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <map>

namespace mechgen::cli {

namespace {

struct SampleOptions {
  std::string model, kernel, kernels_dir;
  std::string every_kernel_dir;  ///< --every-kernel: one CSV per kernel in this folder
  std::vector<std::string> assignments;
  int count = 10;
  unsigned long long seed = 1;
  bool symbolic = false;
};

SampleOptions parse_sample_options(const std::vector<std::string>& args) {
  SampleOptions o;
  std::vector<std::string> positional;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--kernel") o.kernel = option_value(args, i);
    else if (a == "--every-kernel") o.every_kernel_dir = option_value(args, i);
    else if (a == "--count") o.count = static_cast<int>(integer_value(a, option_value(args, i), 1, 100000000));
    else if (a == "--seed") o.seed = static_cast<unsigned long long>(integer_value(a, option_value(args, i), 0, 1LL << 62));
    else if (a == "--set") o.assignments.push_back(option_value(args, i));
    else if (a == "--symbolic") o.symbolic = true;
    else if (a == "--kernels") o.kernels_dir = option_value(args, i);
    else if (!a.empty() && a[0] == '-') throw UsageError("unknown option " + a);
    else positional.push_back(a);
  }
  if (positional.size() != 1) throw UsageError("sample needs one MODEL");
  if (!o.kernel.empty() && !o.every_kernel_dir.empty()) throw UsageError("--kernel and --every-kernel exclude each other");
  o.model = positional[0];
  return o;
}

/// The kernels sampling runs (direct kinematics, velocity, acceleration, inverse dynamics), each
/// compiled when the model's library has it; the others evaluate the symbolic expressions.
class SamplingKernels {
 public:
  SamplingKernels(const Model& model, const Derivation& d, const std::vector<double>& parameters,
                  const SampleOptions& o)
      : model_(model), parameters_(parameters) {
    if (o.symbolic) return;
    const CompiledModel library = find_compiled_model(model, o.kernels_dir);
    if (!library.info)
      std::cerr << "mechgen: note: " << o.model << ": " << library.why_not << "; solving the states with GiNaC numerics\n";
    for (KernelId id : {KernelId::forward_kinematics, KernelId::forward_velocity, KernelId::forward_acceleration,
                        KernelId::inverse_dynamics})
      if (const Kernel* k = find_kernel(d, id))
        if (const mechgen_kernel_info* c = compiled_kernel(library, *k)) compiled_[k] = c;
  }

  Status operator()(const Kernel& kernel, const std::vector<double>& in, std::vector<double>& out) const {
    const auto found = compiled_.find(&kernel);
    if (found == compiled_.end()) return symbolic_(kernel, in, out);
    out.resize(kernel.outputs.size());
    return static_cast<Status>(found->second->run_d(parameters_.data(), in.data(), out.data()));
  }

 private:
  const Model& model_;
  const std::vector<double>& parameters_;
  std::map<const Kernel*, const mechgen_kernel_info*> compiled_;
  KernelEvaluator symbolic_ = symbolic_kernels(model_, parameters_);  // each kernel's trees walked once
};

std::vector<std::string> header_of(const Derivation& d, const Kernel* kernel) {
  std::vector<std::string> header;
  if (kernel) {
    for (const Variable& in : kernel->inputs) header.push_back(in.name);
    return header;
  }
  for (const char* suffix : {"", "_d", "_dd"})
    for (const GiNaC::symbol& s : all_coordinates(d)) header.push_back(s.get_name() + suffix);
  return header;
}

std::string csv_line(const std::vector<std::string>& cells) {
  std::string line;
  for (size_t i = 0; i < cells.size(); ++i) line += (i ? "," : "") + cells[i];
  return line + '\n';
}

std::string csv_row(const std::vector<double>& row) {
  std::string line;
  for (size_t i = 0; i < row.size(); ++i) line += (i ? "," : "") + csv_number(row[i]);
  return line + '\n';
}

/// Where the rows go: stdout (one kernel's inputs, or whole states), or with --every-kernel one
/// file per kernel, each what `--kernel` would write for it, from the one derivation (a firmware
/// test writes every kernel's vectors at the cost of a single `sample`).
class StateSink {
 public:
  StateSink(const Derivation& d, const Kernel* kernel, const std::string& every_kernel_dir) : d_(d) {
    if (every_kernel_dir.empty()) {
      if (kernel) kernels_.push_back(kernel);
      std::cout << csv_line(header_of(d, kernel)) << std::flush;  // the rows go through stdio (fwrite)
      return;
    }
    std::error_code ec;
    std::filesystem::create_directories(every_kernel_dir, ec);
    if (ec) throw IoError("cannot create " + every_kernel_dir + ": " + ec.message());
    for (const Kernel& k : d.kernels) {
      kernels_.push_back(&k);
      files_.push_back(std::make_unique<OutputFile>(every_kernel_dir + "/" + k.name + ".csv"));
      files_.back()->stream() << csv_line(header_of(d, &k));
    }
  }
  void write(const State& s) {
    if (files_.empty()) {
      std::vector<double> row = kernels_.empty() ? s.q : kernel_inputs(d_, *kernels_[0], s);
      if (kernels_.empty()) {
        row.insert(row.end(), s.q_d.begin(), s.q_d.end());
        row.insert(row.end(), s.q_dd.begin(), s.q_dd.end());
      }
      const std::string line = csv_row(row);
      std::fwrite(line.data(), 1, line.size(), stdout);
      return;
    }
    for (size_t i = 0; i < kernels_.size(); ++i) files_[i]->stream() << csv_row(kernel_inputs(d_, *kernels_[i], s));
  }
  /// Flushes stdout, or renames every file into place (none appears before all are complete).
  void commit() {
    if (files_.empty()) {
      if (std::fflush(stdout) != 0 || std::ferror(stdout)) throw IoError("cannot write to stdout");
      return;
    }
    for (auto& file : files_) file->commit();
  }

 private:
  const Derivation& d_;
  std::vector<const Kernel*> kernels_;
  std::vector<std::unique_ptr<OutputFile>> files_;
};

/// Draws states until `o.count` assemble or the attempts run out; writes each to `sink` and
/// returns how many it wrote.
int write_states(const Derivation& d, const std::vector<double>& parameters, const SamplingKernels& kernels,
                 StateSink& sink, const SampleOptions& o) {
  const KernelEvaluator evaluate = std::cref(kernels);
  std::mt19937_64 rng(o.seed);
  Progress progress("mechgen sample", static_cast<std::size_t>(o.count), "states");
  int written = 0;
  const long long attempts = static_cast<long long>(sampling_attempts_per_state) * o.count;
  for (long long attempt = 0; attempt < attempts && written < o.count; ++attempt) {
    State s;
    if (!sample_state(d, parameters, rng, s, default_spread, evaluate)) continue;
    sink.write(s);
    progress.update(static_cast<std::size_t>(++written));
  }
  return written;
}

}  // namespace

int sample(const std::vector<std::string>& args) {
  const SampleOptions o = parse_sample_options(args);
  const Model model = load_model(o.model);
  const Derivation d = derive(model);
  const std::vector<double> parameters = parameters_with(model, o.assignments);
  const Kernel* kernel = nullptr;
  if (!o.kernel.empty() && !(kernel = find_kernel(d, o.kernel)))
    throw UsageError("the model has no kernel '" + o.kernel + "'");
  StateSink sink(d, kernel, o.every_kernel_dir);
  const SamplingKernels kernels(model, d, parameters, o);
  const int written = write_states(d, parameters, kernels, sink, o);
  if (written < o.count) {
    std::cerr << "mechgen: error: only " << written << " of " << o.count << " drawn states assemble\n";
    return failure;
  }
  sink.commit();
  return success;
}

}  // namespace mechgen::cli

// The `mechgen` command line: shared pieces of its subcommands.
#pragma once

#include "derive/derivation.hpp"
#include "model/model.hpp"

#include <mechgen/c_api.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace mechgen::cli {

/// Exit codes: 0 success, 1 a failed check or kernel, 2 bad usage, 3 a bad model file,
/// 4 an I/O error (a file or folder that cannot be created, written, renamed or removed).
enum Exit { success = 0, failure = 1, usage = 2, bad_model = 3, io_error = 4 };

/// Thrown for a usage error (printed with a pointer to --help, exit code 2).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Thrown for a filesystem failure that has nothing to do with the model file (exit code 4).
/// The message names the path and the reason: "cannot write PATH: No space left on device".
struct IoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The value after the option args[i] (i moves to it), or a UsageError naming the option.
std::string option_value(const std::vector<std::string>& args, std::size_t& i);

/// A whole-number option value in [min, max], or a UsageError: "OPTION: not a number: 'abc'"
/// (also for trailing garbage, "10x"), "not a whole number" (2.5, or beyond long long), or the range.
long long integer_value(const std::string& option, const std::string& text, long long min, long long max);

/// A finite real option value, or a UsageError ("not a number", "not a finite number").
double real_value(const std::string& option, const std::string& text);

/// A finite real option value above zero, or a UsageError ("not a number", ..., "must be positive").
double positive_value(const std::string& option, const std::string& text);

/// A value as the CSV outputs write it: 17 significant digits (%.17g), enough to round-trip a double.
std::string csv_number(double value);

/// The fields of one CSV line, each trimmed of blanks (a trailing comma gives an empty field).
std::vector<std::string> split_csv(const std::string& line);

/// The names of a comma-separated option value (`--fit a,b,c`), empty names dropped.
std::vector<std::string> split_names(const std::string& text);

int generate(const std::vector<std::string>& args);
int check(const std::vector<std::string>& args);
int eval(const std::vector<std::string>& args);
int sample(const std::vector<std::string>& args);
int gcode(const std::vector<std::string>& args);
int simulate(const std::vector<std::string>& args);
int calibrate(const std::vector<std::string>& args);
int identify(const std::vector<std::string>& args);

/// The models compiled into this executable (from generated/), by name.
const mechgen_model_info* builtin_model(const std::string& name);
std::vector<const mechgen_model_info*> builtin_models();

/// A model's compiled kernels as `mechgen eval` and `mechgen check` find them: the shared
/// library lib<prefix>_<model>.so (its C ABI and its <prefix>_<model>_model table), loaded at
/// run time from the first directory of kernel_search_path() that holds it.
struct CompiledModel {
  const mechgen_model_info* info = nullptr;  ///< the table, when built from this very model file
  std::string library;                       ///< the library found; empty when there is none
  std::string why_not;                       ///< when info is null: why, in a sentence
  std::string symbol_prefix;                 ///< <prefix>_<model>, the C ABI's prefix of entry points
};

/// The C ABI entry point of a kernel from a warm start (<prefix>_<model>_<kernel>_warm_d):
/// parameters, inputs, the start (the dependent coordinates), outputs; returns a mechgen_status.
using WarmKernel = int (*)(const double* param, const double* in, const double* warm_start, double* out);

/// The directories searched, in order: `--kernels DIR` (when given), the entries of
/// $MECHGEN_KERNEL_PATH (colon-separated), then the build's kernel directory and
/// <executable's directory>/../kernels (both skipped when $MECHGEN_NO_DEFAULT_KERNELS is set
/// to anything but empty or 0).
std::vector<std::string> kernel_search_path(const std::string& kernels_option);

/// Finds, loads and checks the library of `model` (non-null pointers, counts ≥ 0, its model
/// name and, when its model_hash is the file's, its parameters); throws std::runtime_error
/// naming the file for a library that cannot be loaded or whose table is malformed.
CompiledModel find_compiled_model(const Model& model, const std::string& kernels_option,
                                  const std::string& c_prefix = "mechgen");

/// The compiled kernel named like `kernel`, or null when the library has none; throws
/// std::runtime_error when its inputs or outputs are not the derived kernel's (names, order).
const mechgen_kernel_info* compiled_kernel(const CompiledModel& compiled, const Kernel& kernel);

/// The warm-start entry point of the compiled kernel `kernel`, or null when it has none.
WarmKernel compiled_warm_kernel(const CompiledModel& compiled, const std::string& kernel);

/// `--set NAME=VALUE` pairs applied to the model's defaults (declaration order).
std::vector<double> parameters_with(const Model& model, const std::vector<std::string>& assignments);

}  // namespace mechgen::cli

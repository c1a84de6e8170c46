// The `mechgen` command line: shared pieces of its subcommands.
#pragma once

#include "../derivation.hpp"
#include "../model.hpp"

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

int generate(const std::vector<std::string>& args);
int check(const std::vector<std::string>& args);
int eval(const std::vector<std::string>& args);
int sample(const std::vector<std::string>& args);

/// The models compiled into this executable (from generated/), by name.
const mechgen_model_info* builtin_model(const std::string& name);
std::vector<const mechgen_model_info*> builtin_models();

/// `--set NAME=VALUE` pairs applied to the model's defaults (declaration order).
std::vector<double> parameters_with(const Model& model, const std::vector<std::string>& assignments);

}  // namespace mechgen::cli

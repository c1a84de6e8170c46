// The emitter: a Derivation → the text of every generated file of one model.
//
// Per model (DESIGN.md, "Kernel conventions"): params.hpp (Params<T> with the model's
// defaults), one <kernel>.hpp per kernel (a C++17 template on the scalar), <model>.hpp
// including them all, and the flat C ABI mechgen_<model>.h / mechgen_<model>.cpp.
// Files are pure functions of the model and the options: no timestamps, no paths.
#pragma once

#include "derivation.hpp"
#include "optimiser.hpp"

#include <string>
#include <vector>

namespace mechgen {

struct EmitOptions {
  bool bake_parameters = false;  ///< parameters as literals (no Params argument) for fewer ops
  std::string c_prefix = "mechgen";  ///< C symbols: <prefix>_<model>_<kernel>_d
  std::string cpp_namespace;         ///< empty: mechgen::<model>
  std::string command_line;          ///< how to regenerate, for the file header
};

struct GeneratedFile {
  std::string name;  ///< relative to the model's output folder
  std::string content;
};

/// Per-kernel summary for `mechgen check` and the docs.
struct KernelReport {
  std::string name;
  int inputs = 0, outputs = 0;
  OpCount before, after;  ///< GiNaC's trees as they are, and the optimised program
};

std::vector<GeneratedFile> emit(const Derivation& d, const EmitOptions& options,
                                std::vector<KernelReport>* reports = nullptr);

/// The FNV-1a 64-bit hash of a model file's bytes, as recorded in every generated header.
std::string content_hash(const std::string& bytes);

/// The generator's version, as recorded in generated files.
const char* generator_version();

}  // namespace mechgen

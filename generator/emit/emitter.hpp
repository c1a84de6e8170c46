// The emit stage: a CompiledModel → the text of every generated file of one model, one
// target per file pair (emit_cpp.cpp: the C++17 templates; emit_c_abi.cpp: the flat C ABI).
//
// Per model (docs/architecture.md, "Kernel conventions"): params.hpp (Params<T> with the
// model's defaults), one <kernel>.hpp per kernel (a C++17 template on the scalar),
// <model>.hpp including them all, and the flat C ABI mechgen_<model>.h / mechgen_<model>.cpp.
// Files are pure functions of the model and the options: no timestamps, no paths.
#pragma once

#include "compile/compile.hpp"
#include "model/hash.hpp"

#include <string>
#include <vector>

namespace mechgen {

struct EmitOptions {
  std::string c_prefix = "mechgen";  ///< C symbols: <prefix>_<model>_<kernel>_d
  std::string cpp_namespace;         ///< empty: mechgen::<model>
};

struct GeneratedFile {
  std::string name;  ///< relative to the model's output folder
  std::string content;
};

/// The C++ target: params.hpp, one header per kernel, <model>.hpp.
std::vector<GeneratedFile> emit_cpp(const CompiledModel& compiled, const EmitOptions& options);

/// The C ABI target: <prefix>_<model>.h and its .cpp over the C++ kernels.
std::vector<GeneratedFile> emit_c_abi(const CompiledModel& compiled, const EmitOptions& options);

/// Every target, in the order the files are listed.
std::vector<GeneratedFile> emit(const CompiledModel& compiled, const EmitOptions& options);

}  // namespace mechgen

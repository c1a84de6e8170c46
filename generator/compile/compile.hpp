// The compile stage: the derived kernel set → one optimised program set per kernel.
//
// Input: a Derivation (symbolic kernels, with their linear systems' probes from the plan
// stage). Output: a CompiledModel, everything an emitter needs and nothing it must compute:
// the kernels as the emitters print them (baked or not), their programs and op counts.
#pragma once

#include "derive/derivation.hpp"
#include "compile/optimiser.hpp"

#include <string>
#include <vector>

namespace mechgen {

struct CompileOptions {
  bool bake_parameters = false;  ///< parameters as literals (no Params argument) for fewer ops
};

/// Per-kernel summary for `mechgen check`, the file headers and the docs.
struct KernelReport {
  std::string name;
  int inputs = 0, outputs = 0;
  OpCount before, after;  ///< GiNaC's trees as they are, and the optimised program
};

/// One kernel ready to print: its interface (`kernel`, baked when asked), its programs, its report.
struct CompiledModelKernel {
  Kernel kernel;
  CompiledKernel programs;
  KernelReport report;
};

struct CompiledModel {
  const Model* model = nullptr;
  bool baked = false;
  std::vector<CompiledModelKernel> kernels;  ///< in the derivation's order
};

/// Optimises every kernel of the derivation.
CompiledModel compile(const Derivation& derivation, const CompileOptions& options);

}  // namespace mechgen

// Splits an optimised Program at its parameters, for the kernels' prepared form
// (docs/architecture.md, "Prepared parameters"): what the parameters alone decide is computed
// once, by a program of its own, and the kernel reads those values instead of recomputing them
// on every call. Hand-written firmware kinematics do the same: Marlin and Klipper keep the
// delta's tower positions and l² between calls and recompute them when the geometry changes.
//
// Input: one Program (program.hpp), as the optimiser made it.
// Output: two Programs, printed by the same ProgramPrinter: `prepare` over the parameters, whose
// outputs are the prepared values, and `kernel`, the original with those values as leaves.
#pragma once

#include "compile/program.hpp"

#include <string>

namespace mechgen {

struct ParameterSplit {
  /// The parameter-only nodes the rest needs, from the original's parameter leaves; its
  /// outputs are the prepared values in order, its conditions the checks on them alone.
  Program prepare;
  /// The original program with every prepared value a leaf (invariant, read from
  /// `array`[first + i], spelled prepared<first + i>) and nothing else on parameters only.
  Program kernel;
};

/// Hoisted are the nodes computed from parameters (and constants) alone, except the linear
/// solves, their solutions and pivot checks, and the divisions by a planned elimination's
/// pivot: those stay in the kernel, so that a zero pivot still sends the kernel to its general
/// solve rather than failing the preparation. A prepared value is a hoisted node the kernel's
/// remaining nodes, outputs or conditions read.
ParameterSplit split_at_parameters(const Program& program, const std::string& array, int first);

}  // namespace mechgen

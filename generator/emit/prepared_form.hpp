// A kernel's prepared form (docs/architecture.md, "Prepared parameters"), which both targets
// print: every program of the kernel split at its parameters (compile/parameter_split.hpp), the
// prepared values of each part following those of the part before in one array.
#pragma once

#include "compile/compile.hpp"
#include "compile/parameter_split.hpp"

#include <optional>
#include <string>
#include <vector>

namespace mechgen {

/// The singularity kernel's program with its first output alone, det Γ_dep: the Newton kernels'
/// cold start evaluates it (at home and at the solution) to keep the assembly mode, and needs
/// neither det Γ_ind nor the conditioning. Empty when the model has no singularity kernel.
std::optional<Program> mode_determinant_program(const CompiledModel& compiled);

struct PreparedForm {
  struct Part {
    std::string function;  ///< the part of the kernel it belongs to: "body", "initial_guess", ...
    ParameterSplit split;
    int first = 0;  ///< the index of its first prepared value in the kernel's array
  };
  /// body (a straight-line kernel); initial_guess, finish (closed form); initial_guess,
  /// converge (the Newton step), finish, and mode_determinant when the model has one.
  std::vector<Part> parts;
  int size = 0;  ///< prepared values in all
};

PreparedForm prepared_form(const CompiledModel& compiled, const CompiledModelKernel& kernel);

/// "InverseKinematicsPrepared" for inverse_kinematics: the C++ type of its prepared values.
std::string prepared_type(const std::string& kernel_name);

}  // namespace mechgen

// The parameter-sensitivity kernels of a model's `sensitivities` (docs/model-format.md).
#pragma once

#include "derive/derivation.hpp"

namespace mechgen {

/// For every `sensitivities` entry, the kernel <kernel>_sensitivity: the base kernel's inputs,
/// its outputs, then d<output>_d<parameter> for each output and listed parameter, exact
/// (forward-mode differentiation along the bindings; the implicit function theorem at the
/// solution of a Newton kernel). Appended to d.kernels after every base kernel. Throws a
/// ModelError at the entry when the model lacks the kernel or a derivative's name is taken.
void add_sensitivity_kernels(Derivation& d);

}  // namespace mechgen

// The plan stage: a Derivation → the same, with every linear system's elimination planned.
//
// The systems above 3×3 (generator/model/kernel.hpp, LinearSystem) are eliminated in the kernels by
// straight-line code whose pivot order is chosen here, once: from their sparsity and from
// their values at a few consistent states of the model, which the checking evaluator computes
// (the only numeric work before compilation, and deterministic: a fixed seed and the model's
// defaults). compile() requires a planned derivation.
#pragma once

#include "derive/derivation.hpp"

namespace mechgen {

/// Probes and plans every linear system of every kernel (LinearSystem::probes, pivot_order).
Derivation plan(Derivation derivation, int probe_states = 3);

}  // namespace mechgen

// The list of kernels every model gets (docs/architecture.md, "Kernels"), built from a Derivation.
#pragma once

#include "derive/derivation.hpp"

namespace mechgen {

/// Appends to d.kernels every kernel the derived quantities allow (IK only when explicit,
/// dynamics only when the model has bodies).
void build_kernels(Derivation& d);

}  // namespace mechgen

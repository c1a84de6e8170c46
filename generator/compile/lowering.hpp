// Lowering: a kernel's GiNaC expressions → the hash-consed DAG (dag.hpp).
//
// Input: a Kernel (bindings, linear systems, outputs) and the leaves its symbols are read
// from. Output: a Dag whose Program has one node per distinct operation and the kernel's
// outputs set, before the sharing passes (sharing.hpp).
#pragma once

#include "compile/dag.hpp"
#include "model/kernel.hpp"

#include <vector>

namespace mechgen {

Dag lower(const Kernel& kernel, const std::vector<Leaf>& leaves);

}  // namespace mechgen

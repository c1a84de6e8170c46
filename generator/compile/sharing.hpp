// The sharing passes, run on a lowered DAG (lowering.hpp) before it becomes a Program: they
// rewrite its nodes in place so that work common to several nodes is done once.
//
// Input: a Dag with its outputs set. Output: the same Dag with fewer operations scheduled.
#pragma once

#include "compile/dag.hpp"

namespace mechgen {

/// Argument-set intersection of the sums (op add) or the products (op mul): a pair of
/// arguments that several of them hold is computed once.
void share_pairs(Dag& dag, Node::Op op);

/// Replaces divisions by a divisor used more than once with one reciprocal and products.
void share_reciprocals(Dag& dag);

}  // namespace mechgen

// Gaussian elimination of a linear system larger than 3×3 planned at generation time: the
// pivots are chosen once, from the sparsity of A and its values at a few consistent states of
// the model (the probes), so that the kernel runs straight-line code that skips the structural
// zeros. Each pivot is checked at run time against the rest of its column (threshold partial
// pivoting); when one is too small the kernel falls back to the general solve
// (runtime/mechgen/linear_solve.hpp), so the plan costs speed only where it does not fit.
#pragma once

#include "model/kernel.hpp"

#include <ginac/ginac.h>

#include <string>
#include <utility>
#include <vector>

namespace mechgen {

/// A run-time check (mechgen::pivot_acceptable): |other| ≤ pivot_growth_limit · |pivot| for
/// every other, and pivot ≠ 0.
struct PivotCheck {
  GiNaC::ex pivot;
  std::vector<GiNaC::ex> others;
};

/// The elimination as expressions over fresh symbols: evaluate `steps` in order, then the
/// solution is `x`, valid when every check holds.
struct SparseElimination {
  std::vector<std::pair<GiNaC::symbol, GiNaC::ex>> steps;
  std::vector<PivotCheck> checks;
  std::vector<GiNaC::ex> pivots;  ///< the divisors (non-constant pivots): checked, not guarded
  std::vector<GiNaC::ex> x;
  /// det A: every pivot's product, times the signs of the row and the column permutation
  GiNaC::ex determinant;
};

/// The pivots, in order, as (row, column): Markowitz order (least fill-in) among the entries
/// that are at least half the largest of their column at every probe.
std::vector<std::pair<unsigned, unsigned>> plan_pivots(const GiNaC::matrix& A,
                                                       const std::vector<std::vector<double>>& probes);

/// The elimination of `system` with its planned pivots (pivot_order; none: an empty result,
/// the general solve); `tag` names the fresh symbols.
SparseElimination eliminate(const LinearSystem& system, const std::string& tag);

}  // namespace mechgen

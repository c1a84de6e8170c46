#include "plan/sparse_elimination.hpp"

#include "derive/linear_algebra.hpp"

#include <mechgen/linear_solve.hpp>

#include <cmath>
#include <tuple>

namespace mechgen {

using GiNaC::ex;

namespace {

double value_of(const ex& e) { return GiNaC::ex_to<GiNaC::numeric>(GiNaC::evalf(e)).to_double(); }

}  // namespace

std::vector<std::pair<unsigned, unsigned>> plan_pivots(const GiNaC::matrix& A,
                                                       const std::vector<std::vector<double>>& probes) {
  const unsigned n = A.rows();
  std::vector<std::vector<char>> nonzero(n, std::vector<char>(n));
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < n; ++j) nonzero[i][j] = !A(i, j).is_zero();
  std::vector<std::vector<double>> values = probes;  // updated as the elimination would
  for (auto& v : values)
    for (double& a : v)
      if (!std::isfinite(a)) a = 1;  // an entry the probe could not evaluate: no preference
  std::vector<char> row_left(n, 1), col_left(n, 1);
  std::vector<std::pair<unsigned, unsigned>> plan;
  for (unsigned step = 0; step < n; ++step) {
    std::vector<int> in_row(n, 0), in_col(n, 0);
    for (unsigned i = 0; i < n; ++i)
      for (unsigned j = 0; j < n; ++j)
        if (row_left[i] && col_left[j] && nonzero[i][j]) ++in_row[i], ++in_col[j];
    // rank: (not acceptable, fill-in bound, not constant, −relative size, column, row)
    using Rank = std::tuple<int, long, int, double, unsigned, unsigned>;
    Rank best{2, 0, 0, 0, 0, 0};
    bool found = false;
    for (unsigned i = 0; i < n; ++i)
      for (unsigned j = 0; j < n; ++j) {
        if (!row_left[i] || !col_left[j] || !nonzero[i][j]) continue;
        // the entry's size relative to the largest of its column, at the worst probe
        double relative = 1;
        for (const auto& v : values) {
          double largest = 0;
          for (unsigned r = 0; r < n; ++r)
            if (row_left[r] && nonzero[r][j]) largest = std::max(largest, std::fabs(v[r * n + j]));
          relative = std::min(relative, largest > 0 ? std::fabs(v[i * n + j]) / largest : 0.0);
        }
        const bool acceptable = relative >= 0.5;
        const long fill = acceptable ? static_cast<long>(in_row[i] - 1) * (in_col[j] - 1) : 0;
        const Rank rank{acceptable ? 0 : 1, fill, symbol_free(A(i, j)) ? 0 : 1, -relative, j, i};
        if (!found || rank < best) best = rank, found = true;
      }
    if (!found) return {};  // structurally singular: leave it to the general solve
    const unsigned r = std::get<5>(best), c = std::get<4>(best);
    plan.push_back({r, c});
    row_left[r] = col_left[c] = 0;
    for (unsigned i = 0; i < n; ++i) {
      if (!row_left[i] || !nonzero[i][c]) continue;
      for (auto& v : values) {
        const double factor = v[r * n + c] != 0 ? v[i * n + c] / v[r * n + c] : 0;
        for (unsigned j = 0; j < n; ++j)
          if (col_left[j] && nonzero[r][j]) v[i * n + j] -= factor * v[r * n + j];
      }
      for (unsigned j = 0; j < n; ++j)
        if (col_left[j] && nonzero[r][j]) nonzero[i][j] = 1;
    }
  }
  return plan;
}

SparseElimination eliminate(const LinearSystem& system, const std::string& tag) {
  const unsigned n = system.A.rows();
  SparseElimination result;
  const std::vector<std::pair<unsigned, unsigned>>& plan = system.pivot_order;
  if (plan.size() != n) return result;
  // Every entry that is not a constant becomes a symbol of its own: the expressions stay one
  // operation deep, and the optimiser sees each step once.
  auto fresh = [&](const ex& value, const std::string& name) -> ex {
    if (symbol_free(value) || GiNaC::is_a<GiNaC::symbol>(value)) return value;
    const GiNaC::symbol s(tag + "_" + name);
    result.steps.push_back({s, value});
    return s;
  };
  // the augmented matrix [A | b]
  std::vector<std::vector<ex>> E(n, std::vector<ex>(n + 1));
  for (unsigned i = 0; i < n; ++i) {
    const std::string row = std::to_string(i) + "_";
    for (unsigned j = 0; j < n; ++j) E[i][j] = fresh(system.A(i, j), "a" + row + std::to_string(j));
    E[i][n] = fresh(system.b[i], "b" + std::to_string(i));
  }
  std::vector<char> row_done(n, 0), col_done(n, 0);
  std::vector<ex> pivots;
  // det A = sgn(rows) sgn(columns) ∏ pivots: P A Q = L U with the k-th pivot at (r_k, c_k)
  int inversions = 0;
  for (size_t k = 0; k < plan.size(); ++k)
    for (size_t l = k + 1; l < plan.size(); ++l)
      inversions += (plan[k].first > plan[l].first) + (plan[k].second > plan[l].second);
  result.determinant = inversions % 2 ? -1 : 1;
  for (size_t k = 0; k < plan.size(); ++k) {
    const auto [r, c] = plan[k];
    const ex pivot = fresh(E[r][c], "p" + std::to_string(k));
    pivots.push_back(pivot);
    result.determinant *= pivot;
    row_done[r] = col_done[c] = 1;
    PivotCheck check{pivot, {}};
    for (unsigned i = 0; i < n; ++i)
      if (!row_done[i] && !E[i][c].is_zero()) check.others.push_back(E[i][c]);
    bool needed = !symbol_free(pivot);
    for (const ex& other : check.others)
      needed = needed || !symbol_free(other) || std::fabs(value_of(other)) > pivot_growth_limit * std::fabs(value_of(pivot));
    if (needed) result.checks.push_back(check);
    if (!symbol_free(pivot)) result.pivots.push_back(pivot);
    for (unsigned i = 0; i < n; ++i) {
      if (row_done[i] || E[i][c].is_zero()) continue;
      const std::string at = std::to_string(k) + "_" + std::to_string(i);
      const ex factor = fresh(E[i][c] / pivot, "f" + at);
      for (unsigned j = 0; j <= n; ++j) {
        if (j == c || (j < n && col_done[j]) || E[r][j].is_zero()) continue;
        E[i][j] = fresh(E[i][j] - factor * E[r][j], "e" + at + "_" + std::to_string(j));
      }
      E[i][c] = 0;
    }
  }
  // back substitution, last pivot first: row r holds only its pivot and later columns
  result.x.assign(n, 0);
  for (size_t k = plan.size(); k-- > 0;) {
    const auto [r, c] = plan[k];
    ex sum = E[r][n];
    for (size_t later = k + 1; later < plan.size(); ++later) {
      const unsigned j = plan[later].second;
      if (!E[r][j].is_zero()) sum -= E[r][j] * result.x[j];
    }
    result.x[c] = fresh(sum / pivots[k], "x" + std::to_string(c));
  }
  return result;
}

}  // namespace mechgen

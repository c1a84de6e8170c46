// check_: the elimination planned at generation time (generator/plan/sparse_elimination.hpp) picks
// pivots that are large at the probes, solves like the general solve, and falls back to it
// where a planned pivot is too small at run time.
#include "derive/linear_algebra.hpp"
#include "compile/optimiser.hpp"
#include "plan/sparse_elimination.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

using GiNaC::ex;
using GiNaC::symbol;

/// A 4×4 system: the block [[x, 1], [1, y]] and the constant block [[2, 1], [1, 3]], with a
/// coupling so that the blocks are not independent.
struct Fixture {
  symbol x{"x"}, y{"y"};
  std::vector<mechgen::Leaf> leaves{{x, "x", false, "in", 0}, {y, "y", false, "in", 1}};

  GiNaC::matrix A() const {
    GiNaC::matrix a(4, 4);
    a(0, 0) = x, a(0, 1) = 1;
    a(1, 0) = 1, a(1, 1) = y, a(1, 2) = x * y;
    a(2, 2) = 2, a(2, 3) = 1;
    a(3, 2) = 1, a(3, 3) = 3;
    return a;
  }
  std::vector<ex> b() const { return {1, x - y, 2 * y, 3}; }

  std::vector<double> numeric_matrix(double xv, double yv) const {
    std::vector<double> a;
    const GiNaC::matrix m = A();
    for (unsigned i = 0; i < 4; ++i)
      for (unsigned j = 0; j < 4; ++j)
        a.push_back(GiNaC::ex_to<GiNaC::numeric>(GiNaC::evalf(m(i, j).subs(GiNaC::lst{x == xv, y == yv}))).to_double());
    return a;
  }

  mechgen::LinearSystem system(double probe_x, double probe_y) const {
    mechgen::LinearSystem s;
    s.A = A();
    s.b = b();
    for (int i = 0; i < 4; ++i) s.x.push_back(symbol("u" + std::to_string(i)));
    s.probes = {numeric_matrix(probe_x, probe_y)};
    s.pivot_order = mechgen::plan_pivots(s.A, s.probes);  // what the plan stage does
    return s;
  }

  mechgen::Program program(const mechgen::LinearSystem& s) const {
    mechgen::Kernel k;
    k.bindings.push_back({symbol("system"), 0, std::make_shared<mechgen::LinearSystem>(s)});
    for (const symbol& u : s.x) k.outputs.push_back({u.get_name(), u, ""});
    return mechgen::optimise(k, leaves);
  }

  std::vector<double> solved(double xv, double yv) const {
    std::vector<double> rhs;
    for (const ex& e : b())
      rhs.push_back(GiNaC::ex_to<GiNaC::numeric>(GiNaC::evalf(e.subs(GiNaC::lst{x == xv, y == yv}))).to_double());
    EXPECT_TRUE(mechgen::solve_numeric(numeric_matrix(xv, yv), rhs));
    return rhs;
  }
};

TEST(SparseElimination, PivotsAreLargeAtTheProbes) {
  const Fixture f;
  // x large: x pivots its column; x small: the 1 below it does
  const auto large = mechgen::plan_pivots(f.A(), {f.numeric_matrix(10, 10)});
  const auto small = mechgen::plan_pivots(f.A(), {f.numeric_matrix(0.01, 10)});
  ASSERT_EQ(large.size(), 4u);
  ASSERT_EQ(small.size(), 4u);
  auto pivot_row_of_column = [](const std::vector<std::pair<unsigned, unsigned>>& plan, unsigned column) {
    for (const auto& [row, col] : plan)
      if (col == column) return static_cast<int>(row);
    return -1;
  };
  EXPECT_EQ(pivot_row_of_column(large, 0), 0);
  EXPECT_EQ(pivot_row_of_column(small, 0), 1);
  // every row and column pivots once
  std::vector<int> rows(4, 0), cols(4, 0);
  for (const auto& [row, col] : large) ++rows[row], ++cols[col];
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(rows[k], 1);
    EXPECT_EQ(cols[k], 1);
  }
}

TEST(SparseElimination, PlannedSolveMatchesTheGeneralSolve) {
  const Fixture f;
  const mechgen::Program p = f.program(f.system(10, 10));
  int checks = 0;
  for (const mechgen::Node& n : p.nodes) checks += n.op == mechgen::Node::Op::check;
  EXPECT_GE(checks, 1) << "the system was planned (x is checked as a pivot)";
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> value(2, 20);
  for (int trial = 0; trial < 200; ++trial) {
    const double xv = value(rng), yv = value(rng);
    const std::vector<double> got = p.evaluate({xv, yv}), want = f.solved(xv, yv);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(got[i], want[i], 1e-12 * (1 + std::fabs(want[i]))) << trial;
  }
}

TEST(SparseElimination, FallsBackWhereAPlannedPivotIsTooSmall) {
  const Fixture f;
  const mechgen::Program p = f.program(f.system(10, 10));
  // x = 0: the planned pivot x vanishes, the matrix does not; x = 0.05: x is below a tenth of
  // the 1 under it. Without the fallback the first would divide by zero.
  for (const double xv : {0.0, 0.05, -1e-300}) {
    const std::vector<double> got = p.evaluate({xv, 1.0}), want = f.solved(xv, 1.0);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(got[i], want[i], 1e-12 * (1 + std::fabs(want[i]))) << "x = " << xv;
  }
}

TEST(SparseElimination, WithoutProbesThePlanFollowsTheStructure) {
  const Fixture f;
  mechgen::LinearSystem s = f.system(10, 10);
  s.probes.clear();
  // no probe: the plan is made from the structure alone (every entry weighs the same)
  const mechgen::SparseElimination e = mechgen::eliminate(s, "t");
  EXPECT_EQ(e.x.size(), 4u);
  const mechgen::Program p = f.program(s);
  const std::vector<double> got = p.evaluate({0.0, 1.0}), want = f.solved(0.0, 1.0);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(got[i], want[i], 1e-12 * (1 + std::fabs(want[i])));
}

}  // namespace

// The LDLᵀ solve of a symmetric positive definite system written out as bindings (the forward
// dynamics' reduced mass matrix) equals GiNaC's exact solution, at a size above the cofactor rule.
TEST(SymmetricPositiveDefiniteSolve, EqualsTheExactSolutionOfA5x5System) {
  const symbol s("s");
  const unsigned n = 5;
  GiNaC::matrix A(n, n), X(n, 1), B(n, 1);
  for (unsigned i = 0; i < n; ++i) {
    for (unsigned j = 0; j < n; ++j) A(i, j) = GiNaC::numeric(1, 1 + i + j);  // the Hilbert matrix: SPD
    A(i, i) += s * s + 1;
    X(i, 0) = symbol("x" + std::to_string(i));
    B(i, 0) = GiNaC::numeric(static_cast<int>(i) - 2) + s;
  }
  std::vector<ex> b;
  for (unsigned i = 0; i < n; ++i) b.push_back(B(i, 0));
  mechgen::Kernel kernel;
  const std::vector<ex> x = mechgen::solve_symmetric_positive_definite(kernel, A, b, "t");
  GiNaC::exmap bound;  // the bindings in order, as the kernel evaluates them
  for (const mechgen::Binding& binding : kernel.bindings) bound[binding.target] = binding.value.subs(bound).normal();
  const GiNaC::matrix exact = A.solve(X, B);
  for (unsigned i = 0; i < n; ++i) EXPECT_TRUE((x[i].subs(bound) - exact(i, 0)).normal().is_zero()) << "x" << i;
}

// The optimiser: symbolic kernel → a DAG of shared subexpressions (a Program) ready to print.
//
// GiNaC has no common-subexpression elimination, and its canonical forms are not the cheapest
// to evaluate (it pulls numeric content out of powers: (x + a/2)² becomes ¼(2x + a)²). The
// optimiser builds its own hash-consed DAG with:
//   - signs lifted into sums, so that a − b and b − a share one node;
//   - the parameter-only part of every sum grouped and made monic, so that
//     x + ½(s_B − s_P) and x − ½(s_B − s_P) share s_B − s_P and ½(s_B − s_P);
//   - numeric content pushed back into integer powers: ¼(2x + a)² → (x + a/2)²;
//   - integer powers as products (x⁴ = (x²)²), x^(1/2) as sqrt, x^(−n) as a division;
//   - one reciprocal per divisor used more than once;
//   - symbol-free subexpressions folded into one constant, printed losslessly later.
#pragma once

#include "kernel.hpp"
#include "model.hpp"

#include <ginac/ginac.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace mechgen {

/// One operation of a Program. Arguments always precede their users in Program::nodes.
struct Node {
  /// solve: A x = b numerically (args: A row-major, then b; name: n); solution: x_i of the
  /// solve node in args[0] (name: i). A solve planned at generation time (name: "n static
  /// pivots") has after b its solution by the planned elimination and the checks of its
  /// pivots; the general solve runs only when a check fails. check: the pivot args[0] is not
  /// zero and no other arg is more than 10 times larger.
  enum class Op { input, constant, add, mul, div, recip, neg, sqrt, function, solve, solution, check };
  Op op = Op::constant;
  std::vector<int> args;
  std::vector<bool> negated;  ///< add: subtract this argument instead of adding it
  std::string name;           ///< input: its spelling; function: its C name; constant: its exact value
  GiNaC::ex value;            ///< constant: an exact symbol-free value (e.g. sqrt(3)/6)
  int input_slot = -1;        ///< input: index into the leaf table the Program was built with
  /// A hash of what the node computes (its operation, name or value, and its arguments'
  /// shapes), independent of the order nodes were made in: arguments are sorted by it, so
  /// that the program, and the file printed from it, is the same in every run.
  std::uint64_t shape = 0;
};

/// Where the arguments of a solve node are: A row-major from 0, b from `rhs`, and for a planned
/// solve its solution from `planned_x` and its pivot checks from `checks` to the end.
struct SolveArgs {
  explicit SolveArgs(const Node& solve)
      : n(std::stoul(solve.name)), rhs(n * n), planned_x(n * (n + 1)), checks(n * (n + 2)), end(solve.args.size()) {}
  bool planned() const { return end > planned_x; }
  std::size_t n, rhs, planned_x, checks, end;
};

/// Operation counts of a Program, as printed in every generated file's header.
struct OpCount {
  int add = 0;   ///< additions, subtractions and negations
  int mul = 0;
  int div = 0;   ///< divisions and reciprocals
  int sqrt = 0;
  int trig = 0;  ///< sin, cos, tan, asin, acos, atan, atan2
  int other = 0; ///< exp, log, pow, abs
  int total() const { return add + mul + div + sqrt + trig + other; }
  OpCount& operator+=(const OpCount& o) {
    add += o.add, mul += o.mul, div += o.div, sqrt += o.sqrt, trig += o.trig, other += o.other;
    return *this;
  }
  OpCount& operator-=(const OpCount& o) {
    add -= o.add, mul -= o.mul, div -= o.div, sqrt -= o.sqrt, trig -= o.trig, other -= o.other;
    return *this;
  }
};

/// A leaf of a Program: a symbol with the spelling the emitter uses for it.
struct Leaf {
  GiNaC::symbol symbol;
  std::string spelling;    ///< e.g. "x" (a kernel input) or "p.s_B" (a parameter)
  bool invariant = false;  ///< a parameter: constant for the duration of a call
  std::string array;       ///< where an input is read from ("in", "u"); empty for parameters
  int index = 0;           ///< its index in that array
};

/// A straight-line program: nodes in dependency order, and the node of each output.
struct Program {
  std::vector<Node> nodes;
  std::vector<int> outputs;
  std::vector<Leaf> leaves;
  /// Divisors that get no status check before their division: the pivots of a planned
  /// elimination, which their check sends to the general solve instead.
  std::set<int> unguarded_divisors;
  /// Nodes needed by the outputs, in dependency order (what the emitter prints).
  std::vector<int> schedule() const;
  OpCount count() const;
  /// The part of count() that depends on the parameters only (what --bake folds away, and
  /// what a hand-written kernel precomputes once).
  OpCount parameter_only_count() const;
  /// Per node: whether it depends on a leaf read from `array` (for the Newton step, "u": what
  /// each iteration repeats; the rest is computed once before them).
  std::vector<char> depends_on(const std::string& array) const;
  /// The part of count() over the nodes that depends_on(array).
  OpCount count_depending_on(const std::string& array) const;
  /// Evaluates the program in double (leaf values by slot), for tests of the optimiser.
  std::vector<double> evaluate(const std::vector<double>& leaf_values) const;

 private:
  OpCount count_where(const std::function<bool(int)>& selected) const;
};

/// Builds the optimised program of a kernel's bindings and outputs over the given leaves.
Program optimise(const Kernel& kernel, const std::vector<Leaf>& leaves);

/// A kernel as programs: the body, and for Newton kernels the step and the initial guess.
/// Leaves: the parameters (unless baked), then `in` (the kernel's inputs), then `u` (the
/// Newton unknowns, for the step and the body of Newton kernels).
struct CompiledKernel {
  Program body, step, guess;
  bool newton = false;
  /// A Newton kernel whose guess is exact (the model's closed_form): it never iterates, and
  /// `step` is not emitted.
  bool closed_form = false;
  /// Per call of a straight-line or closed-form kernel (guess + body); per iteration + body
  /// for Newton.
  OpCount count() const;
  OpCount parameter_only_count() const;  ///< the part of count() on parameters only
};

/// Optimises every program of a kernel. With `parameters_as_leaves` false the kernel must
/// already have its parameters substituted (--bake).
CompiledKernel compile_kernel(const Model& model, const Kernel& kernel, bool parameters_as_leaves);

/// The number of operations of the expressions as GiNaC holds them (before optimisation):
/// every tree node counted every time it appears, integer powers by repeated multiplication.
OpCount count_unoptimised(const Kernel& kernel);
/// The same for what count() of the compiled kernel covers: with the Newton step per
/// iteration, or with the closed-form guess.
OpCount count_unoptimised_call(const Kernel& kernel);

}  // namespace mechgen

// The optimiser's intermediate representation: a Program, a straight-line list of typed
// operations (Node) over leaves (the kernel's inputs and parameters) in dependency order.
//
// Input: what the DAG (dag.hpp) and the sharing passes (sharing.hpp) build.
// Output: what the printer (program_printer.hpp) prints, what the generated headers' operation
// counts (OpCount) report, and a double evaluation for the tests.
#pragma once

#include "model/functions.hpp"

#include <ginac/ginac.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <set>
#include <string>
#include <variant>
#include <vector>

namespace mechgen {

/// What an input node reads: the leaf Program::leaves[slot].
struct InputRef {
  int slot = -1;
};
/// The function of a function node (its row of the function table, functions.hpp).
struct FunctionRef {
  const FunctionInfo* function = nullptr;
};
/// The value of a constant node: exact and symbol-free (e.g. sqrt(3)/6), and its canonical
/// spelling (the same in every run: it keys the node and is printed as a comment).
struct ConstantValue {
  GiNaC::ex exact;
  std::string text;
};
/// The size of a solve node, and whether its elimination was planned at generation time.
struct SolveInfo {
  std::size_t n = 0;
  bool planned = false;
};
/// Which component of its solve node a solution node is.
struct SolutionIndex {
  std::size_t i = 0;
};

/// One operation of a Program. Arguments always precede their users in Program::nodes.
struct Node {
  /// solve: A x = b numerically (args: A row-major, then b); solution: x_i of the solve node
  /// in args[0]. A planned solve has after b its solution by the planned elimination and the
  /// checks of its pivots; the general solve runs only when a check fails. check: the pivot
  /// args[0] is not zero and no other arg is more than 10 times larger.
  enum class Op { input, constant, add, mul, div, recip, neg, sqrt, function, solve, solution, check };
  Op op = Op::constant;
  std::vector<int> args;
  std::vector<bool> negated;  ///< add: subtract this argument instead of adding it
  /// What the operation needs besides its arguments, by op: input → InputRef, function →
  /// FunctionRef, constant → ConstantValue, solve → SolveInfo, solution → SolutionIndex;
  /// nothing for the others.
  std::variant<std::monostate, InputRef, FunctionRef, ConstantValue, SolveInfo, SolutionIndex> data;
  /// A hash of what the node computes (its operation, data and its arguments' shapes),
  /// independent of the order nodes were made in: arguments are sorted by it, so that the
  /// program, and the file printed from it, is the same in every run.
  std::uint64_t shape = 0;

  // The data of each kind (std::bad_variant_access for a node of another kind).
  int input_slot() const { return std::get<InputRef>(data).slot; }
  const FunctionInfo& function() const { return *std::get<FunctionRef>(data).function; }
  const ConstantValue& constant() const { return std::get<ConstantValue>(data); }
  const SolveInfo& solve() const { return std::get<SolveInfo>(data); }
  std::size_t solution_index() const { return std::get<SolutionIndex>(data).i; }
};

/// Where the arguments of a solve node are: A row-major from 0, b from `rhs`, and for a planned
/// solve its solution from `planned_x` and its pivot checks from `checks` to the end.
struct SolveArgs {
  explicit SolveArgs(const Node& solve)
      : n(solve.solve().n), rhs(n * n), planned_x(n * (n + 1)), checks(n * (n + 2)), end(solve.args.size()),
        planned_(solve.solve().planned) {}
  bool planned() const { return planned_; }
  std::size_t n, rhs, planned_x, checks, end;

 private:
  bool planned_;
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

/// A conditioning check (model/kernel.hpp, Conditioning): `singular` where
/// node[value]² ≤ ε · node[scale]. `value` is the divisor's node when a division uses it.
struct ConditionCheck {
  int value = -1;
  int scale = -1;
};

/// What is known of a value's sign, by construction (Program::signs).
enum class KnownSign : char {
  unknown,
  non_negative,  ///< ≥ 0 or NaN (a square, a product or root of such values)
  positive,      ///< ≥ some constant c > 0, or NaN
};

/// A leaf of a Program: a symbol with the spelling the emitter uses for it.
struct Leaf {
  GiNaC::symbol symbol;
  std::string spelling;    ///< e.g. "x" (a kernel input) or "p.s_B" (a parameter)
  bool invariant = false;  ///< a parameter: constant for the duration of a call
  std::string array;       ///< where an input is read from ("in", "u"); empty for parameters
  int index = 0;           ///< its index in that array
  /// A prepared value (parameter_split.hpp): what the program it was computed in knew of its
  /// sign, so that a division by it is judged as before the split.
  KnownSign sign = KnownSign::unknown;
};

/// A straight-line program: nodes in dependency order, and the node of each output.
struct Program {
  std::vector<Node> nodes;
  std::vector<int> outputs;
  std::vector<Leaf> leaves;
  /// Divisors that get no status check before their division: the pivots of a planned
  /// elimination, which their check sends to the general solve instead.
  std::set<int> unguarded_divisors;
  /// The conditioning checks of the divisors (and of each planned elimination's pivots).
  std::vector<ConditionCheck> conditions;
  /// Nodes needed by the outputs and the conditioning checks, in dependency order (what the
  /// emitter prints); a check's scale comes before the first division by its value.
  std::vector<int> schedule() const;
  /// The operations the outputs need (status checks not counted).
  OpCount count() const;
  /// The operations only the conditioning checks need (their scales).
  OpCount condition_count() const;
  /// The part of count() that depends on the parameters only (what --bake folds away, and
  /// what a hand-written kernel precomputes once).
  OpCount parameter_only_count() const;
  /// Per node: whether it depends on a leaf read from `array` (for the Newton step, "u": what
  /// each iteration repeats; the rest is computed once before them).
  std::vector<char> depends_on(const std::string& array) const;
  /// The part of count() over the nodes that depends_on(array).
  OpCount count_depending_on(const std::string& array) const;
  /// Per node: whether its value is, by construction, at least some positive constant or NaN,
  /// in IEEE arithmetic (rounding is monotone): a positive constant, a sum without subtracted
  /// terms of non-negative values (squares, products and roots of them) with one such positive
  /// term, the root of one. 1 + x² + y² is one; x² is not (it underflows to 0), nor is 1 − x².
  /// A division by such a node needs no zero check: it can never be zero.
  std::vector<char> bounded_away_from_zero() const;
  /// Per node: what is known of its sign (the analysis behind bounded_away_from_zero).
  std::vector<KnownSign> signs() const;
  /// Evaluates the program in double (leaf values by slot), for tests of the optimiser.
  std::vector<double> evaluate(const std::vector<double>& leaf_values) const;

 private:
  OpCount count_where(const std::function<bool(int)>& selected) const;
  /// Per node: whether the outputs need it.
  std::vector<char> needed_by_outputs() const;
};

}  // namespace mechgen

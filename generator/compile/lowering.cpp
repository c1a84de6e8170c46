// Lowering: a kernel's GiNaC expressions → nodes of the DAG (dag.hpp). Sums and products are
// taken apart into scaled terms and factors (numeric content kept out of the nodes), integer
// powers become products, half-integer powers roots, other exponents pow(); linear systems
// become solve nodes with their planned elimination.
//
// Input: a Kernel (its bindings, linear systems and outputs) and its leaves. Output: the Dag
// with the program's outputs set, before the sharing passes (sharing.hpp).
#include "compile/lowering.hpp"

#include "model/functions.hpp"
#include "derive/linear_algebra.hpp"
#include "plan/sparse_elimination.hpp"

#include <sstream>
#include <stdexcept>

namespace mechgen {

using GiNaC::ex;
using GiNaC::ex_to;
using GiNaC::is_a;
using GiNaC::numeric;

namespace {

class Lowering {
 public:
  Lowering(Dag& dag, const std::vector<Leaf>& leaves) : dag_(dag) {
    for (size_t slot = 0; slot < leaves.size(); ++slot) bound_[leaves[slot].symbol] = {static_cast<int>(slot), 1};
  }

  void bind(const GiNaC::symbol& s, const ex& value) { bound_[s] = build(value); }

  /// A x = b solved numerically in the kernel; x_i become nodes for what follows. With probes,
  /// by the elimination planned for it (sparse_elimination.hpp), checked at run time.
  void bind_system(const LinearSystem& system) {
    const unsigned n = system.A.rows();
    if (system.determinant) {  // det A by the planned elimination: its steps, no solve
      LinearSystem planned = system;
      if (planned.pivot_order.empty())  // not planned: the diagonal, in order
        for (unsigned i = 0; i < n; ++i) planned.pivot_order.push_back({i, i});
      const SparseElimination plan = eliminate(planned, "det" + std::to_string(systems_++));
      for (const auto& [symbol, value] : plan.steps) bind(symbol, value);
      bind(*system.determinant, plan.determinant);
      return;
    }
    Node solve;
    solve.op = Node::Op::solve;
    bool planned = false;
    for (unsigned i = 0; i < n; ++i)
      for (unsigned j = 0; j < n; ++j) solve.args.push_back(dag_.materialise(build(system.A(i, j))));
    for (unsigned i = 0; i < n; ++i) solve.args.push_back(dag_.materialise(build(system.b[i])));
    const SparseElimination plan = eliminate(system, "lu" + std::to_string(systems_++));
    if (!plan.x.empty()) {
      for (const auto& [symbol, value] : plan.steps) bind(symbol, value);
      for (const ex& pivot : plan.pivots) {
        const Ref r = build(pivot);
        if (r.node >= 0) dag_.program().unguarded_divisors.insert(r.node);
      }
      // the planned elimination's conditioning: Hadamard's ratio |∏ pivots| / ∏ ‖row_i‖ (the
      // product of the pivots is ± det A), against the same threshold as a small solve's
      ex pivots = 1;
      for (const ex& pivot : plan.pivots) pivots *= pivot;
      condition(pivots, squared_row_norms_product(system.A));
      for (const ex& x : plan.x) solve.args.push_back(dag_.materialise(build(x)));
      for (const PivotCheck& c : plan.checks) {
        Node check;
        check.op = Node::Op::check;
        check.args.push_back(dag_.materialise(build(c.pivot)));
        for (const ex& other : c.others) check.args.push_back(dag_.materialise(build(other)));
        solve.args.push_back(dag_.intern(check));
      }
      planned = true;
    }
    solve.data = SolveInfo{n, planned};
    const int id = dag_.intern(solve);
    for (unsigned i = 0; i < n; ++i) {
      Node x;
      x.op = Node::Op::solution;
      x.args = {id};
      x.data = SolutionIndex{i};
      bound_[system.x[i]] = {dag_.intern(x), 1};
    }
  }
  void output(const ex& value) { dag_.program().outputs.push_back(dag_.materialise(build(value))); }

  /// A conditioning check (Kernel::conditions) on the node the divisions use: with
  /// value = c · node (c the numeric factor lowering keeps apart), value² ≤ ε s ⟺ node² ≤ ε s / c².
  void condition(const ex& value, const ex& scale) {
    const Ref v = build(value);
    if (v.node < 0) return;  // a constant: no check
    const ConditionCheck check{v.node, dag_.materialise(build(scale / (v.scale * v.scale)))};
    std::vector<ConditionCheck>& checks = dag_.program().conditions;
    for (const ConditionCheck& c : checks)
      if (c.value == check.value && c.scale == check.scale) return;
    checks.push_back(check);
  }

 private:
  Ref build(const ex& e) {
    const auto memo = memo_.find(e);
    if (memo != memo_.end()) return memo->second;
    const Ref r = build_uncached(e);
    memo_[e] = r;
    return r;
  }

  Ref build_sum(const ex& e) {
    std::vector<Ref> variant, invariant;
    for (const ex& operand : dag_.order().operands(e)) {
      const Ref r = build(operand);
      (r.node < 0 || dag_.invariant(r.node) ? invariant : variant).push_back(r);
    }
    if (invariant.empty() || variant.empty()) {
      variant.insert(variant.end(), invariant.begin(), invariant.end());
      return dag_.make_sum(variant);
    }
    // The parameter-only part, one monic node shared by every sum that has it, is added last,
    // to the sum of the terms that vary: l² − (dx² + dy²), as hand-written kernels add their
    // invariants. In float this rounds the smaller partial sum first (ρ² ≤ l², while l² − dy²
    // stays near l²), and the invariant stays one operand that a caller could precompute.
    const Ref varying = variant.size() >= 2 ? dag_.make_sum(variant) : variant.front();
    const Ref fixed = invariant.size() >= 2 ? dag_.make_sum(invariant) : invariant.front();
    return dag_.make_sum({varying, fixed});
  }

  /// A product of factors (the operands of a GiNaC mul, or one lone power).
  Ref build_product(const std::vector<ex>& operands) {
    ex scale = 1;
    std::vector<int> numerator, denominator;
    for (const ex& f : operands) {
      if (symbol_free(f)) {
        scale *= f;
        continue;
      }
      ex base = f, exponent = 1;
      if (is_a<GiNaC::power>(f)) base = f.op(0), exponent = f.op(1);
      if (!is_a<numeric>(exponent) || !ex_to<numeric>(exponent).is_rational()) {
        numerator.push_back(general_power(base, exponent));
        continue;
      }
      const numeric k = ex_to<numeric>(exponent);
      const numeric magnitude = GiNaC::abs(k);
      std::vector<int>& side = k > 0 ? numerator : denominator;
      const Ref b = build(base);
      if (magnitude.is_integer()) {
        const long n = magnitude.to_long();
        if (b.node >= 0) side.push_back(dag_.power(b.node, n));
        // GiNaC leaks the power it allocates when its evaluation throws: say it first
        if (k < 0 && b.scale.is_zero()) throw std::domain_error("a division by zero in the kernel's expressions");
        scale *= GiNaC::pow(b.scale, k);
      } else if (magnitude.denom() == 2) {
        // √(c·node) = √|c| · √(±node): the root of a monic (or flipped) node
        const bool negative = Dag::is_negative(b.scale);
        const int inner = negative ? dag_.materialise({b.node, -1}) : b.node;
        const int root = dag_.unary(Node::Op::sqrt, inner);
        side.push_back(dag_.power(root, magnitude.numer().to_long()));
        scale *= GiNaC::pow(negative ? -b.scale : b.scale, k);
      } else {
        numerator.push_back(general_power(base, exponent));
      }
    }
    const int num = dag_.make_product(numerator);
    if (denominator.empty()) return {num, scale};
    const int den = dag_.make_product(denominator);
    Node n;
    if (num < 0) {
      n.op = Node::Op::recip;
      n.args = {den};
    } else {
      n.op = Node::Op::div;
      n.args = {num, den};
    }
    return {dag_.intern(n), scale};
  }

  int general_power(const ex& base, const ex& exponent) {
    Node n;
    n.op = Node::Op::function;
    n.data = FunctionRef{find_function("pow")};
    n.args = {dag_.materialise(build(base)), dag_.materialise(build(exponent))};
    return dag_.intern(n);
  }

  Ref build_function(const ex& e) {
    const std::string name = ex_to<GiNaC::function>(e).get_name();
    // the loader admits only the functions of the table; a derivation makes no others
    const FunctionInfo* info = find_function(name);
    if (!info || static_cast<int>(e.nops()) != info->arity)
      throw std::logic_error("the function table has no '" + name + "' of " + std::to_string(e.nops()) + " arguments");
    Node n;
    n.op = Node::Op::function;
    n.data = FunctionRef{info};
    for (size_t i = 0; i < e.nops(); ++i) n.args.push_back(dag_.materialise(build(e.op(i))));
    return {dag_.intern(n), 1};
  }

  Ref build_uncached(const ex& e) {
    if (symbol_free(e)) return {-1, e};
    if (is_a<GiNaC::symbol>(e)) {
      const auto b = bound_.find(e);
      if (b == bound_.end())
        throw std::runtime_error("the symbol '" + ex_to<GiNaC::symbol>(e).get_name() +
                                 "' is neither an input nor bound in this kernel");
      return b->second;
    }
    if (is_a<GiNaC::add>(e)) return build_sum(e);
    if (is_a<GiNaC::power>(e)) return build_product({e});
    if (is_a<GiNaC::mul>(e)) return build_product(dag_.order().operands(e));
    if (is_a<GiNaC::function>(e)) return build_function(e);
    std::ostringstream out;
    out << e;
    throw std::runtime_error("the optimiser cannot translate '" + out.str() + "'");
  }

  Dag& dag_;
  std::map<ex, Ref, GiNaC::ex_is_less> bound_, memo_;
  int systems_ = 0;  ///< linear systems bound so far (names their elimination's symbols)
};

}  // namespace

Dag lower(const Kernel& kernel, const std::vector<Leaf>& leaves) {
  Dag dag(leaves);
  Lowering lowering(dag, leaves);
  for (const Binding& b : kernel.bindings) {
    if (b.system) lowering.bind_system(*b.system);
    else lowering.bind(b.target, b.value);
  }
  for (const Variable& out : kernel.outputs) lowering.output(out.value);
  for (const Conditioning& c : kernel.conditions) lowering.condition(c.value, c.scale);
  return dag;
}

}  // namespace mechgen

#include "optimiser.hpp"

#include "functions.hpp"
#include "hash.hpp"
#include "linear_algebra.hpp"
#include "sparse_elimination.hpp"

#include <mechgen/linear_solve.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace mechgen {

using GiNaC::ex;
using GiNaC::ex_to;
using GiNaC::is_a;
using GiNaC::numeric;

namespace {

/// A canonical spelling of an expression, independent of GiNaC's term order. GiNaC orders
/// sums and products by hash values that depend on memory addresses (ASLR), so traversing
/// its operands as stored would make the generated files differ from run to run.
class CanonicalOrder {
 public:
  const std::string& key(const ex& e) {
    const auto found = keys_.find(e);
    if (found != keys_.end()) return found->second;
    std::string k;
    if (is_a<GiNaC::symbol>(e)) {
      k = ex_to<GiNaC::symbol>(e).get_name();
    } else if (is_a<numeric>(e) || is_a<GiNaC::constant>(e)) {
      std::ostringstream out;
      out << e;
      k = out.str();
    } else {
      std::vector<std::string> parts;
      for (size_t i = 0; i < e.nops(); ++i) parts.push_back(key(e.op(i)));
      if (is_a<GiNaC::add>(e) || is_a<GiNaC::mul>(e)) std::sort(parts.begin(), parts.end());
      const std::string separator = is_a<GiNaC::add>(e) ? " + " : is_a<GiNaC::mul>(e) ? "*" : ", ";
      std::string head = is_a<GiNaC::power>(e) ? "pow" : is_a<GiNaC::function>(e) ? ex_to<GiNaC::function>(e).get_name() : "";
      k = head + "(";
      for (size_t i = 0; i < parts.size(); ++i) k += (i ? separator : "") + parts[i];
      k += ")";
    }
    return keys_.emplace(e, k).first->second;
  }
  /// The operands of a sum or a product in canonical order.
  std::vector<ex> operands(const ex& e) {
    std::vector<ex> ops;
    for (size_t i = 0; i < e.nops(); ++i) ops.push_back(e.op(i));
    std::sort(ops.begin(), ops.end(), [&](const ex& a, const ex& b) { return key(a) < key(b); });
    return ops;
  }

 private:
  std::map<ex, std::string, GiNaC::ex_is_less> keys_;
};

/// A node times an exact, symbol-free scale: the value is scale · node (node −1 means 1).
/// Keeping numeric factors out of the nodes makes the DAG independent of the form GiNaC
/// happened to choose (¼(2x + a)² and (x + a/2)² are one node), and lets them cancel.
struct Ref {
  int node = -1;
  ex scale = 1;
};

/// Hash-consing key: identical operations on identical arguments are one node.
using Key = std::tuple<int, std::vector<int>, std::vector<bool>, std::string>;

class Builder {
 public:
  explicit Builder(const std::vector<Leaf>& leaves) {
    program_.leaves = leaves;
    for (size_t slot = 0; slot < leaves.size(); ++slot) {
      Node n;
      n.op = Node::Op::input;
      n.name = leaves[slot].spelling;
      n.input_slot = static_cast<int>(slot);
      const int id = add_node(n);
      bound_[leaves[slot].symbol] = {id, 1};
      if (leaves[slot].invariant) invariant_.insert(id);
    }
  }

  void bind(const GiNaC::symbol& s, const ex& value) { bound_[s] = build(value); }

  /// A x = b solved numerically in the kernel; x_i become nodes for what follows. With probes,
  /// by the elimination planned for it (sparse_elimination.hpp), checked at run time.
  void bind_system(const LinearSystem& system) {
    const unsigned n = system.A.rows();
    Node solve;
    solve.op = Node::Op::solve;
    solve.name = std::to_string(n);
    for (unsigned i = 0; i < n; ++i)
      for (unsigned j = 0; j < n; ++j) solve.args.push_back(materialise(build(system.A(i, j))));
    for (unsigned i = 0; i < n; ++i) solve.args.push_back(materialise(build(system.b[i])));
    const SparseElimination plan = eliminate(system, "lu" + std::to_string(systems_++));
    if (!plan.x.empty()) {
      for (const auto& [symbol, value] : plan.steps) bind(symbol, value);
      for (const ex& pivot : plan.pivots) {
        const Ref r = build(pivot);
        if (r.node >= 0) program_.unguarded_divisors.insert(r.node);
      }
      for (const ex& x : plan.x) solve.args.push_back(materialise(build(x)));
      for (const PivotCheck& c : plan.checks) {
        Node check;
        check.op = Node::Op::check;
        check.args.push_back(materialise(build(c.pivot)));
        for (const ex& other : c.others) check.args.push_back(materialise(build(other)));
        solve.args.push_back(intern(check));
      }
      solve.name += " static pivots";
    }
    const int id = intern(solve);
    for (unsigned i = 0; i < n; ++i) {
      Node x;
      x.op = Node::Op::solution;
      x.args = {id};
      x.name = std::to_string(i);
      bound_[system.x[i]] = {intern(x), 1};
    }
  }
  void output(const ex& value) { program_.outputs.push_back(materialise(build(value))); }

  Program finish() {
    share_pairs(Node::Op::add);
    share_pairs(Node::Op::mul);
    share_reciprocals();
    return std::move(program_);
  }

 private:
  int add_node(Node n) {
    if (n.op == Node::Op::input) n.shape = mix(0, text_hash("input " + n.name));
    program_.nodes.push_back(n);
    return static_cast<int>(program_.nodes.size()) - 1;
  }

  static std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
    // splitmix64 of h ⊕ v: a well-spread, platform-independent combination
    std::uint64_t z = h ^ (v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2));
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  static std::uint64_t text_hash(const std::string& text) { return fnv1a64(text); }
  std::uint64_t shape_of(const Node& n) const {
    std::uint64_t h = mix(static_cast<std::uint64_t>(n.op) + 1, text_hash(n.name));
    for (size_t k = 0; k < n.args.size(); ++k)
      h = mix(h, mix(program_.nodes[n.args[k]].shape, k < n.negated.size() && n.negated[k] ? 2 : 1));
    return h;
  }
  std::uint64_t shape(int id) const { return id < 0 ? 0 : program_.nodes[id].shape; }

  /// The node for an operation, reusing an identical one when it exists.
  int intern(Node n) {
    n.shape = shape_of(n);
    const Key key{static_cast<int>(n.op), n.args, n.negated, n.name};
    const auto found = interned_.find(key);
    if (found != interned_.end()) return found->second;
    bool invariant = n.op != Node::Op::input;
    for (int a : n.args) invariant = invariant && invariant_.count(a) > 0;
    const int id = add_node(n);
    if (invariant || n.op == Node::Op::constant) invariant_.insert(id);
    interned_[key] = id;
    return id;
  }

  int constant(const ex& value) {
    Node n;
    n.op = Node::Op::constant;
    n.value = value;
    n.name = order_.key(value);  // the exact value, spelled the same in every run
    return intern(n);
  }

  static bool is_negative(const ex& c) {
    const ex v = GiNaC::evalf(c);
    return is_a<numeric>(v) && ex_to<numeric>(v).is_real() && ex_to<numeric>(v) < 0;
  }
  static bool is_one(const ex& c) { return (c - 1).is_zero(); }

  /// The node of a sum with every sign flipped (no negation needed afterwards).
  int flipped(int id) {
    Node n = program_.nodes[id];
    for (size_t k = 0; k < n.negated.size(); ++k) n.negated[k] = !n.negated[k];
    return intern(n);
  }

  /// A node computing scale · node.
  int materialise(Ref r) {
    if (r.node < 0) return constant(r.scale);
    if (is_one(r.scale)) return r.node;
    ex scale = r.scale;
    int node = r.node;
    if (is_negative(scale)) {
      scale = -scale;
      const Node& n = program_.nodes[node];
      int sum_factor = -1;  // a product with a sum among its factors: flip that sum instead
      if (n.op == Node::Op::mul)
        for (int a : n.args)
          if (program_.nodes[a].op == Node::Op::add) sum_factor = a;
      if (n.op == Node::Op::add) {
        node = flipped(node);
      } else if (sum_factor >= 0) {
        std::vector<int> factors = n.args;
        *std::find(factors.begin(), factors.end(), sum_factor) = flipped(sum_factor);
        node = make_product(factors);
      } else if (is_one(scale)) {
        Node n;
        n.op = Node::Op::neg;
        n.args = {node};
        return intern(n);
      } else {
        scale = -scale;  // a negative constant factor costs no more than a positive one
      }
    }
    if (is_one(scale)) return node;
    return make_product({constant(scale), node});
  }

  /// An n-ary sum of scaled terms, made monic: its first term (by node) has scale 1.
  Ref make_sum(const std::vector<Ref>& terms) {
    std::map<int, ex> merged;
    for (const Ref& t : terms) {
      auto [it, fresh] = merged.emplace(t.node, t.scale);
      if (!fresh) it->second += t.scale;
    }
    // A term that is itself a sum is opened up when that cancels something:
    // ż − (ż + r) is −r, not a subtraction of a sum that holds ż.
    for (bool opened = true; opened;) {
      opened = false;
      for (const auto& [node, scale] : merged) {
        if (node < 0 || scale.is_zero() || program_.nodes[node].op != Node::Op::add) continue;
        const Node inner = program_.nodes[node];
        std::map<int, ex> trial = merged;
        trial.erase(node);
        for (size_t k = 0; k < inner.args.size(); ++k) {
          auto [it, fresh] = trial.emplace(inner.args[k], inner.negated[k] ? ex(-scale) : scale);
          if (!fresh) it->second += inner.negated[k] ? ex(-scale) : scale;
        }
        size_t before = 0, after = 0;
        for (const auto& t : merged) before += !t.second.is_zero();
        for (const auto& t : trial) after += !t.second.is_zero();
        if (after < before + inner.args.size() - 1) {
          merged = trial;
          opened = true;
          break;
        }
      }
    }
    std::vector<Ref> kept;
    for (const auto& [node, scale] : merged)
      if (!scale.is_zero()) kept.push_back({node, scale});
    std::sort(kept.begin(), kept.end(), [&](const Ref& a, const Ref& b) {
      return a.node < 0 ? b.node >= 0 : b.node >= 0 && shape(a.node) < shape(b.node);
    });
    if (kept.empty()) return {-1, 0};
    if (kept.size() == 1) return kept.front();
    // The scale pulled out: that of a coordinate-dependent term (parameter-only parts then
    // absorb the factors, and are computed once), the one that leaves most terms at ±1.
    bool any_variant = false;
    for (const Ref& t : kept) any_variant = any_variant || (t.node >= 0 && !invariant_.count(t.node));
    ex c0 = 0;
    int best = -1;
    for (const Ref& candidate : kept) {
      if (candidate.node < 0 || (any_variant && invariant_.count(candidate.node))) continue;
      int units = 0;
      for (const Ref& t : kept) units += GiNaC::abs(ex_to<numeric>(GiNaC::evalf(t.scale / candidate.scale))) == 1;
      if (units > best) best = units, c0 = candidate.scale;
    }
    Node n;
    n.op = Node::Op::add;
    for (const Ref& t : kept) {
      const ex s = t.scale / c0;
      const bool negative = is_negative(s);
      n.args.push_back(t.node < 0 ? constant(negative ? -s : s)
                                  : materialise({t.node, negative ? -s : s}));
      n.negated.push_back(negative);
    }
    // canonical argument order (by node), kept with its signs
    std::vector<size_t> order(n.args.size());
    for (size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](size_t x, size_t y) {
      const bool nx = n.negated[x], ny = n.negated[y];
      return n.args[x] != n.args[y] ? shape(n.args[x]) < shape(n.args[y]) : nx < ny;
    });
    std::vector<std::pair<int, bool>> signed_terms;
    for (size_t k : order) signed_terms.emplace_back(n.args[k], n.negated[k]);
    signed_terms = factor_common(signed_terms);
    if (signed_terms.size() == 1)
      return {signed_terms.front().first, signed_terms.front().second ? ex(-c0) : c0};
    Node sorted;
    sorted.op = Node::Op::add;
    for (const auto& [node, negated] : signed_terms) {
      sorted.args.push_back(node);
      sorted.negated.push_back(negated);
    }
    return {intern(sorted), c0};
  }

  /// The factors of a term: the arguments of a product, or the term itself.
  std::vector<int> factors_of(int id) const {
    const Node& n = program_.nodes[id];
    if (n.op == Node::Op::mul) return n.args;
    return {id};
  }

  /// a·c ± b·c ± d → (a ± b)·c ± d, greedily by the factor most terms share: k terms
  /// sharing a factor save k − 1 multiplications.
  std::vector<std::pair<int, bool>> factor_common(std::vector<std::pair<int, bool>> terms) {
    for (;;) {
      std::map<int, int> count;
      for (const auto& t : terms) {
        std::vector<int> f = factors_of(t.first);
        if (f.size() < 2) continue;
        std::sort(f.begin(), f.end());
        f.erase(std::unique(f.begin(), f.end()), f.end());
        for (int x : f) ++count[x];
      }
      int best = -1, best_count = 1;
      for (const auto& [factor, c] : count)
        if (c > best_count || (c == best_count && best >= 0 && shape(factor) < shape(best)))
          best = factor, best_count = c;
      if (best < 0) return terms;
      std::vector<std::pair<int, bool>> rest, kept;
      for (const auto& t : terms) {
        std::vector<int> f = factors_of(t.first);
        const auto at = f.size() >= 2 ? std::find(f.begin(), f.end(), best) : f.end();
        if (at == f.end()) {
          kept.push_back(t);
          continue;
        }
        f.erase(at);
        rest.emplace_back(make_product(f), t.second);
      }
      // the sum of the cofactors, through make_sum (so that it cancels and shares too)
      std::vector<Ref> cofactors;
      for (const auto& r : rest) cofactors.push_back({r.first, r.second ? ex(-1) : ex(1)});
      const Ref inner = make_sum(cofactors);
      const bool negative = is_negative(inner.scale);
      const ex magnitude = negative ? ex(-inner.scale) : inner.scale;
      std::vector<int> factors{best};
      if (inner.node >= 0) factors.push_back(inner.node);
      if (!is_one(magnitude)) factors.push_back(constant(magnitude));
      if (inner.scale.is_zero()) continue;  // everything cancelled
      kept.emplace_back(make_product(factors), negative);
      terms = kept;
      if (terms.size() == 1) return terms;
    }
  }

  /// An n-ary product of nodes (−1 entries, the unit, are dropped); −1 when empty.
  int make_product(std::vector<int> factors) {
    std::vector<int> kept;
    for (int f : factors)
      if (f >= 0) kept.push_back(f);
    if (kept.empty()) return -1;
    if (kept.size() == 1) return kept.front();
    std::sort(kept.begin(), kept.end(), [&](int a, int b) { return shape(a) < shape(b); });
    Node n;
    n.op = Node::Op::mul;
    n.args = kept;
    return intern(n);
  }

  /// base^exponent for a positive integer exponent, by squaring (x³ = x²·x, x⁴ = (x²)²).
  int power(int base, long exponent) {
    if (exponent == 1) return base;
    const int half = power(base, exponent / 2);
    const int square = make_product({half, half});
    return exponent % 2 ? make_product({square, base}) : square;
  }

  int unary(Node::Op op, int arg, const std::string& name = "") {
    Node n;
    n.op = op;
    n.args = {arg};
    n.name = name;
    return intern(n);
  }

  Ref build(const ex& e) {
    const auto memo = memo_.find(e);
    if (memo != memo_.end()) return memo->second;
    const Ref r = build_uncached(e);
    memo_[e] = r;
    return r;
  }

  Ref build_sum(const ex& e) {
    std::vector<Ref> variant, invariant;
    for (const ex& operand : order_.operands(e)) {
      const Ref r = build(operand);
      (r.node < 0 || invariant_.count(r.node) ? invariant : variant).push_back(r);
    }
    if (invariant.empty() || variant.empty()) {
      variant.insert(variant.end(), invariant.begin(), invariant.end());
      return make_sum(variant);
    }
    // The parameter-only part, one monic node shared by every sum that has it, is added last,
    // to the sum of the terms that vary: l² − (dx² + dy²), as hand-written kernels add their
    // invariants. In float this rounds the smaller partial sum first (ρ² ≤ l², while l² − dy²
    // stays near l²), and the invariant stays one operand that a caller could precompute.
    const Ref varying = variant.size() >= 2 ? make_sum(variant) : variant.front();
    const Ref fixed = invariant.size() >= 2 ? make_sum(invariant) : invariant.front();
    return make_sum({varying, fixed});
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
        if (b.node >= 0) side.push_back(power(b.node, n));
        scale *= GiNaC::pow(b.scale, k);
      } else if (magnitude.denom() == 2) {
        // √(c·node) = √|c| · √(±node): the root of a monic (or flipped) node
        const bool negative = is_negative(b.scale);
        const int inner = negative ? materialise({b.node, -1}) : b.node;
        const int root = unary(Node::Op::sqrt, inner);
        side.push_back(power(root, magnitude.numer().to_long()));
        scale *= GiNaC::pow(negative ? -b.scale : b.scale, k);
      } else {
        numerator.push_back(general_power(base, exponent));
      }
    }
    const int num = make_product(numerator);
    if (denominator.empty()) return {num, scale};
    const int den = make_product(denominator);
    Node n;
    if (num < 0) {
      n.op = Node::Op::recip;
      n.args = {den};
    } else {
      n.op = Node::Op::div;
      n.args = {num, den};
    }
    return {intern(n), scale};
  }

  int general_power(const ex& base, const ex& exponent) {
    Node n;
    n.op = Node::Op::function;
    n.name = "pow";
    n.args = {materialise(build(base)), materialise(build(exponent))};
    return intern(n);
  }

  Ref build_function(const ex& e) {
    const std::string name = ex_to<GiNaC::function>(e).get_name();
    // the loader admits only the functions of the table; a derivation makes no others
    const FunctionInfo* info = find_function(name);
    if (!info || static_cast<int>(e.nops()) != info->arity)
      throw std::logic_error("the function table has no '" + name + "' of " + std::to_string(e.nops()) + " arguments");
    Node n;
    n.op = Node::Op::function;
    n.name = name;
    for (size_t i = 0; i < e.nops(); ++i) n.args.push_back(materialise(build(e.op(i))));
    return {intern(n), 1};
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
    if (is_a<GiNaC::mul>(e)) return build_product(order_.operands(e));
    if (is_a<GiNaC::function>(e)) return build_function(e);
    std::ostringstream out;
    out << e;
    throw std::runtime_error("the optimiser cannot translate '" + out.str() + "'");
  }

  /// Argument-set intersection (as SymPy's opt_cse does, pair by pair): a pair of arguments
  /// that several sums (or products) share is computed once. GiNaC's own hash-consing only
  /// finds identical subtrees; a + b + c and a + b + d share a + b only after this pass.
  /// Greedy: the pair in most nodes first; for sums the relative sign of the pair matters
  /// (a + b vs a − b), and a sum may hold it negated.
  void share_pairs(Node::Op op) {
    for (int round = 0; round < 100000; ++round) {
      // (first, second, opposite signs) → the nodes holding that pair
      std::map<std::tuple<int, int, bool>, std::vector<int>> holders;
      const std::vector<int> order = program_.schedule();
      for (int id : order) {
        const Node& n = program_.nodes[id];
        if (n.op != op) continue;
        for (size_t i = 0; i < n.args.size(); ++i)
          for (size_t j = i + 1; j < n.args.size(); ++j) {
            if (n.args[i] == n.args[j]) continue;
            const bool opposite = op == Node::Op::add && n.negated[i] != n.negated[j];
            const bool ordered = shape(n.args[i]) < shape(n.args[j]);
            const auto key = ordered ? std::make_tuple(n.args[i], n.args[j], opposite)
                                     : std::make_tuple(n.args[j], n.args[i], opposite);
            std::vector<int>& list = holders[key];
            if (list.empty() || list.back() != id) list.push_back(id);
          }
      }
      // the pair that saves most: each holder of three or more arguments saves one operation;
      // a holder that is exactly the pair serves as the shared node
      int best_saving = 0;
      std::tuple<int, int, bool> best{};
      int best_existing = -1;
      for (const auto& [key, list] : holders) {
        int larger = 0, existing = -1;
        for (int id : list) {
          if (program_.nodes[id].args.size() > 2) ++larger;
          else existing = id;
        }
        const int saving = larger - (existing < 0 ? 1 : 0);
        // ties go to the pair of smallest shapes: the same choice in every run
        const auto rank = [&](const std::tuple<int, int, bool>& k) {
          return std::make_tuple(shape(std::get<0>(k)), shape(std::get<1>(k)), std::get<2>(k));
        };
        if (saving > best_saving || (saving == best_saving && saving > 0 && rank(key) < rank(best)))
          best_saving = saving, best = key, best_existing = existing;
      }
      if (best_saving <= 0) return;
      const auto [a, b, opposite] = best;
      (void)opposite;
      const std::vector<int> holding = holders[best];
      auto sign_in = [&](int id, int arg) {
        const Node& n = program_.nodes[id];
        return op == Node::Op::add && n.negated[std::find(n.args.begin(), n.args.end(), arg) - n.args.begin()];
      };
      int shared = best_existing;
      if (shared < 0) {
        // oriented as the first holder has it (a − b stays a − b; −a − b becomes −(a + b)),
        // so that no holder is left with only subtracted terms
        int first = -1;
        for (int id : holding)
          if (program_.nodes[id].args.size() > 2 && first < 0) first = id;
        const bool na = sign_in(first, a), nb = sign_in(first, b);
        Node pair;
        pair.op = op;
        pair.args.push_back(a);  // (push_back: GCC 12 warns falsely on assigning a list here)
        pair.args.push_back(b);
        if (op == Node::Op::add) {
          pair.negated.push_back(na && nb ? false : na);
          pair.negated.push_back(na && nb ? false : nb);
        }
        shared = intern(pair);
      }
      const bool shared_a = sign_in(shared, a);  // the holder has +shared when its a has this sign
      for (int id : holding) {
        if (id == shared) continue;
        Node& n = program_.nodes[id];
        if (n.args.size() <= 2) continue;
        const size_t ia = std::find(n.args.begin(), n.args.end(), a) - n.args.begin();
        const size_t ib = std::find(n.args.begin(), n.args.end(), b) - n.args.begin();
        const bool subtract = op == Node::Op::add && n.negated[ia] != shared_a;
        std::vector<int> args;
        std::vector<bool> negated;
        for (size_t k = 0; k < n.args.size(); ++k) {
          if (k == ia || k == ib) continue;
          args.push_back(n.args[k]);
          if (op == Node::Op::add) negated.push_back(n.negated[k]);
        }
        args.push_back(shared);
        if (op == Node::Op::add) negated.push_back(subtract);
        n.args = args;
        if (op == Node::Op::add) n.negated.swap(negated);
      }
    }
  }

  /// Replaces divisions by a divisor used more than once with one reciprocal and products.
  void share_reciprocals() {
    std::map<int, int> uses;
    for (int id : program_.schedule()) {
      const Node& n = program_.nodes[id];
      if (n.op == Node::Op::div) ++uses[n.args[1]];
      if (n.op == Node::Op::recip) ++uses[n.args[0]];
    }
    std::map<int, int> reciprocal;
    for (const auto& [den, count] : uses) {
      if (count < 2) continue;
      Node r;
      r.op = Node::Op::recip;
      r.args = {den};
      reciprocal[den] = intern(r);
    }
    for (Node& n : program_.nodes) {
      if (n.op != Node::Op::div || !reciprocal.count(n.args[1])) continue;
      n.op = Node::Op::mul;
      n.args = {n.args[0], reciprocal.at(n.args[1])};
    }
  }

  Program program_;
  CanonicalOrder order_;
  std::map<ex, Ref, GiNaC::ex_is_less> bound_, memo_;
  std::map<Key, int> interned_;
  std::set<int> invariant_;
  int systems_ = 0;  ///< linear systems bound so far (names their elimination's symbols)
};

}  // namespace

std::vector<int> Program::schedule() const {
  std::vector<int> order;
  std::vector<char> state(nodes.size(), 0);
  std::function<void(int)> visit = [&](int id) {
    if (state[id]) return;
    state[id] = 1;
    for (int a : nodes[id].args) visit(a);
    order.push_back(id);
  };
  for (int out : outputs) visit(out);
  return order;
}

OpCount Program::count() const { return count_where([](int) { return true; }); }

OpCount Program::parameter_only_count() const {
  std::vector<char> invariant(nodes.size(), 0);
  for (int id : schedule()) {
    const Node& n = nodes[id];
    bool v = n.op == Node::Op::constant || (n.op == Node::Op::input && leaves[n.input_slot].invariant);
    if (n.op != Node::Op::input && n.op != Node::Op::constant && n.op != Node::Op::solution) {
      v = true;
      for (int a : n.args) v = v && invariant[a];
    }
    invariant[id] = v;
  }
  return count_where([&](int id) { return invariant[id] != 0; });
}

std::vector<char> Program::depends_on(const std::string& array) const {
  std::vector<char> varies(nodes.size(), 0);
  for (int id : schedule()) {
    const Node& n = nodes[id];
    bool v = n.op == Node::Op::input && leaves[n.input_slot].array == array;
    for (int a : n.args) v = v || varies[a];
    varies[id] = v;
  }
  return varies;
}

OpCount Program::count_depending_on(const std::string& array) const {
  const std::vector<char> varies = depends_on(array);
  return count_where([&](int id) { return varies[id] != 0; });
}

OpCount Program::count_where(const std::function<bool(int)>& selected) const {
  OpCount c;
  for (int id : schedule()) {
    if (!selected(id)) continue;
    const Node& n = nodes[id];
    const int arity = static_cast<int>(n.args.size());
    switch (n.op) {
      case Node::Op::add:
        c.add += arity - 1;
        // printed with a positive term first; only an all-negative sum needs a negation
        if (std::all_of(n.negated.begin(), n.negated.end(), [](bool b) { return b; })) ++c.add;
        break;
      case Node::Op::mul: c.mul += arity - 1; break;
      case Node::Op::div:
      case Node::Op::recip: ++c.div; break;
      case Node::Op::neg: ++c.add; break;
      case Node::Op::sqrt: ++c.sqrt; break;
      case Node::Op::function:
        switch (find_function(n.name)->cost) {
          case CostClass::sqrt: ++c.sqrt; break;
          case CostClass::trig: ++c.trig; break;
          case CostClass::other: ++c.other; break;
        }
        break;
      case Node::Op::solve: {
        // a planned elimination is counted in its own nodes (the general solve is its fallback)
        const SolveArgs layout(n);
        if (layout.planned()) break;
        const int size = static_cast<int>(layout.n);
        c.add += solve_linear_additions(size);
        c.mul += solve_linear_multiplications(size);
        c.div += size;
        break;
      }
      case Node::Op::check:  // comparisons, like the status checks, are not counted
      case Node::Op::solution:
      case Node::Op::input:
      case Node::Op::constant: break;
    }
  }
  return c;
}

std::vector<double> Program::evaluate(const std::vector<double>& leaf_values) const {
  std::vector<double> v(nodes.size(), 0.0);
  std::map<int, std::vector<double>> solutions;
  for (int id : schedule()) {
    const Node& n = nodes[id];
    auto arg = [&](int k) { return v[n.args[k]]; };
    switch (n.op) {
      case Node::Op::solve: {
        const SolveArgs layout(n);
        std::vector<double> a, b;
        for (size_t k = 0; k < layout.rhs; ++k) a.push_back(arg(static_cast<int>(k)));
        for (size_t k = 0; k < layout.n; ++k) b.push_back(arg(static_cast<int>(layout.rhs + k)));
        // as the kernel does: the planned elimination when every pivot passes its check
        bool planned = layout.planned();
        for (size_t k = layout.checks; k < layout.end; ++k) planned = planned && arg(static_cast<int>(k)) != 0;
        if (planned) {
          for (size_t k = 0; k < layout.n; ++k) b[k] = arg(static_cast<int>(layout.planned_x + k));
        } else if (!solve_numeric(a, b)) {
          b.assign(layout.n, NAN);
        }
        solutions[id] = b;
        break;
      }
      case Node::Op::solution: v[id] = solutions.at(n.args[0]).at(std::stoul(n.name)); break;
      case Node::Op::check: {
        bool ok = arg(0) != 0;
        for (size_t k = 1; k < n.args.size(); ++k) ok = ok && std::fabs(arg(k)) <= pivot_growth_limit * std::fabs(arg(0));
        v[id] = ok ? 1 : 0;
        break;
      }
      case Node::Op::input: v[id] = leaf_values.at(n.input_slot); break;
      case Node::Op::constant: v[id] = ex_to<numeric>(GiNaC::evalf(n.value)).to_double(); break;
      case Node::Op::add: {
        double s = 0;
        for (size_t k = 0; k < n.args.size(); ++k) s += n.negated[k] ? -arg(k) : arg(k);
        v[id] = s;
        break;
      }
      case Node::Op::mul: {
        double p = 1;
        for (size_t k = 0; k < n.args.size(); ++k) p *= arg(k);
        v[id] = p;
        break;
      }
      case Node::Op::div: v[id] = arg(0) / arg(1); break;
      case Node::Op::recip: v[id] = 1.0 / arg(0); break;
      case Node::Op::neg: v[id] = -arg(0); break;
      case Node::Op::sqrt: v[id] = std::sqrt(arg(0)); break;
      case Node::Op::function: {
        const FunctionInfo& f = *find_function(n.name);
        v[id] = f.arity == 1 ? f.evaluate1(arg(0)) : f.evaluate2(arg(0), arg(1));
        break;
      }
    }
  }
  std::vector<double> result;
  for (int out : outputs) result.push_back(v[out]);
  return result;
}

Program optimise(const Kernel& kernel, const std::vector<Leaf>& leaves) {
  Builder builder(leaves);
  for (const Binding& b : kernel.bindings) {
    if (b.system) builder.bind_system(*b.system);
    else builder.bind(b.target, b.value);
  }
  for (const Variable& out : kernel.outputs) builder.output(out.value);
  return builder.finish();
}

namespace {

std::vector<Leaf> leaves_for(const Model& model, const Kernel& kernel, bool parameters,
                             const std::vector<GiNaC::symbol>* unknowns) {
  std::vector<Leaf> leaves;
  if (parameters)
    for (const Parameter& p : model.parameters) leaves.push_back({p.symbol, "p." + p.name, true, "", 0});
  for (size_t i = 0; i < kernel.inputs.size(); ++i) {
    const auto s = ex_to<GiNaC::symbol>(kernel.inputs[i].value);
    leaves.push_back({s, s.get_name(), false, "in", static_cast<int>(i)});
  }
  if (unknowns)
    for (size_t i = 0; i < unknowns->size(); ++i)
      leaves.push_back({(*unknowns)[i], (*unknowns)[i].get_name(), false, "u", static_cast<int>(i)});
  return leaves;
}

}  // namespace

CompiledKernel compile_kernel(const Model& model, const Kernel& kernel, bool parameters_as_leaves) {
  CompiledKernel c;
  if (!kernel.newton) {
    c.body = optimise(kernel, leaves_for(model, kernel, parameters_as_leaves, nullptr));
    return c;
  }
  c.newton = true;
  c.closed_form = kernel.newton->guess_is_exact;
  const std::vector<GiNaC::symbol>& u = kernel.newton->unknowns;
  const std::vector<Leaf> with_unknowns = leaves_for(model, kernel, parameters_as_leaves, &u);
  c.step = optimise(kernel.step.front(), with_unknowns);
  c.body = optimise(kernel, with_unknowns);
  c.guess = optimise(initial_guess_kernel(kernel), leaves_for(model, kernel, parameters_as_leaves, nullptr));
  return c;
}

OpCount CompiledKernel::parameter_only_count() const {
  OpCount total = body.parameter_only_count();
  if (closed_form) total += guess.parameter_only_count();
  else if (newton) total += step.parameter_only_count();
  return total;
}

OpCount CompiledKernel::count() const {
  OpCount total = body.count();
  if (closed_form) total += guess.count();
  else if (newton) total += step.count();
  return total;
}

namespace {
void count_tree(const ex& e, OpCount& c) {
  if (symbol_free(e) || is_a<GiNaC::symbol>(e)) return;
  for (size_t i = 0; i < e.nops(); ++i) count_tree(e.op(i), c);
  const int arity = static_cast<int>(e.nops());
  if (is_a<GiNaC::add>(e)) {
    c.add += arity - 1;
  } else if (is_a<GiNaC::mul>(e)) {
    c.mul += arity - 1;
  } else if (is_a<GiNaC::power>(e)) {
    const ex k = e.op(1);
    if (k.info(GiNaC::info_flags::integer)) {
      const long n = std::labs(ex_to<numeric>(k).to_long());
      c.mul += static_cast<int>(n - 1);
      if (ex_to<numeric>(k) < 0) ++c.div;
    } else if (is_a<numeric>(k) && ex_to<numeric>(k).denom() == 2) {
      ++c.sqrt;
      if (ex_to<numeric>(k) < 0) ++c.div;
    } else {
      ++c.other;
    }
  } else if (is_a<GiNaC::function>(e)) {
    ++c.trig;
  }
}
}  // namespace

OpCount count_unoptimised(const Kernel& kernel) {
  OpCount c;
  for (const Binding& b : kernel.bindings) {
    if (!b.system) {
      count_tree(b.value, c);
      continue;
    }
    const int n = static_cast<int>(b.system->A.rows());
    for (unsigned i = 0; i < b.system->A.rows(); ++i) {
      for (unsigned j = 0; j < b.system->A.cols(); ++j) count_tree(b.system->A(i, j), c);
      count_tree(b.system->b[i], c);
    }
    c.add += solve_linear_additions(n);
    c.mul += solve_linear_multiplications(n);
    c.div += n;
  }
  for (const Variable& out : kernel.outputs) count_tree(out.value, c);
  return c;
}

OpCount count_unoptimised_call(const Kernel& kernel) {
  OpCount c = count_unoptimised(kernel);
  if (!kernel.newton) return c;
  if (!kernel.newton->guess_is_exact) return c += count_unoptimised(kernel.step.front());
  return c += count_unoptimised(initial_guess_kernel(kernel));
}

}  // namespace mechgen

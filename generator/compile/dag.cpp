// The hash-consed node store (dag.hpp): interning, shapes, constants, and the canonical forms
// of sums and products.
#include "compile/dag.hpp"

#include "model/hash.hpp"

#include <algorithm>
#include <sstream>

namespace mechgen {

using GiNaC::ex;
using GiNaC::ex_to;
using GiNaC::is_a;
using GiNaC::numeric;

const std::string& CanonicalOrder::key(const ex& e) {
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

std::vector<ex> CanonicalOrder::operands(const ex& e) {
  std::vector<ex> ops;
  for (size_t i = 0; i < e.nops(); ++i) ops.push_back(e.op(i));
  std::sort(ops.begin(), ops.end(), [&](const ex& a, const ex& b) { return key(a) < key(b); });
  return ops;
}

namespace {

std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  // splitmix64 of h ⊕ v: a well-spread, platform-independent combination
  std::uint64_t z = h ^ (v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2));
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

std::string data_text(const Node& n, const std::vector<Leaf>& leaves) {
  switch (n.op) {
    case Node::Op::input: return leaves[n.input_slot()].spelling;
    case Node::Op::function: return std::string(n.function().name);
    case Node::Op::constant: return n.constant().text;
    case Node::Op::solve: return std::to_string(n.solve().n) + (n.solve().planned ? " static pivots" : "");
    case Node::Op::solution: return std::to_string(n.solution_index());
    default: return "";
  }
}

Dag::Dag(const std::vector<Leaf>& leaves) {
  program_.leaves = leaves;
  for (size_t slot = 0; slot < leaves.size(); ++slot) {
    Node n;
    n.op = Node::Op::input;
    n.data = InputRef{static_cast<int>(slot)};
    const int id = add_node(n);
    if (leaves[slot].invariant) invariant_.insert(id);
  }
}

int Dag::add_node(Node n) {
  if (n.op == Node::Op::input) n.shape = mix(0, fnv1a64("input " + data_text(n, program_.leaves)));
  program_.nodes.push_back(n);
  return static_cast<int>(program_.nodes.size()) - 1;
}

std::uint64_t Dag::shape_of(const Node& n) const {
  std::uint64_t h = mix(static_cast<std::uint64_t>(n.op) + 1, fnv1a64(data_text(n, program_.leaves)));
  for (size_t k = 0; k < n.args.size(); ++k)
    h = mix(h, mix(program_.nodes[n.args[k]].shape, k < n.negated.size() && n.negated[k] ? 2 : 1));
  return h;
}

int Dag::intern(Node n) {
  n.shape = shape_of(n);
  const Key key{static_cast<int>(n.op), n.args, n.negated, data_text(n, program_.leaves)};
  const auto found = interned_.find(key);
  if (found != interned_.end()) return found->second;
  bool invariant = n.op != Node::Op::input;
  for (int a : n.args) invariant = invariant && invariant_.count(a) > 0;
  const int id = add_node(n);
  if (invariant || n.op == Node::Op::constant) invariant_.insert(id);
  interned_[key] = id;
  return id;
}

int Dag::constant(const ex& value) {
  Node n;
  n.op = Node::Op::constant;
  n.data = ConstantValue{value, order_.key(value)};  // the exact value, spelled the same in every run
  return intern(n);
}

int Dag::unary(Node::Op op, int arg) {
  Node n;
  n.op = op;
  n.args = {arg};
  return intern(n);
}

bool Dag::is_negative(const ex& c) {
  const ex v = GiNaC::evalf(c);
  return is_a<numeric>(v) && ex_to<numeric>(v).is_real() && ex_to<numeric>(v) < 0;
}

bool Dag::is_one(const ex& c) { return (c - 1).is_zero(); }

// GiNaC sees most exact zeros, not all: a sum of products of radicals such as
// (3 + √3)√6 + (√3 − 3)√6 − 6√2 stays as it is (to it √3·√6 is not 3√2). Such a zero kept as a
// term's scale could become the scale pulled out of a sum (make_sum), a divisor: a baked
// six-leg platform's inverse dynamics got the constant −3.8·10⁷⁸ (−inf in float) that way.
// So a constant sum counts as zero when, at 60 digits, it is below 10⁻⁴⁰ of its largest
// term: no constant of a model cancels forty digits by accident.
ex Dag::zero_if_cancelled(const ex& c) {
  if (!is_a<GiNaC::add>(c)) return c;
  const long saved = GiNaC::Digits;
  GiNaC::Digits = 60;
  const ex value = GiNaC::evalf(c);
  numeric largest = 0;
  bool real = is_a<numeric>(value) && ex_to<numeric>(value).is_real();
  for (size_t k = 0; real && k < c.nops(); ++k) {
    const ex term = GiNaC::evalf(c.op(k));
    real = is_a<numeric>(term) && ex_to<numeric>(term).is_real();
    if (real && largest < GiNaC::abs(ex_to<numeric>(term))) largest = GiNaC::abs(ex_to<numeric>(term));
  }
  GiNaC::Digits = saved;
  if (!real) return c;
  return GiNaC::abs(ex_to<numeric>(value)) <= largest * numeric(1, 10).power(40) ? ex(0) : c;
}

/// The node of a sum with every sign flipped (no negation needed afterwards).
int Dag::flipped(int id) {
  Node n = program_.nodes[id];
  for (size_t k = 0; k < n.negated.size(); ++k) n.negated[k] = !n.negated[k];
  return intern(n);
}

int Dag::materialise(Ref r) {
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

/// A node that materialise() made of a scaled node, c·x (or −x), as that Ref; any other as
/// itself with scale 1.
Ref Dag::unscaled(int id) const {
  const Node& n = program_.nodes[id];
  if (n.op == Node::Op::neg) return {n.args[0], -1};
  if (n.op != Node::Op::mul || n.args.size() != 2) return {id, 1};
  for (int k = 0; k < 2; ++k)
    if (program_.nodes[n.args[k]].op == Node::Op::constant)
      return {n.args[1 - k], program_.nodes[n.args[k]].constant().exact};
  return {id, 1};
}

/// A term that is itself a sum is opened up when that cancels something:
/// ż − (ż + r) is −r, and (x + c·y) − c·y is x, not a subtraction of a sum that holds c·y.
std::map<int, ex> Dag::open_cancelling_sums(std::map<int, ex> merged) const {
  for (bool opened = true; opened;) {
    opened = false;
    for (const auto& [node, scale] : merged) {
      if (node < 0 || scale.is_zero() || program_.nodes[node].op != Node::Op::add) continue;
      const Node inner = program_.nodes[node];
      std::map<int, ex> trial = merged;
      trial.erase(node);
      for (size_t k = 0; k < inner.args.size(); ++k) {
        const ex sign = inner.negated[k] ? ex(-scale) : scale;
        // an argument c·y of the inner sum that cancels a term y of the outer one:
        // (x + c·y) − c·y is x
        const Ref term = unscaled(inner.args[k]);
        const auto outer = merged.find(term.node);
        const bool cancels = outer != merged.end() && zero_if_cancelled(outer->second + sign * term.scale).is_zero();
        const int key = cancels ? term.node : inner.args[k];
        const ex s = cancels ? ex(sign * term.scale) : sign;
        auto [it, fresh] = trial.emplace(key, s);
        if (!fresh) it->second = zero_if_cancelled(it->second + s);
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
  return merged;
}

/// An n-ary sum of scaled terms, made monic: its first term (by node) has scale 1.
Ref Dag::make_sum(const std::vector<Ref>& terms) {
  std::map<int, ex> merged;
  for (const Ref& t : terms) {
    auto [it, fresh] = merged.emplace(t.node, t.scale);
    if (!fresh) it->second = zero_if_cancelled(it->second + t.scale);
  }
  merged = open_cancelling_sums(merged);
  std::vector<Ref> kept;
  for (const auto& [node, scale] : merged)
    if (!zero_if_cancelled(scale).is_zero()) kept.push_back({node, scale});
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
std::vector<int> Dag::factors_of(int id) const {
  const Node& n = program_.nodes[id];
  if (n.op == Node::Op::mul) return n.args;
  return {id};
}

/// a·c ± b·c ± d → (a ± b)·c ± d, greedily by the factor most terms share: k terms
/// sharing a factor save k − 1 multiplications.
std::vector<std::pair<int, bool>> Dag::factor_common(std::vector<std::pair<int, bool>> terms) {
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

int Dag::make_product(std::vector<int> factors) {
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

int Dag::power(int base, long exponent) {
  if (exponent == 1) return base;
  const int half = power(base, exponent / 2);
  const int square = make_product({half, half});
  return exponent % 2 ? make_product({square, base}) : square;
}

}  // namespace mechgen

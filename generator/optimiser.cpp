#include "optimiser.hpp"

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

bool symbol_free(const ex& e) {
  if (is_a<GiNaC::symbol>(e)) return false;
  for (size_t i = 0; i < e.nops(); ++i)
    if (!symbol_free(e.op(i))) return false;
  return true;
}

bool negative_constant(const ex& c) {
  const ex v = GiNaC::evalf(c);
  return is_a<numeric>(v) && ex_to<numeric>(v).is_real() && ex_to<numeric>(v) < 0;
}

/// A node and a sign: the value is −node when `negative`.
struct Ref {
  int node = -1;
  bool negative = false;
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
      bound_[leaves[slot].symbol] = {id, false};
      if (leaves[slot].invariant) invariant_.insert(id);
    }
  }

  void bind(const GiNaC::symbol& s, const ex& value) { bound_[s] = build(value); }
  void output(const ex& value) { program_.outputs.push_back(materialise(build(value))); }

  Program finish() {
    share_reciprocals();
    return std::move(program_);
  }

 private:
  int add_node(const Node& n) {
    program_.nodes.push_back(n);
    return static_cast<int>(program_.nodes.size()) - 1;
  }

  /// The node for an operation, reusing an identical one when it exists.
  int intern(Node n) {
    std::string tag = n.name;
    if (n.op == Node::Op::constant) {
      std::ostringstream out;
      out << n.value;
      tag = out.str();
    }
    const Key key{static_cast<int>(n.op), n.args, n.negated, tag};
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
    return intern(n);
  }

  bool is_constant(int id, const ex& value) const {
    const Node& n = program_.nodes[id];
    return n.op == Node::Op::constant && (n.value - value).is_zero();
  }

  int materialise(Ref r) {
    if (!r.negative) return r.node;
    if (program_.nodes[r.node].op == Node::Op::add) {
      // −(a + b − c) is the sum −a − b + c: flip the signs instead of negating afterwards.
      Node flipped = program_.nodes[r.node];
      for (size_t k = 0; k < flipped.negated.size(); ++k) flipped.negated[k] = !flipped.negated[k];
      return intern(flipped);
    }
    Node n;
    n.op = Node::Op::neg;
    n.args = {r.node};
    return intern(n);
  }

  Ref constant_ref(const ex& value) {
    if (negative_constant(value)) return {constant(-value), true};
    return {constant(value), false};
  }

  /// An n-ary sum of signed terms; normalised so that its first argument is added.
  Ref make_sum(std::vector<Ref> terms) {
    std::vector<Ref> kept;
    for (const Ref& t : terms)
      if (!is_constant(t.node, 0)) kept.push_back(t);
    if (kept.empty()) return {constant(0), false};
    if (kept.size() == 1) return kept.front();
    std::sort(kept.begin(), kept.end(), [](const Ref& a, const Ref& b) {
      return std::tie(a.node, a.negative) < std::tie(b.node, b.negative);
    });
    const bool flip = kept.front().negative;
    Node n;
    n.op = Node::Op::add;
    for (const Ref& t : kept) {
      n.args.push_back(t.node);
      n.negated.push_back(t.negative != flip);
    }
    return {intern(n), flip};
  }

  /// An n-ary product of (unsigned) factors times a sign.
  Ref make_product(std::vector<int> factors, bool negative) {
    std::vector<int> kept;
    for (int f : factors) {
      if (is_constant(f, 0)) return {constant(0), false};
      if (!is_constant(f, 1)) kept.push_back(f);
    }
    if (kept.empty()) return {constant(1), negative};
    if (kept.size() == 1) return {kept.front(), negative};
    std::sort(kept.begin(), kept.end());
    Node n;
    n.op = Node::Op::mul;
    n.args = kept;
    return {intern(n), negative};
  }

  /// base^exponent for a positive integer exponent, by squaring (x³ = x²·x, x⁴ = (x²)²).
  int power(int base, long exponent) {
    if (exponent == 1) return base;
    const int half = power(base, exponent / 2);
    const int square = make_product({half, half}, false).node;
    return exponent % 2 ? make_product({square, base}, false).node : square;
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

  /// Splits a term c·r into its symbol-free coefficient c and the rest r.
  static std::pair<ex, ex> split_coefficient(const ex& term) {
    if (symbol_free(term)) return {term, 1};
    if (!is_a<GiNaC::mul>(term)) return {1, term};
    ex c = 1, rest = 1;
    for (size_t i = 0; i < term.nops(); ++i)
      (symbol_free(term.op(i)) ? c : rest) *= term.op(i);
    return {c, rest};
  }

  bool invariant_expression(const ex& e) const {
    if (is_a<GiNaC::symbol>(e)) {
      const auto b = bound_.find(e);
      return b != bound_.end() && invariant_.count(b->second.node) > 0;
    }
    for (size_t i = 0; i < e.nops(); ++i)
      if (!invariant_expression(e.op(i))) return false;
    return true;
  }

  Ref term(const ex& coefficient, const ex& rest) {
    if (!(coefficient - 1).is_zero() && !(coefficient + 1).is_zero() &&
        (is_a<GiNaC::power>(rest) || is_a<GiNaC::mul>(rest))) {
      // c·(…)ⁿ: let the product see the coefficient, to push it into the power.
      std::vector<ex> operands{coefficient};
      if (is_a<GiNaC::power>(rest)) operands.push_back(rest);
      else
        for (size_t i = 0; i < rest.nops(); ++i) operands.push_back(rest.op(i));
      return build_product(operands);
    }
    const Ref r = build(rest);
    if ((coefficient - 1).is_zero()) return r;
    if ((coefficient + 1).is_zero()) return {r.node, !r.negative};
    const Ref c = constant_ref(coefficient);
    const Ref product = make_product({c.node, r.node}, c.negative != r.negative);
    return product;
  }

  Ref build_sum(const ex& e) {
    std::vector<std::pair<ex, ex>> variant, invariant;
    for (size_t i = 0; i < e.nops(); ++i) {
      const auto split = split_coefficient(e.op(i));
      (invariant_expression(split.second) ? invariant : variant).push_back(split);
    }
    std::vector<Ref> terms;
    for (const auto& [c, r] : variant) terms.push_back(term(c, r));
    if (invariant.size() >= 2 && !variant.empty()) {
      // The parameter-only part: c0 · (r0 + c1/c0 r1 + …), shared by every sum that has it.
      const ex c0 = invariant.front().first;
      std::vector<Ref> inner;
      for (const auto& [c, r] : invariant) inner.push_back(term(c / c0, r));
      const Ref group = make_sum(inner);
      const Ref scaled = term(c0, 1);  // c0 as a signed constant
      terms.push_back(make_product({scaled.node, group.node}, scaled.negative != group.negative));
    } else {
      for (const auto& [c, r] : invariant) terms.push_back(term(c, r));
    }
    return make_sum(terms);
  }

  /// c · base^n with rational c = ±rⁿ: the content GiNaC pulled out goes back inside.
  static bool push_content(const ex& coefficient, const ex& base, long n, ex& new_base, ex& sign) {
    if (!is_a<numeric>(coefficient) || !is_a<GiNaC::add>(base) || n < 2) return false;
    const numeric c = ex_to<numeric>(coefficient);
    if (!c.is_rational() || c.is_zero()) return false;
    const ex root = GiNaC::pow(GiNaC::abs(c), numeric(1, n));
    if (!is_a<numeric>(root) || !ex_to<numeric>(root).is_rational()) return false;
    new_base = GiNaC::expand(root * base);
    sign = c < 0 ? -1 : 1;
    return true;
  }

  /// A product of factors (the operands of a GiNaC mul, or one lone power).
  Ref build_product(const std::vector<ex>& operands) {
    struct Factor {
      ex base, exponent;
    };
    std::vector<Factor> factors;
    ex coefficient = 1;
    for (const ex& f : operands) {
      if (symbol_free(f)) coefficient *= f;
      else if (is_a<GiNaC::power>(f)) factors.push_back({f.op(0), f.op(1)});
      else factors.push_back({f, 1});
    }
    // Push a perfect-power numeric coefficient back into an integer power of a sum:
    // GiNaC writes (x + a/2)² as ¼(2x + a)², which costs two more multiplications.
    for (Factor& f : factors) {
      if (!f.exponent.info(GiNaC::info_flags::posint)) continue;
      ex new_base, sign;
      if (push_content(coefficient, f.base, ex_to<numeric>(f.exponent).to_long(), new_base, sign)) {
        coefficient = sign;
        f.base = new_base;  // kept apart from GiNaC, which would pull the content out again
        break;
      }
    }
    bool negative = false;
    std::vector<int> numerator, denominator;
    if (!(coefficient - 1).is_zero()) {
      const Ref c = constant_ref(coefficient);
      negative = c.negative;
      numerator.push_back(c.node);
    }
    for (const Factor& f : factors) add_power_factor(f.base, f.exponent, numerator, denominator, negative);
    const Ref num = make_product(numerator, negative);
    if (denominator.empty()) return num;
    const int den = make_product(denominator, false).node;
    Node n;
    if (is_constant(num.node, 1)) {
      n.op = Node::Op::recip;
      n.args = {den};
    } else {
      n.op = Node::Op::div;
      n.args = {num.node, den};
    }
    return {intern(n), num.negative};
  }

  /// Puts base^exponent into the numerator or the denominator, as products and square roots.
  void add_power_factor(const ex& base, const ex& exponent, std::vector<int>& numerator,
                        std::vector<int>& denominator, bool& negative) {
    if (!is_a<numeric>(exponent) || !ex_to<numeric>(exponent).is_rational()) {
      numerator.push_back(general_power(base, exponent));
      return;
    }
    const numeric k = ex_to<numeric>(exponent);
    std::vector<int>& side = k > 0 ? numerator : denominator;
    const numeric magnitude = GiNaC::abs(k);
    if (magnitude.is_integer()) {
      const Ref b = build(base);
      const long n = magnitude.to_long();
      if (b.negative && n % 2) negative = !negative;
      side.push_back(power(b.node, n));
    } else if (magnitude.denom() == 2) {
      const int root = unary(Node::Op::sqrt, materialise(build(base)));
      side.push_back(power(root, magnitude.numer().to_long()));
    } else {
      numerator.push_back(general_power(base, exponent));
    }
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
    static const std::set<std::string> known = {"sin",  "cos", "tan", "asin", "acos",
                                                "atan", "exp", "log", "abs"};
    Node n;
    n.op = Node::Op::function;
    if (known.count(name)) {
      n.name = name;
    } else if (name == "atan2") {
      n.name = "atan2";
    } else {
      throw std::runtime_error("the emitter has no C function for '" + name + "'");
    }
    for (size_t i = 0; i < e.nops(); ++i) n.args.push_back(materialise(build(e.op(i))));
    return {intern(n), false};
  }

  Ref build_uncached(const ex& e) {
    if (symbol_free(e)) return constant_ref(e);
    if (is_a<GiNaC::symbol>(e)) {
      const auto b = bound_.find(e);
      if (b == bound_.end())
        throw std::runtime_error("the symbol '" + ex_to<GiNaC::symbol>(e).get_name() +
                                 "' is neither an input nor bound in this kernel");
      return b->second;
    }
    if (is_a<GiNaC::add>(e)) return build_sum(e);
    if (is_a<GiNaC::power>(e)) return build_product({e});
    if (is_a<GiNaC::mul>(e)) {
      std::vector<ex> operands;
      for (size_t i = 0; i < e.nops(); ++i) operands.push_back(e.op(i));
      return build_product(operands);
    }
    if (is_a<GiNaC::function>(e)) return build_function(e);
    std::ostringstream out;
    out << e;
    throw std::runtime_error("the optimiser cannot translate '" + out.str() + "'");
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
  std::map<ex, Ref, GiNaC::ex_is_less> bound_, memo_;
  std::map<Key, int> interned_;
  std::set<int> invariant_;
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

OpCount Program::count() const {
  OpCount c;
  for (int id : schedule()) {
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
        if (n.name == "exp" || n.name == "log" || n.name == "pow" || n.name == "abs") ++c.other;
        else ++c.trig;
        break;
      case Node::Op::input:
      case Node::Op::constant: break;
    }
  }
  return c;
}

std::vector<double> Program::evaluate(const std::vector<double>& leaf_values) const {
  std::vector<double> v(nodes.size(), 0.0);
  for (int id : schedule()) {
    const Node& n = nodes[id];
    auto arg = [&](int k) { return v[n.args[k]]; };
    switch (n.op) {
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
        const std::string& f = n.name;
        if (f == "sin") v[id] = std::sin(arg(0));
        else if (f == "cos") v[id] = std::cos(arg(0));
        else if (f == "tan") v[id] = std::tan(arg(0));
        else if (f == "asin") v[id] = std::asin(arg(0));
        else if (f == "acos") v[id] = std::acos(arg(0));
        else if (f == "atan") v[id] = std::atan(arg(0));
        else if (f == "atan2") v[id] = std::atan2(arg(0), arg(1));
        else if (f == "exp") v[id] = std::exp(arg(0));
        else if (f == "log") v[id] = std::log(arg(0));
        else if (f == "abs") v[id] = std::fabs(arg(0));
        else if (f == "pow") v[id] = std::pow(arg(0), arg(1));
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
  for (const Binding& b : kernel.bindings) builder.bind(b.target, b.value);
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
  const std::vector<GiNaC::symbol>& u = kernel.newton->unknowns;
  const std::vector<Leaf> with_unknowns = leaves_for(model, kernel, parameters_as_leaves, &u);
  c.step = optimise(kernel.step.front(), with_unknowns);
  c.body = optimise(kernel, with_unknowns);
  Kernel guess{kernel.name + "_initial_guess", "", "", kernel.inputs, {}, {}, {}, {}};
  for (size_t i = 0; i < u.size(); ++i) guess.outputs.push_back({u[i].get_name(), kernel.newton->initial_guess[i], ""});
  c.guess = optimise(guess, leaves_for(model, kernel, parameters_as_leaves, nullptr));
  return c;
}

OpCount CompiledKernel::count() const {
  OpCount total = body.count();
  if (newton) {
    const OpCount s = step.count();
    total.add += s.add; total.mul += s.mul; total.div += s.div;
    total.sqrt += s.sqrt; total.trig += s.trig; total.other += s.other;
  }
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
  for (const Binding& b : kernel.bindings) count_tree(b.value, c);
  for (const Variable& out : kernel.outputs) count_tree(out.value, c);
  return c;
}

}  // namespace mechgen

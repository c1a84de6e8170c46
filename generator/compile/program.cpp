// Program: scheduling, operation counts and a double evaluation of the IR (program.hpp).
#include "compile/program.hpp"

#include "derive/linear_algebra.hpp"

#include <mechgen/linear_solve.hpp>

#include <algorithm>
#include <cmath>
#include <map>

namespace mechgen {

std::vector<int> Program::schedule() const {
  std::multimap<int, int> scale_of;  // divisor node → the scales of its checks
  for (const ConditionCheck& c : conditions) scale_of.insert({c.value, c.scale});
  std::vector<int> order;
  std::vector<char> state(nodes.size(), 0);
  std::function<void(int)> visit = [&](int id) {
    if (state[id]) return;
    state[id] = 1;
    const Node& n = nodes[id];
    if (n.op == Node::Op::div || n.op == Node::Op::recip) {
      // the divisor's conditioning scale first, so that its check precedes the division
      const auto [from, to] = scale_of.equal_range(n.args.back());
      for (auto it = from; it != to; ++it) visit(it->second);
    }
    for (int a : n.args) visit(a);
    order.push_back(id);
  };
  for (int out : outputs) visit(out);
  for (const ConditionCheck& c : conditions) visit(c.value), visit(c.scale);
  return order;
}

std::vector<char> Program::needed_by_outputs() const {
  std::vector<char> needed(nodes.size(), 0);
  std::function<void(int)> visit = [&](int id) {
    if (needed[id]) return;
    needed[id] = 1;
    for (int a : nodes[id].args) visit(a);
  };
  for (int out : outputs) visit(out);
  return needed;
}

OpCount Program::count() const { return count_where([](int) { return true; }); }

OpCount Program::condition_count() const {
  // count_where counts among the nodes the outputs need: a copy whose "outputs" are the
  // checks' nodes, restricted to what the real outputs do not need
  const std::vector<char> needed = needed_by_outputs();
  Program checks = *this;
  checks.outputs.clear();
  for (const ConditionCheck& k : conditions) checks.outputs.push_back(k.value), checks.outputs.push_back(k.scale);
  checks.conditions.clear();
  return checks.count_where([&](int id) { return needed[id] == 0; });
}

OpCount Program::parameter_only_count() const {
  std::vector<char> invariant(nodes.size(), 0);
  for (int id : schedule()) {
    const Node& n = nodes[id];
    bool v = n.op == Node::Op::constant || (n.op == Node::Op::input && leaves[n.input_slot()].invariant);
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
    bool v = n.op == Node::Op::input && leaves[n.input_slot()].array == array;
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
  const std::vector<char> needed = needed_by_outputs();
  for (int id : schedule()) {
    if (!needed[id] || !selected(id)) continue;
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
        switch (n.function().cost) {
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

std::vector<KnownSign> Program::signs() const {
  using S = KnownSign;
  std::vector<S> sign(nodes.size(), S::unknown);
  for (size_t id = 0; id < nodes.size(); ++id) {
    const Node& n = nodes[id];
    switch (n.op) {
      case Node::Op::input: sign[id] = leaves[n.input_slot()].sign; break;
      case Node::Op::constant: {
        const GiNaC::ex value = GiNaC::evalf(n.constant().exact);
        if (!GiNaC::is_a<GiNaC::numeric>(value)) break;
        const GiNaC::numeric x = GiNaC::ex_to<GiNaC::numeric>(value);
        if (x.is_real()) sign[id] = x.is_positive() ? S::positive : x.is_zero() ? S::non_negative : S::unknown;
        break;
      }
      case Node::Op::mul: {
        // non-negative when every argument that is not is repeated an even number of times
        // (x·x); never positive: a product of small positive values underflows to 0
        std::map<int, int> times;
        for (int a : n.args) ++times[a];
        bool ok = true;
        for (const auto& [a, k] : times) ok = ok && (k % 2 == 0 || sign[a] != S::unknown);
        if (ok) sign[id] = S::non_negative;
        break;
      }
      case Node::Op::add: {
        bool ok = true, one_positive = false;
        for (size_t k = 0; k < n.args.size(); ++k) {
          ok = ok && !n.negated[k] && sign[n.args[k]] != S::unknown;
          one_positive = one_positive || sign[n.args[k]] == S::positive;
        }
        if (ok) sign[id] = one_positive ? S::positive : S::non_negative;
        break;
      }
      case Node::Op::sqrt: sign[id] = sign[n.args[0]]; break;
      default: break;
    }
  }
  return sign;
}

std::vector<char> Program::bounded_away_from_zero() const {
  const std::vector<KnownSign> sign = signs();
  std::vector<char> bounded(nodes.size(), 0);
  for (size_t id = 0; id < nodes.size(); ++id) bounded[id] = sign[id] == KnownSign::positive;
  return bounded;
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
      case Node::Op::solution: v[id] = solutions.at(n.args[0]).at(n.solution_index()); break;
      case Node::Op::check: {
        bool ok = arg(0) != 0;
        for (size_t k = 1; k < n.args.size(); ++k) ok = ok && std::fabs(arg(k)) <= pivot_growth_limit * std::fabs(arg(0));
        v[id] = ok ? 1 : 0;
        break;
      }
      case Node::Op::input: v[id] = leaf_values.at(n.input_slot()); break;
      case Node::Op::constant: v[id] = GiNaC::ex_to<GiNaC::numeric>(GiNaC::evalf(n.constant().exact)).to_double(); break;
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
        const FunctionInfo& f = n.function();
        v[id] = f.arity == 1 ? f.evaluate1(arg(0)) : f.evaluate2(arg(0), arg(1));
        break;
      }
    }
  }
  std::vector<double> result;
  for (int out : outputs) result.push_back(v[out]);
  return result;
}

}  // namespace mechgen

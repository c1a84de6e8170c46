#include "evaluate/evaluate.hpp"

#include "model/functions.hpp"
#include "derive/linear_algebra.hpp"

#include <mechgen/newton.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mechgen {

using GiNaC::ex;
using GiNaC::ex_to;
using GiNaC::numeric;

namespace {

/// Evaluates a GiNaC expression tree in double at the given symbol values, straight from the
/// tree (no optimiser, no emitted code), reporting what a kernel would report: the root of a
/// negative number is outside the workspace, a division by zero is singular. Shared subtrees
/// are evaluated once (memoised by object) — GiNaC's subs() + evalf() gives the same numbers
/// but is far slower on the large trees of the dynamics.
class TreeEvaluator {
 public:
  explicit TreeEvaluator(const GiNaC::exmap& values) {
    for (const auto& [symbol, value] : values) set(symbol, GiNaC::ex_to<numeric>(GiNaC::evalf(value)).to_double());
  }

  /// Gives a symbol (an input, or a binding just computed) its value.
  void set(const ex& symbol, double value) { symbols_[symbol] = value; }

  Status operator()(const ex& e, double& result) {
    status_ = Status::ok;
    result = value(e);
    if (status_ != Status::ok) return status_;
    return std::isfinite(result) ? Status::ok : Status::non_finite;
  }

 private:
  double value(const ex& e) {
    // keyed by object; the map holds the ex so that a temporary (GiNaC's op() of a sum or a
    // product may build one) stays alive and its address is never reused for another
    const GiNaC::basic* key = &GiNaC::ex_to<GiNaC::basic>(e);
    const auto memo = memo_.find(key);
    if (memo != memo_.end()) return memo->second.second;
    const double v = compute(e);
    memo_.emplace(key, std::make_pair(e, v));
    return v;
  }

  double fail(Status s) {
    if (status_ == Status::ok) status_ = s;
    return 0;
  }

  double compute(const ex& e) {
    using GiNaC::is_a;
    if (is_a<numeric>(e)) return GiNaC::ex_to<numeric>(e).to_double();
    if (is_a<GiNaC::symbol>(e)) {
      const auto found = symbols_.find(e);
      if (found == symbols_.end()) throw std::runtime_error("a kernel expression kept a free symbol");
      return found->second;
    }
    if (is_a<GiNaC::constant>(e)) return GiNaC::ex_to<numeric>(GiNaC::evalf(e)).to_double();
    if (is_a<GiNaC::add>(e)) {
      double sum = 0;
      for (size_t i = 0; i < e.nops(); ++i) sum += value(e.op(i));
      return sum;
    }
    if (is_a<GiNaC::mul>(e)) {
      double product = 1;
      for (size_t i = 0; i < e.nops(); ++i) product *= value(e.op(i));
      return product;
    }
    if (is_a<GiNaC::power>(e)) {
      const double base = value(e.op(0));
      const ex exponent = e.op(1);
      if (is_a<numeric>(exponent) && GiNaC::ex_to<numeric>(exponent).is_rational()) {
        const numeric k = GiNaC::ex_to<numeric>(exponent);
        if (base == 0 && k < 0) return fail(Status::singular);
        if (k.is_integer()) return std::pow(base, k.to_double());
        if (base < 0) return fail(Status::outside_workspace);
        if (k.denom() == 2) return std::pow(std::sqrt(base), k.numer().to_double());
        return std::pow(base, k.to_double());
      }
      const double x = value(exponent);
      if (base < 0) return fail(Status::outside_workspace);
      return std::pow(base, x);
    }
    if (is_a<GiNaC::function>(e)) {
      const FunctionInfo* f = find_function(GiNaC::ex_to<GiNaC::function>(e).get_name());
      if (f && e.nops() == static_cast<size_t>(f->arity)) {
        const double x = value(e.op(0));
        if (!domain_holds(f->domain, x)) return fail(Status::outside_workspace);
        return f->arity == 1 ? f->evaluate1(x) : f->evaluate2(x, value(e.op(1)));
      }
    }
    throw std::runtime_error("cannot evaluate a kernel expression numerically");
  }

  std::map<ex, double, GiNaC::ex_is_less> symbols_;
  std::map<const GiNaC::basic*, std::pair<ex, double>> memo_;
  Status status_ = Status::ok;
};

GiNaC::exmap base_values(const Model& model, const Kernel& kernel, const std::vector<double>& parameters,
                         const std::vector<double>& inputs) {
  if (parameters.size() != model.parameters.size() || inputs.size() != kernel.inputs.size())
    throw std::invalid_argument("evaluate_symbolic: wrong number of parameters or inputs");
  GiNaC::exmap values;
  for (size_t i = 0; i < parameters.size(); ++i) values[model.parameters[i].symbol] = parameters[i];
  for (size_t i = 0; i < inputs.size(); ++i) values[kernel.inputs[i].value] = inputs[i];
  return values;
}

/// Bindings in order, then outputs, with one evaluator (shared subtrees once).
Status straight_line(const Kernel& kernel, GiNaC::exmap& values, std::vector<double>& outputs) {
  TreeEvaluator evaluate(values);
  for (const Binding& b : kernel.bindings) {
    if (b.system) {  // A x = b in double, as the kernel does
      const size_t n = b.system->b.size();
      std::vector<double> a(n * n), rhs(n);
      for (size_t i = 0; i < n; ++i) {
        for (size_t j = 0; j < n; ++j) {
          const Status s = evaluate(b.system->A(static_cast<unsigned>(i), static_cast<unsigned>(j)), a[i * n + j]);
          if (s != Status::ok) return s;
        }
        const Status s = evaluate(b.system->b[i], rhs[i]);
        if (s != Status::ok) return s;
      }
      if (b.system->determinant) {
        evaluate.set(*b.system->determinant, determinant_numeric(a));
        continue;
      }
      if (!solve_numeric(a, rhs)) return Status::singular;
      for (size_t i = 0; i < n; ++i) evaluate.set(b.system->x[i], rhs[i]);
      continue;
    }
    double v = 0;
    const Status s = evaluate(b.value, v);
    if (s != Status::ok) return s;
    evaluate.set(b.target, v);
  }
  std::vector<double> result;
  for (const Variable& out : kernel.outputs) {
    double v = 0;
    const Status s = evaluate(out.value, v);
    if (s != Status::ok) return s;
    result.push_back(v);
  }
  outputs = result;
  return Status::ok;
}

/// Whether every value is finite: a NaN or an infinity among the inputs or parameters is the
/// kernels' non_finite (GiNaC has no number for them).
bool all_finite(const std::vector<double>& a, const std::vector<double>& b) {
  for (const std::vector<double>* values : {&a, &b})
    for (double v : *values)
      if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace

Status evaluate_symbolic_from(const Model& model, const Kernel& kernel, const std::vector<double>& parameters,
                              const std::vector<double>& inputs, const std::vector<double>& warm_start,
                              std::vector<double>& outputs) {
  if (!all_finite(parameters, inputs) || !all_finite(warm_start, {})) return Status::non_finite;
  // a closed form is exact and needs no start: the emitted kernel does not read it either
  if (kernel.newton->guess_is_exact) return evaluate_symbolic(model, kernel, parameters, inputs, outputs);
  GiNaC::exmap values = base_values(model, kernel, parameters, inputs);
  const NewtonIteration& newton = *kernel.newton;
  std::vector<double> u = warm_start, delta(u.size());
  const Status solved = newton_iterate(u.data(), delta.data(), u.size(), newton.max_iterations, newton.tolerance,
                                       [&]() {
                                         GiNaC::exmap at = values;
                                         for (size_t i = 0; i < u.size(); ++i) at[newton.unknowns[i]] = u[i];
                                         std::vector<double> step;
                                         const Status s = straight_line(kernel.step.front(), at, step);
                                         if (s != Status::ok) return s;
                                         std::copy(step.begin(), step.end(), delta.begin());
                                         return Status::ok;
                                       });
  if (solved != Status::ok) return solved;
  for (size_t i = 0; i < u.size(); ++i) values[newton.unknowns[i]] = u[i];
  return straight_line(kernel, values, outputs);
}

Status evaluate_symbolic(const Model& model, const Kernel& kernel, const std::vector<double>& parameters,
                         const std::vector<double>& inputs, std::vector<double>& outputs) {
  if (!all_finite(parameters, inputs)) return Status::non_finite;
  if (!kernel.newton) {
    GiNaC::exmap values = base_values(model, kernel, parameters, inputs);
    return straight_line(kernel, values, outputs);
  }
  GiNaC::exmap values = base_values(model, kernel, parameters, inputs);
  std::vector<double> guess;
  const Status s = straight_line(initial_guess_kernel(kernel), values, guess);
  if (s != Status::ok) return s;
  if (!kernel.newton->guess_is_exact)
    return evaluate_symbolic_from(model, kernel, parameters, inputs, guess, outputs);
  for (size_t i = 0; i < guess.size(); ++i) values[kernel.newton->unknowns[i]] = guess[i];
  return straight_line(kernel, values, outputs);
}

}  // namespace mechgen

#include "evaluate/evaluate.hpp"

#include "model/functions.hpp"
#include "derive/linear_algebra.hpp"

#include <mechgen/newton.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>

namespace mechgen {

using GiNaC::ex;
using GiNaC::ex_to;
using GiNaC::numeric;

namespace {

/// A straight-line kernel (bindings, then outputs) flattened into a list of double operations:
/// each distinct subtree once (keyed by object, as GiNaC shares them), in the order a
/// depth-first walk of the bindings and then the outputs first meets it, so that evaluating
/// the list gives the numbers and the status of that walk (no optimiser, no emitted code).
/// A root of a negative number is outside the workspace, a division by zero singular, as in
/// a kernel. Built once, it evaluates a state without touching GiNaC's trees.
class Tape {
 public:
  /// `known`: the symbols given values before the bindings (parameters, inputs, unknowns).
  Tape(const Kernel& kernel, const std::vector<GiNaC::symbol>& known) {
    for (const GiNaC::symbol& s : known) slot_of(s);
    for (const Binding& b : kernel.bindings) {
      Step step;
      if (b.system) {
        const size_t n = b.system->b.size();
        step.system = b.system.get();
        for (size_t i = 0; i < n; ++i) {
          for (size_t j = 0; j < n; ++j) step.values.push_back(expression(b.system->A(i, j)));
          step.values.push_back(expression(b.system->b[i]));
        }
        if (b.system->determinant) step.targets.push_back(slot_of(*b.system->determinant));
        else
          for (const GiNaC::symbol& x : b.system->x) step.targets.push_back(slot_of(x));
      } else {
        step.values.push_back(expression(b.value));
        step.targets.push_back(slot_of(GiNaC::ex_to<GiNaC::symbol>(b.target)));
      }
      steps_.push_back(std::move(step));
    }
    for (const Variable& out : kernel.outputs) outputs_.push_back(expression(out.value));
  }

  /// The kernel at `known` (the values of the constructor's symbols, in its order).
  Status operator()(const std::vector<double>& known, std::vector<double>& outputs) const {
    std::vector<double> slots(slot_count_, 0.0), values(code_.size(), 0.0);
    std::copy(known.begin(), known.end(), slots.begin());
    size_t done = 0;  // code_[0, done) is evaluated
    auto evaluate = [&](const Expression& e, double& result) {
      Status status = Status::ok;
      for (; done < e.end; ++done) values[done] = run(code_[done], values, slots, status);
      result = values[e.result];
      if (status != Status::ok) return status;
      return std::isfinite(result) ? Status::ok : Status::non_finite;
    };
    for (const Step& step : steps_) {
      std::vector<double> v(step.values.size());
      for (size_t k = 0; k < v.size(); ++k) {
        const Status s = evaluate(step.values[k], v[k]);
        if (s != Status::ok) return s;
      }
      if (!step.system) {
        slots[step.targets[0]] = v[0];
        continue;
      }
      // A x = b in double, as the kernel does: A row by row, each row followed by its b
      const size_t n = step.system->b.size();
      std::vector<double> a(n * n), rhs(n);
      for (size_t i = 0; i < n; ++i) {
        for (size_t j = 0; j < n; ++j) a[i * n + j] = v[i * (n + 1) + j];
        rhs[i] = v[i * (n + 1) + n];
      }
      if (step.system->determinant) {
        slots[step.targets[0]] = determinant_numeric(a);
        continue;
      }
      if (!solve_numeric(a, rhs)) return Status::singular;
      for (size_t i = 0; i < n; ++i) slots[step.targets[i]] = rhs[i];
    }
    std::vector<double> result(outputs_.size());
    for (size_t k = 0; k < outputs_.size(); ++k) {
      const Status s = evaluate(outputs_[k], result[k]);
      if (s != Status::ok) return s;
    }
    outputs = result;
    return Status::ok;
  }

 private:
  enum class Op { number, symbol, add, mul, integer_power, half_power, rational_power, power, function };
  struct Instruction {
    Op op = Op::number;
    double number = 0;          ///< number: its value; the powers: the exponent (half_power: its numerator)
    int slot = 0;               ///< symbol
    std::vector<size_t> args;   ///< indices into the code
    const FunctionInfo* function = nullptr;
  };
  /// The code up to `end` computes the expression; its value is code_[result].
  struct Expression {
    size_t end = 0, result = 0;
  };
  struct Step {
    std::vector<Expression> values;  ///< a binding's value, or a system's A row by row, each row's b after it
    std::vector<int> targets;        ///< the slot of the binding, or of the system's x (or determinant)
    const LinearSystem* system = nullptr;
  };

  int slot_of(const GiNaC::symbol& s) {
    const auto [it, fresh] = slots_.emplace(s, slot_count_);
    if (fresh) ++slot_count_;
    return it->second;
  }

  Expression expression(const ex& e) {
    const size_t result = node(e);
    return {code_.size(), result};
  }

  size_t node(const ex& e) {
    // keyed by object; `kept_` holds the ex so that a temporary (GiNaC's op() of a sum or a
    // product may build one) stays alive and its address is never reused for another
    const GiNaC::basic* key = &GiNaC::ex_to<GiNaC::basic>(e);
    const auto memo = memo_.find(key);
    if (memo != memo_.end()) return memo->second;
    Instruction in = instruction(e);
    code_.push_back(std::move(in));
    kept_.push_back(e);
    memo_.emplace(key, code_.size() - 1);
    return code_.size() - 1;
  }

  Instruction instruction(const ex& e) {
    using GiNaC::is_a;
    Instruction in;
    if (is_a<numeric>(e)) return in.number = ex_to<numeric>(e).to_double(), in;
    if (is_a<GiNaC::constant>(e)) return in.number = ex_to<numeric>(GiNaC::evalf(e)).to_double(), in;
    if (is_a<GiNaC::symbol>(e)) {
      const auto found = slots_.find(ex_to<GiNaC::symbol>(e));
      if (found == slots_.end()) throw std::runtime_error("a kernel expression kept a free symbol");
      in.op = Op::symbol, in.slot = found->second;
      return in;
    }
    if (is_a<GiNaC::add>(e) || is_a<GiNaC::mul>(e)) {
      in.op = is_a<GiNaC::add>(e) ? Op::add : Op::mul;
      for (size_t i = 0; i < e.nops(); ++i) in.args.push_back(node(e.op(i)));
      return in;
    }
    if (is_a<GiNaC::power>(e)) {
      in.args.push_back(node(e.op(0)));
      const ex exponent = e.op(1);
      if (is_a<numeric>(exponent) && ex_to<numeric>(exponent).is_rational()) {
        const numeric k = ex_to<numeric>(exponent);
        in.op = k.is_integer() ? Op::integer_power : k.denom() == 2 ? Op::half_power : Op::rational_power;
        in.number = in.op == Op::half_power ? k.numer().to_double() : k.to_double();
        return in;
      }
      in.op = Op::power;
      in.args.push_back(node(exponent));
      return in;
    }
    if (is_a<GiNaC::function>(e)) {
      const FunctionInfo* f = find_function(ex_to<GiNaC::function>(e).get_name());
      if (f && e.nops() == static_cast<size_t>(f->arity)) {
        // a tree walk evaluates the second argument only inside the first one's domain; no
        // function of two arguments restricts its first (atan2; pow is a GiNaC power)
        if (f->arity == 2 && f->domain != Domain::all) throw std::logic_error("Tape: a two-argument function with a domain");
        in.op = Op::function, in.function = f;
        for (size_t i = 0; i < e.nops(); ++i) in.args.push_back(node(e.op(i)));
        return in;
      }
    }
    throw std::runtime_error("cannot evaluate a kernel expression numerically");
  }

  /// One instruction; a failure sets `status` if it is the first and gives 0.
  static double run(const Instruction& in, const std::vector<double>& values, const std::vector<double>& slots,
                    Status& status) {
    auto fail = [&](Status s) {
      if (status == Status::ok) status = s;
      return 0.0;
    };
    switch (in.op) {
      case Op::number: return in.number;
      case Op::symbol: return slots[static_cast<size_t>(in.slot)];
      case Op::add: {
        double sum = 0;
        for (size_t a : in.args) sum += values[a];
        return sum;
      }
      case Op::mul: {
        double product = 1;
        for (size_t a : in.args) product *= values[a];
        return product;
      }
      case Op::integer_power: {
        const double base = values[in.args[0]];
        if (base == 0 && in.number < 0) return fail(Status::singular);
        return std::pow(base, in.number);
      }
      case Op::half_power: {
        const double base = values[in.args[0]];
        if (base == 0 && in.number < 0) return fail(Status::singular);
        if (base < 0) return fail(Status::outside_workspace);
        return std::pow(std::sqrt(base), in.number);
      }
      case Op::rational_power: {
        const double base = values[in.args[0]];
        if (base == 0 && in.number < 0) return fail(Status::singular);
        if (base < 0) return fail(Status::outside_workspace);
        return std::pow(base, in.number);
      }
      case Op::power: {
        const double base = values[in.args[0]], x = values[in.args[1]];
        if (base < 0) return fail(Status::outside_workspace);
        return std::pow(base, x);
      }
      case Op::function: {
        const double x = values[in.args[0]];
        if (!domain_holds(in.function->domain, x)) return fail(Status::outside_workspace);
        return in.function->arity == 1 ? in.function->evaluate1(x) : in.function->evaluate2(x, values[in.args[1]]);
      }
    }
    return 0;
  }

  std::map<GiNaC::symbol, int, GiNaC::ex_is_less> slots_;
  int slot_count_ = 0;
  std::vector<Instruction> code_;
  std::vector<ex> kept_;
  std::map<const GiNaC::basic*, size_t> memo_;
  std::vector<Step> steps_;
  std::vector<Expression> outputs_;
};

/// Whether every value is finite: a NaN or an infinity among the inputs or parameters is the
/// kernels' non_finite (GiNaC has no number for them).
bool all_finite(const std::vector<double>& a, const std::vector<double>& b) {
  for (const std::vector<double>* values : {&a, &b})
    for (double v : *values)
      if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace

/// The kernel's tapes: the kernel itself (after the unknowns, for a Newton kernel), its
/// initial guess and its Newton step.
struct SymbolicEvaluator::Tapes {
  Tape kernel;
  std::optional<Tape> guess, step;
};

namespace {

/// What a kernel's tape takes first: the parameters, the inputs, then `unknowns`.
std::vector<GiNaC::symbol> known_symbols(const Model& model, const Kernel& kernel,
                                         const std::vector<GiNaC::symbol>& unknowns) {
  std::vector<GiNaC::symbol> known;
  for (const Parameter& p : model.parameters) known.push_back(p.symbol);
  for (const Variable& in : kernel.inputs) known.push_back(ex_to<GiNaC::symbol>(in.value));
  known.insert(known.end(), unknowns.begin(), unknowns.end());
  return known;
}

std::vector<double> joined(const std::vector<double>& a, const std::vector<double>& b,
                           const std::vector<double>& c = {}) {
  std::vector<double> all(a);
  all.insert(all.end(), b.begin(), b.end());
  all.insert(all.end(), c.begin(), c.end());
  return all;
}

}  // namespace

SymbolicEvaluator::SymbolicEvaluator(const Model& model, const Kernel& kernel)
    : model_(&model), kernel_(&kernel) {
  const std::vector<GiNaC::symbol> none, unknowns = kernel.newton ? kernel.newton->unknowns : none;
  tapes_ = std::make_unique<Tapes>(Tapes{Tape(kernel, known_symbols(model, kernel, unknowns)), {}, {}});
  if (kernel.newton) {
    tapes_->guess.emplace(initial_guess_kernel(kernel), known_symbols(model, kernel, none));
    if (!kernel.step.empty()) tapes_->step.emplace(kernel.step.front(), known_symbols(model, kernel, unknowns));
  }
}

SymbolicEvaluator::~SymbolicEvaluator() = default;

Status SymbolicEvaluator::operator()(const std::vector<double>& parameters, const std::vector<double>& inputs,
                                     std::vector<double>& outputs) const {
  check_sizes(parameters, inputs);
  if (!all_finite(parameters, inputs)) return Status::non_finite;
  if (!kernel_->newton) return tapes_->kernel(joined(parameters, inputs), outputs);
  std::vector<double> guess;
  const Status s = (*tapes_->guess)(joined(parameters, inputs), guess);
  if (s != Status::ok) return s;
  if (!kernel_->newton->guess_is_exact) return from(parameters, inputs, guess, outputs);
  return tapes_->kernel(joined(parameters, inputs, guess), outputs);
}

Status SymbolicEvaluator::from(const std::vector<double>& parameters, const std::vector<double>& inputs,
                               const std::vector<double>& warm_start, std::vector<double>& outputs) const {
  check_sizes(parameters, inputs);
  if (!all_finite(parameters, inputs) || !all_finite(warm_start, {})) return Status::non_finite;
  // a closed form is exact and needs no start: the emitted kernel does not read it either
  if (kernel_->newton->guess_is_exact) return (*this)(parameters, inputs, outputs);
  const NewtonIteration& newton = *kernel_->newton;
  if (!tapes_->step) throw std::logic_error("a Newton kernel without its step");
  std::vector<double> u = warm_start, delta(u.size());
  const Status solved = newton_iterate(u.data(), delta.data(), u.size(), newton.max_iterations, newton.tolerance,
                                       [&]() {
                                         std::vector<double> step;
                                         const Status s = (*tapes_->step)(joined(parameters, inputs, u), step);
                                         if (s != Status::ok) return s;
                                         std::copy(step.begin(), step.end(), delta.begin());
                                         return Status::ok;
                                       });
  if (solved != Status::ok) return solved;
  return tapes_->kernel(joined(parameters, inputs, u), outputs);
}

void SymbolicEvaluator::check_sizes(const std::vector<double>& parameters, const std::vector<double>& inputs) const {
  if (parameters.size() != model_->parameters.size() || inputs.size() != kernel_->inputs.size())
    throw std::invalid_argument("evaluate_symbolic: wrong number of parameters or inputs");
}

Status evaluate_symbolic_from(const Model& model, const Kernel& kernel, const std::vector<double>& parameters,
                              const std::vector<double>& inputs, const std::vector<double>& warm_start,
                              std::vector<double>& outputs) {
  return SymbolicEvaluator(model, kernel).from(parameters, inputs, warm_start, outputs);
}

Status evaluate_symbolic(const Model& model, const Kernel& kernel, const std::vector<double>& parameters,
                         const std::vector<double>& inputs, std::vector<double>& outputs) {
  return SymbolicEvaluator(model, kernel)(parameters, inputs, outputs);
}

}  // namespace mechgen

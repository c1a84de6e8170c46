#include "evaluate.hpp"

#include "linear_algebra.hpp"

#include <cmath>
#include <stdexcept>

namespace mechgen {

using GiNaC::ex;
using GiNaC::ex_to;
using GiNaC::numeric;

namespace {

/// The value of e at `values` as a real double, or the status that a kernel would report.
Status number(const ex& e, const GiNaC::exmap& values, double& result) {
  ex v;
  try {
    v = GiNaC::evalf(e.subs(values));
  } catch (const GiNaC::pole_error&) {
    return Status::singular;
  } catch (const std::domain_error&) {
    return Status::singular;
  }
  if (!GiNaC::is_a<numeric>(v)) throw std::runtime_error("a kernel expression kept a free symbol");
  const numeric n = ex_to<numeric>(v);
  if (!n.is_real()) return Status::outside_workspace;  // the root of a negative number
  result = n.to_double();
  return std::isfinite(result) ? Status::ok : Status::non_finite;
}

GiNaC::exmap base_values(const Model& model, const Kernel& kernel, const std::vector<double>& parameters,
                         const std::vector<double>& inputs) {
  if (parameters.size() != model.parameters.size() || inputs.size() != kernel.inputs.size())
    throw std::invalid_argument("evaluate_symbolic: wrong number of parameters or inputs");
  GiNaC::exmap values;
  for (size_t i = 0; i < parameters.size(); ++i) values[model.parameters[i].symbol] = parameters[i];
  for (size_t i = 0; i < inputs.size(); ++i) values[kernel.inputs[i].value] = inputs[i];
  return values;
}

/// Bindings in order, then outputs.
Status straight_line(const Kernel& kernel, GiNaC::exmap& values, std::vector<double>& outputs) {
  for (const Binding& b : kernel.bindings) {
    if (b.system) {  // A x = b in double, as the kernel does
      const size_t n = b.system->b.size();
      std::vector<double> a(n * n), rhs(n);
      for (size_t i = 0; i < n; ++i) {
        for (size_t j = 0; j < n; ++j) {
          const Status s = number(b.system->A(static_cast<unsigned>(i), static_cast<unsigned>(j)), values, a[i * n + j]);
          if (s != Status::ok) return s;
        }
        const Status s = number(b.system->b[i], values, rhs[i]);
        if (s != Status::ok) return s;
      }
      if (!solve_numeric(a, rhs)) return Status::singular;
      for (size_t i = 0; i < n; ++i) values[b.system->x[i]] = rhs[i];
      continue;
    }
    double v = 0;
    const Status s = number(b.value, values, v);
    if (s != Status::ok) return s;
    values[b.target] = v;
  }
  std::vector<double> result;
  for (const Variable& out : kernel.outputs) {
    double v = 0;
    const Status s = number(out.value, values, v);
    if (s != Status::ok) return s;
    result.push_back(v);
  }
  outputs = result;
  return Status::ok;
}

}  // namespace

Status evaluate_symbolic_from(const Model& model, const Kernel& kernel, const std::vector<double>& parameters,
                              const std::vector<double>& inputs, const std::vector<double>& warm_start,
                              std::vector<double>& outputs) {
  GiNaC::exmap values = base_values(model, kernel, parameters, inputs);
  const NewtonIteration& newton = *kernel.newton;
  std::vector<double> u = warm_start;
  bool converged = false;
  for (int iteration = 0; iteration < newton.max_iterations && !converged; ++iteration) {
    GiNaC::exmap at = values;
    for (size_t i = 0; i < u.size(); ++i) at[newton.unknowns[i]] = u[i];
    std::vector<double> delta;
    const Status s = straight_line(kernel.step.front(), at, delta);
    if (s != Status::ok) return s;
    double largest = 0;
    for (size_t i = 0; i < u.size(); ++i) {
      u[i] -= delta[i];
      largest = std::max(largest, std::fabs(delta[i]));
    }
    converged = largest <= newton.tolerance;
  }
  if (!converged) return Status::not_converged;
  for (size_t i = 0; i < u.size(); ++i) values[newton.unknowns[i]] = u[i];
  return straight_line(kernel, values, outputs);
}

Status evaluate_symbolic(const Model& model, const Kernel& kernel, const std::vector<double>& parameters,
                         const std::vector<double>& inputs, std::vector<double>& outputs) {
  if (!kernel.newton) {
    GiNaC::exmap values = base_values(model, kernel, parameters, inputs);
    return straight_line(kernel, values, outputs);
  }
  GiNaC::exmap values = base_values(model, kernel, parameters, inputs);
  std::vector<double> guess;
  for (const ex& g : kernel.newton->initial_guess) {
    double v = 0;
    const Status s = number(g, values, v);
    if (s != Status::ok) return s;
    guess.push_back(v);
  }
  return evaluate_symbolic_from(model, kernel, parameters, inputs, guess, outputs);
}

}  // namespace mechgen

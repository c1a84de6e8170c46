// The optimiser's façade (optimiser.hpp): lowering, then the sharing passes, per program of a
// kernel; and the operation counts of the expressions before optimisation.
#include "compile/optimiser.hpp"

#include "compile/lowering.hpp"
#include "derive/linear_algebra.hpp"
#include "compile/sharing.hpp"

#include <mechgen/linear_solve.hpp>

#include <cstdlib>

namespace mechgen {

using GiNaC::ex;
using GiNaC::ex_to;
using GiNaC::is_a;
using GiNaC::numeric;

Program optimise(const Kernel& kernel, const std::vector<Leaf>& leaves) {
  Dag dag = lower(kernel, leaves);
  share_pairs(dag, Node::Op::add);
  share_pairs(dag, Node::Op::mul);
  share_reciprocals(dag);
  return dag.release();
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

#include "compile/compile.hpp"

#include "load/loader.hpp"

#include <stdexcept>

namespace mechgen {

using GiNaC::ex;

namespace {

/// Parameters replaced by their default values, for --bake.
Kernel baked(const Kernel& k, const Model& model) {
  GiNaC::exmap values;
  for (const Parameter& p : model.parameters) values[p.symbol] = p.value;
  Kernel r = k;
  for (Binding& b : r.bindings) {
    b.value = b.value.subs(values);
    if (b.system) {  // shared with the unbaked kernel: substitute into a copy
      auto system = std::make_shared<LinearSystem>(*b.system);
      for (unsigned i = 0; i < system->A.rows(); ++i) {
        for (unsigned j = 0; j < system->A.cols(); ++j) system->A(i, j) = system->A(i, j).subs(values);
        system->b[i] = system->b[i].subs(values);
      }
      b.system = system;
    }
  }
  for (Variable& v : r.outputs) v.value = v.value.subs(values);
  for (Conditioning& c : r.conditions) c.value = c.value.subs(values), c.scale = c.scale.subs(values);
  if (r.newton) {
    for (ex& g : r.newton->initial_guess) g = g.subs(values);
    for (Binding& b : r.newton->guess_bindings) b.value = b.value.subs(values);
  }
  for (Kernel& s : r.step) s = baked(s, model);
  return r;
}

}  // namespace

CompiledModel compile(const Derivation& derivation, const CompileOptions& options) {
  if (!derivation.planned) throw std::logic_error("compile() needs a planned derivation: plan(derive(model))");
  return located(*derivation.model, "compile", [&] {
    CompiledModel result;
    result.model = derivation.model;
    result.baked = options.bake_parameters;
    for (const Kernel& symbolic : derivation.kernels) {
      CompiledModelKernel k;
      k.kernel = options.bake_parameters ? baked(symbolic, *derivation.model) : symbolic;
      k.programs = compile_kernel(*derivation.model, k.kernel, !options.bake_parameters);
      k.report = {k.kernel.name, static_cast<int>(k.kernel.inputs.size()),
                  static_cast<int>(k.kernel.outputs.size()), count_unoptimised_call(k.kernel),
                  k.programs.count()};
      result.kernels.push_back(std::move(k));
    }
    return result;
  });
}

}  // namespace mechgen

#include "plan/plan.hpp"

#include "evaluate/sampling.hpp"
#include "load/loader.hpp"
#include "plan/sparse_elimination.hpp"

#include <cmath>
#include <random>

namespace mechgen {

namespace {

/// A at `states` consistent states drawn with a fixed seed and the default parameters, for
/// every linear system of every kernel (LinearSystem::probes), so that the generated code is
/// the same in every run. Leaves them empty when no state assembles (the pivots are then
/// chosen by structure alone, and checked at run time all the same).
void probe_linear_systems(Derivation& d, int states) {
  const std::vector<double> parameters = default_parameters(*d.model);
  std::mt19937_64 rng(1);
  GiNaC::exmap base;
  for (size_t i = 0; i < parameters.size(); ++i) base[d.model->parameters[i].symbol] = parameters[i];
  const std::vector<GiNaC::symbol> q = all_coordinates(d);
  std::vector<GiNaC::exmap> at;
  for (const State& s : sample_states(d, parameters, rng, states)) {
    GiNaC::exmap values = base;
    for (size_t i = 0; i < q.size(); ++i) values[q[i]] = s.q[i];
    at.push_back(values);
  }
  auto probe = [&](Kernel& k) {
    for (Binding& b : k.bindings) {
      if (!b.system) continue;
      LinearSystem& system = *b.system;
      system.probes.clear();
      for (const GiNaC::exmap& values : at) {
        std::vector<double> a;
        for (unsigned i = 0; i < system.A.rows(); ++i)
          for (unsigned j = 0; j < system.A.cols(); ++j) {
            const GiNaC::ex v = GiNaC::evalf(system.A(i, j).subs(values));
            a.push_back(GiNaC::is_a<GiNaC::numeric>(v) ? GiNaC::ex_to<GiNaC::numeric>(v).to_double() : NAN);
          }
        system.probes.push_back(a);
      }
    }
  };
  for (Kernel& k : d.kernels) {
    probe(k);
    for (Kernel& step : k.step) probe(step);
  }
}

/// Every linear system a copy of its own, so that planning changes nothing the caller holds.
void own_systems(Kernel& k) {
  for (Binding& b : k.bindings)
    if (b.system) b.system = std::make_shared<LinearSystem>(*b.system);
  for (Kernel& step : k.step) own_systems(step);
}

void choose_pivots(Kernel& k) {
  for (Binding& b : k.bindings)
    if (b.system) b.system->pivot_order = plan_pivots(b.system->A, b.system->probes);
  for (Kernel& step : k.step) choose_pivots(step);
}

}  // namespace

Derivation plan(Derivation derivation, int probe_states) {
  return located(*derivation.model, "plan", [&] {
    for (Kernel& k : derivation.kernels) own_systems(k);
    probe_linear_systems(derivation, probe_states);
    for (Kernel& k : derivation.kernels) choose_pivots(k);
    derivation.planned = true;
    return std::move(derivation);
  });
}

}  // namespace mechgen

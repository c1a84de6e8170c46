// The parameter-sensitivity kernels (the model's `sensitivities`): a kernel's outputs and their
// exact derivatives with respect to some parameters, by forward-mode differentiation along the
// kernel's bindings (docs/architecture.md, "Sensitivities").
#include "derive/sensitivity.hpp"

#include "derive/linear_algebra.hpp"
#include "load/loader.hpp"

#include <map>
#include <set>

namespace mechgen {

using GiNaC::ex;
using GiNaC::symbol;

namespace {

/// The derivatives, with respect to one parameter, of the symbols bound so far: only the
/// nonzero ones are held (a symbol absent has derivative zero: an input, or a quantity the
/// parameter does not reach).
class TangentMap {
 public:
  explicit TangentMap(symbol parameter) : parameter_(std::move(parameter)) {}

  /// d e/d p along every earlier binding: ∂e/∂p + Σ_s ∂e/∂s · ds/dp (the chain rule).
  ex total(const ex& e) const {
    ex result = e.diff(parameter_);
    for (const auto& [s, tangent] : tangents_)
      if (e.has(s)) result += e.diff(GiNaC::ex_to<symbol>(s)) * tangent;
    return result;
  }
  void set(const symbol& s, const ex& tangent) {
    if (!tangent.is_zero()) tangents_[s] = tangent;
  }
  const symbol& parameter() const { return parameter_; }

 private:
  symbol parameter_;
  std::map<ex, ex, GiNaC::ex_is_less> tangents_;
};

/// "o/p" from the units of an output and a parameter ("" when neither has one).
std::string quotient_unit(const std::string& output, const std::string& parameter) {
  if (output.empty() && parameter.empty()) return "";
  return (output.empty() ? "1" : output) + "/" + (parameter.empty() ? "1" : parameter);
}

class SensitivityBuilder {
 public:
  SensitivityBuilder(const Derivation& d, const Kernel& base, const Sensitivity& entry)
      : d_(d), base_(base), entry_(entry) {
    for (size_t index : entry.parameters) {
      parameters_.push_back(&d.model->parameters[index]);
      tangents_.emplace_back(d.model->parameters[index].symbol);
    }
  }

  Kernel build() {
    Kernel k = base_;
    k.name = base_.name + "_sensitivity";
    k.bindings.clear();
    k.sensitivity_parameters.clear();
    std::string names;
    for (const Parameter* p : parameters_) {
      k.sensitivity_parameters.push_back(p->name);
      names += (names.empty() ? "" : ", ") + p->name;
    }
    k.summary = base_.summary + " With the exact derivatives of every output with respect to " + names + ".";
    bool has_system = false;
    for (const Binding& b : base_.bindings) has_system = has_system || b.system;
    k.equation = base_.equation + "; then d/dp of every binding by the chain rule" +
                 (base_.newton ? ", from Γ_dep dq_dep/dp = −∂Γ/∂p at the solution (implicit function theorem)" : "") +
                 (has_system ? ", A dx/dp = db/dp − (dA/dp) x for every linear system A x = b" : "");
    for (Kernel& step : k.step) step.name = k.name + "_step";
    if (base_.newton) differentiate_solution(k);
    for (const Binding& b : base_.bindings) {
      k.bindings.push_back(b);
      if (b.system) differentiate_system(k, b);
      else differentiate_binding(k, b);
    }
    for (const Variable& o : base_.outputs)
      for (size_t j = 0; j < parameters_.size(); ++j)
        k.outputs.push_back({"d" + o.name + "_d" + parameters_[j]->name, tangents_[j].total(o.value),
                             quotient_unit(o.unit, parameters_[j]->unit)});
    check_names(k);
    return k;
  }

 private:
  symbol tangent_symbol(const std::string& of, size_t j) {
    return symbol("sens_" + of + "_" + parameters_[j]->name);
  }

  /// The unknowns of the direct kinematics solve Γ(q_ind, q_dep, p) = 0; differentiating it,
  /// Γ_dep dq_dep/dp = −∂Γ/∂p at the converged solution (the implicit function theorem).
  void differentiate_solution(Kernel& k) {
    for (size_t j = 0; j < parameters_.size(); ++j) {
      std::vector<ex> rhs;
      bool zero = true;
      for (const ex& gamma : d_.closure) {
        rhs.push_back(-gamma.diff(tangents_[j].parameter()));
        zero = zero && rhs.back().is_zero();
      }
      if (zero) continue;  // Γ does not hold p: neither does the solution
      const std::vector<ex> dq = solve_small(k, d_.gamma_dep, rhs, "sens_dep_" + parameters_[j]->name);
      for (size_t i = 0; i < d_.q_dep.size(); ++i) bind(k, d_.q_dep[i], dq[i], j);
    }
  }

  void bind(Kernel& k, const symbol& target, const ex& tangent, size_t j) {
    if (tangent.is_zero()) return;
    const symbol s = tangent_symbol(target.get_name(), j);
    k.bindings.push_back({s, tangent, nullptr});
    tangents_[j].set(target, s);
  }

  void differentiate_binding(Kernel& k, const Binding& b) {
    for (size_t j = 0; j < parameters_.size(); ++j) bind(k, b.target, tangents_[j].total(b.value), j);
  }

  /// A x = b differentiated: A dx/dp = db/dp − (dA/dp) x, a second system with the same A
  /// (solved like the first: by cofactors up to 3×3, by the planned elimination above).
  void differentiate_system(Kernel& k, const Binding& b) {
    const LinearSystem& system = *b.system;
    const unsigned n = system.A.rows();
    for (size_t j = 0; j < parameters_.size(); ++j) {
      std::vector<ex> rhs;
      bool zero = true;
      for (unsigned r = 0; r < n; ++r) {
        ex value = tangents_[j].total(system.b[r]);
        for (unsigned c = 0; c < n; ++c) value -= tangents_[j].total(system.A(r, c)) * system.x[c];
        rhs.push_back(value);
        zero = zero && value.is_zero();
      }
      if (zero) continue;
      const std::vector<ex> dx = solve_small(k, system.A, rhs, "sens_" + b.target.get_name() + "_" + parameters_[j]->name);
      for (unsigned i = 0; i < n; ++i) bind(k, system.x[i], dx[i], j);
    }
  }

  /// Every interface name once, and no derivative named like a parameter or a coordinate (or
  /// its rate or acceleration): a model that finds outputs by name must find the right one.
  void check_names(const Kernel& k) const {
    std::set<std::string> taken;
    for (const Parameter& p : d_.model->parameters) taken.insert(p.name);
    for (const auto* list : {&d_.model->actuated, &d_.model->dependent})
      for (const Coordinate& c : *list)
        for (const char* suffix : {"", "_d", "_dd"}) taken.insert(c.name + suffix);
    for (const Variable& v : k.inputs) taken.insert(v.name);
    for (size_t i = 0; i < base_.outputs.size(); ++i) taken.insert(k.outputs[i].name);
    for (size_t i = base_.outputs.size(); i < k.outputs.size(); ++i) {
      const std::string& name = k.outputs[i].name;
      if (!taken.insert(name).second)
        throw ModelError(entry_.where,
                         "the derivative " + name + " of " + k.name +
                             " has the name of a parameter, a coordinate or another output",
                         entry_.text);
    }
  }

  const Derivation& d_;
  const Kernel& base_;
  const Sensitivity& entry_;
  std::vector<const Parameter*> parameters_;
  std::vector<TangentMap> tangents_;
};

}  // namespace

void add_sensitivity_kernels(Derivation& d) {
  std::vector<Kernel> added;
  for (const Sensitivity& entry : d.model->sensitivities) {
    const Kernel* base = nullptr;
    for (const Kernel& k : d.kernels)
      if (k.id == entry.kernel && k.sensitivity_parameters.empty()) base = &k;
    if (!base)
      throw ModelError(entry.where,
                       "sensitivities names a kernel this model does not have (see `mechgen check` for why)",
                       entry.text);
    added.push_back(SensitivityBuilder(d, *base, entry).build());
  }
  for (Kernel& k : added) d.kernels.push_back(std::move(k));
}

}  // namespace mechgen

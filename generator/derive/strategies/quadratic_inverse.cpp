// The inverse kinematics of mechanisms whose every closure equation holds exactly one
// actuated coordinate, at most quadratically (prismatic actuators on rods: Γ_i = a q² + b q + c).
#include "derive/strategies/strategies.hpp"

namespace mechgen {

namespace {

InverseKinematicsResult not_applicable(std::string why) { return {{}, std::move(why), {}}; }

}  // namespace

InverseKinematicsResult try_quadratic_inverse(const Derivation& d) {
  const Model& model = *d.model;
  const ActuatedPairing pairing = pair_equations_with_actuated(d);
  if (!pairing.why_not.empty()) return not_applicable(pairing.why_not);
  InverseKinematicsResult result;
  result.actuated.assign(d.q_ind.size(), GiNaC::ex(0));
  result.equation = "each Γ_i quadratic in one actuated coordinate, the model's branch";
  for (size_t i = 0; i < d.closure.size(); ++i) {
    const GiNaC::ex& gamma = d.closure[i];
    const std::string equation = "closure equation " + std::to_string(i + 1);
    const size_t which = pairing.coordinate_of_equation[i];
    const GiNaC::symbol& q = d.q_ind[which];
    if (!GiNaC::expand(gamma.diff(q, 3)).is_zero()) return not_applicable(equation + " is not quadratic in " + q.get_name());
    // Γ = a q² + b q + c, with a, b, c taken by differentiation so that their factored
    // structure survives (no expansion).
    const GiNaC::ex a = GiNaC::normal(gamma.diff(q, 2) / 2);
    const GiNaC::ex b = gamma.diff(q).subs(q == 0);
    const GiNaC::ex c = gamma.subs(q == 0);
    if (a.is_zero()) {
      result.actuated[which] = -c / b;
    } else {
      const auto branch = model.inverse_kinematics_branch.find(q.get_name());
      if (branch == model.inverse_kinematics_branch.end())
        return not_applicable(equation + " is quadratic in " + q.get_name() + ": name its branch under inverse_kinematics");
      const GiNaC::ex half_b = b / (2 * a);
      result.actuated[which] = -half_b + branch->second * GiNaC::sqrt(GiNaC::pow(half_b, 2) - c / a);
    }
  }
  return result;
}

}  // namespace mechgen

// The inverse kinematics of mechanisms whose every closure equation holds exactly one
// actuated coordinate, at most quadratically (prismatic actuators on rods: Γ_i = a q² + b q + c).
#include "derive/strategies/strategies.hpp"

namespace mechgen {

namespace {

InverseKinematicsResult not_applicable(std::string why) { return {{}, std::move(why), {}}; }

}  // namespace

InverseKinematicsResult try_quadratic_inverse(const Derivation& d) {
  const Model& model = *d.model;
  const size_t n = d.q_ind.size();
  if (d.closure.size() != n) return not_applicable("as many closure equations as actuated coordinates are needed");
  InverseKinematicsResult result;
  result.actuated.assign(n, GiNaC::ex(0));
  result.equation = "each Γ_i quadratic in one actuated coordinate, the model's branch";
  std::vector<bool> solved(n, false);
  for (size_t i = 0; i < d.closure.size(); ++i) {
    const GiNaC::ex& gamma = d.closure[i];
    const std::string equation = "closure equation " + std::to_string(i + 1);
    int which = -1;
    for (size_t j = 0; j < n; ++j) {
      if (!gamma.has(d.q_ind[j])) continue;
      if (which >= 0) return not_applicable(equation + " couples several actuated coordinates");
      which = static_cast<int>(j);
    }
    if (which < 0 || solved[which])
      return not_applicable("the closure equations do not pair off with the actuated coordinates");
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
    solved[which] = true;
  }
  return result;
}

}  // namespace mechgen

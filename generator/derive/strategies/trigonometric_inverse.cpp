// The inverse kinematics of mechanisms whose every closure equation holds exactly one
// actuated angle θ, through cos θ and sin θ only, in the form A cos θ + B sin θ + C = 0
// (revolute actuators on rods of fixed length: the elbow's circle meets a sphere).
//
// Detection is symbolic: cos θ and sin θ are replaced by symbols c and s; what remains must
// be free of θ and a polynomial of degree at most 2 in (c, s) whose quadratic part is
// k (c² + s²) (k free of θ), which is k on the unit circle. Then, with
// A = ∂Γ/∂c, B = ∂Γ/∂s at c = s = 0 and C = Γ(0, 0) + k (taken by differentiation, so that
// their factored structure survives), A cos θ + B sin θ = √(A² + B²) cos(θ − atan2(B, A)),
// and the two roots are θ = atan2(B, A) ± acos(−C / √(A² + B²)). Where A² + B² < C² the
// argument of acos leaves [−1, 1]: the kernel's domain check returns outside_workspace.
#include "derive/strategies/strategies.hpp"

namespace mechgen {

namespace {

using GiNaC::ex;
using GiNaC::symbol;

InverseKinematicsResult not_applicable(std::string why) { return {{}, std::move(why), {}}; }

bool vanishes(const ex& e) { return GiNaC::expand(e).is_zero(); }

/// The coefficients of Γ = A cos θ + B sin θ + C, or why Γ does not have that form.
struct TrigonometricForm {
  ex A, B, C;
  std::string why_not;
};

TrigonometricForm trigonometric_form(const ex& gamma, const symbol& theta) {
  const symbol c("c"), s("s");
  const ex g = gamma.subs(GiNaC::lst{GiNaC::cos(theta) == c, GiNaC::sin(theta) == s});
  const std::string name = theta.get_name();
  if (g.has(theta)) return {0, 0, 0, "holds " + name + " other than through cos " + name + " and sin " + name};
  // degree at most 2 in (c, s): every third partial derivative vanishes
  const ex gcc = g.diff(c, 2), gss = g.diff(s, 2), gcs = g.diff(c).diff(s);
  for (const ex& third : {gcc.diff(c), gcc.diff(s), gss.diff(c), gss.diff(s)})
    if (!vanishes(third)) return {0, 0, 0, "is of degree above 2 in cos " + name + ", sin " + name};
  // the quadratic part k (c² + s²), constant on the unit circle
  if (!vanishes(gcs) || !vanishes(gcc - gss))
    return {0, 0, 0, "has a quadratic part in cos " + name + ", sin " + name + " that is not k (cos² + sin²)"};
  const GiNaC::exmap at_zero = {{c, 0}, {s, 0}};
  TrigonometricForm form;
  form.A = g.diff(c).subs(at_zero);
  form.B = g.diff(s).subs(at_zero);
  form.C = g.subs(at_zero) + GiNaC::normal(gcc / 2);
  if (vanishes(form.A) && vanishes(form.B)) return {0, 0, 0, "does not depend on " + name + " on the unit circle"};
  return form;
}

}  // namespace

InverseKinematicsResult try_trigonometric_inverse(const Derivation& d) {
  const Model& model = *d.model;
  const ActuatedPairing pairing = pair_equations_with_actuated(d);
  if (!pairing.why_not.empty()) return not_applicable(pairing.why_not);
  InverseKinematicsResult result;
  result.actuated.assign(d.q_ind.size(), ex(0));
  result.equation = "each Γ_i = A cos θ + B sin θ + C in one actuated angle θ: θ = atan2(B, A) ± acos(−C/√(A² + B²)), "
                    "the model's branch";
  for (size_t i = 0; i < d.closure.size(); ++i) {
    const std::string equation = "closure equation " + std::to_string(i + 1);
    const size_t which = pairing.coordinate_of_equation[i];
    const symbol& theta = d.q_ind[which];
    const TrigonometricForm form = trigonometric_form(d.closure[i], theta);
    if (!form.why_not.empty()) return not_applicable(equation + " " + form.why_not);
    const auto branch = model.inverse_kinematics_branch.find(theta.get_name());
    if (branch == model.inverse_kinematics_branch.end())
      return not_applicable(equation + " is A cos " + theta.get_name() + " + B sin " + theta.get_name() +
                            " + C: name its branch under inverse_kinematics");
    const ex radius = GiNaC::sqrt(GiNaC::pow(form.A, 2) + GiNaC::pow(form.B, 2));
    result.actuated[which] = GiNaC::atan2(form.B, form.A) + branch->second * GiNaC::acos(-form.C / radius);
  }
  return result;
}

}  // namespace mechgen

// The direct kinematics in closed form when the closure equations share one constant Hessian
// in the dependent coordinates (spheres of equal radius, as the rods of a linear delta are; the
// Hessian may depend on parameters, e.g. a sheared frame such as a tilted bed's, not on the state):
// their differences Γ_i − Γ_1 are affine, so they give all but one coordinate as affine
// functions of the free one, and Γ_1 becomes a quadratic in it. This is the three-spheres
// intersection, found from the model's equations rather than coded for a mechanism; the model
// asks for it with forward_kinematics: closed_form: {free: <coordinate>, branch: ±}. The same
// solution can be written several ways (Form); the optimiser's operation count picks one.
#include "derive/strategies/strategies.hpp"

#include "compile/optimiser.hpp"
#include "derive/linear_algebra.hpp"
#include "load/loader.hpp"

namespace mechgen {

namespace {

using GiNaC::ex;
using GiNaC::matrix;
using GiNaC::symbol;

matrix hessian(const ex& e, const std::vector<symbol>& u) {
  const size_t m = u.size();
  matrix H(m, m);
  for (size_t i = 0; i < m; ++i)
    for (size_t j = 0; j < m; ++j) H(i, j) = GiNaC::expand(e.diff(u[i]).diff(u[j]));
  return H;
}

/// Whether e depends on a coordinate (actuated or dependent).
bool has_coordinate(const ex& e, const Derivation& d) {
  for (const symbol& u : d.q_dep)
    if (e.has(u)) return true;
  for (const symbol& q : d.q_ind)
    if (e.has(q)) return true;
  return false;
}

/// Throws unless every closure equation has the first one's Hessian, free of the coordinates.
void require_one_constant_hessian(const Derivation& d, const SourceLocation& where) {
  const size_t m = d.q_dep.size();
  const matrix H0 = hessian(d.closure[0], d.q_dep);
  for (size_t i = 0; i < m; ++i)
    for (size_t j = 0; j < m; ++j)
      if (has_coordinate(H0(i, j), d))
        throw ModelError(where, "closed_form needs closure equations quadratic in the dependent coordinates", "");
  for (size_t r = 1; r < d.closure.size(); ++r) {
    const matrix H = hessian(d.closure[r], d.q_dep);
    for (size_t i = 0; i < m; ++i)
      for (size_t j = 0; j < m; ++j)
        if (!(H(i, j) - H0(i, j)).is_zero())
          throw ModelError(where, "closed_form needs closure equations that differ by affine terms", "");
  }
}

/// Whether e is a number (√3 included): no symbol in it.
bool is_number(const ex& e) { return GiNaC::is_a<GiNaC::numeric>(GiNaC::evalf(e)); }

/// The closure in δ = u − u0 about the first equation's stationary point u0 (H0 u0 = −∇Γ_0 at
/// u = 0); u0 = 0 and δ = u when H0 is singular.
struct CentredClosure {
  std::vector<ex> origin;     ///< u0, per dependent coordinate
  std::vector<symbol> delta;  ///< δ, per dependent coordinate
  std::vector<ex> closure;    ///< Γ(u0 + δ)
};

CentredClosure centre_on_first_equation(const Derivation& d) {
  const size_t m = d.q_dep.size();
  CentredClosure centred;
  GiNaC::exmap zero;
  for (const symbol& u : d.q_dep) zero[u] = 0;
  const matrix H0 = hessian(d.closure[0], d.q_dep);
  matrix minus_gradient(m, 1), unknowns(m, 1);
  for (size_t j = 0; j < m; ++j) {
    minus_gradient(j, 0) = -GiNaC::expand(d.closure[0].diff(d.q_dep[j]).subs(zero));
    unknowns(j, 0) = symbol("fk_centre" + std::to_string(j + 1));
  }
  matrix origin(m, 1);
  try {
    origin = H0.solve(unknowns, minus_gradient);
  } catch (const std::runtime_error&) {  // singular H0: no centre, δ = u
  }
  GiNaC::exmap shift;
  for (size_t j = 0; j < m; ++j) {
    centred.origin.push_back(GiNaC::expand(origin(j, 0)));
    centred.delta.push_back(symbol("fk_delta_" + d.q_dep[j].get_name()));
    shift[d.q_dep[j]] = centred.origin.back() + centred.delta.back();
  }
  // not expanded: a sphere's (u0 − c_r + δ)² keeps its differences of centres
  for (const ex& e : d.closure) centred.closure.push_back(e.subs(shift));
  return centred;
}

/// The closure as it is: δ = u, u0 = 0.
CentredClosure uncentred(const Derivation& d) {
  return {std::vector<ex>(d.q_dep.size(), 0), d.q_dep, d.closure};
}

/// How one candidate closed form is written; try_affine_difference_direct keeps the cheapest.
struct Form {
  const CentredClosure& closure;  ///< about the first sphere's centre (u = u0 + δ), or in u itself
  bool expanded_constants;        ///< the differences' constants b_r expanded (sin² + cos² cancels), or as they come
  bool scaled_rows;               ///< every row of M divided by its common factor, when each has one
};

/// The operations of a candidate once optimised (compile/optimiser.hpp, the stage that will
/// compile it): the measure the candidates are ranked by. Deterministic, as the optimiser's
/// programs are.
int optimised_operations(const Derivation& d, const DirectKinematicsResult& r) {
  std::vector<Leaf> leaves;
  for (const Parameter& p : d.model->parameters) leaves.push_back({p.symbol, "p." + p.name, true, "", 0});
  for (size_t i = 0; i < d.q_ind.size(); ++i) leaves.push_back({d.q_ind[i], d.q_ind[i].get_name(), false, "in", static_cast<int>(i)});
  Kernel k;
  k.bindings = r.bindings;
  for (size_t j = 0; j < r.dependent.size(); ++j) k.outputs.push_back({d.q_dep[j].get_name(), r.dependent[j], ""});
  return optimise(k, leaves).count().total();
}

DirectKinematicsResult closed_form(const Derivation& d, size_t free, const Form& form) {
  const ForwardKinematicsSettings& s = d.model->forward_kinematics;
  const SourceLocation& where = s.closed_form_where;
  const size_t m = d.q_dep.size();
  const CentredClosure& centred = form.closure;
  const std::vector<symbol>& delta = centred.delta;
  // D_r = Γ_r − Γ_0 = Σ_j a_rj δ_j + b_r, affine in δ
  GiNaC::exmap zero;
  for (const symbol& u : delta) zero[u] = 0;
  matrix M(m - 1, m - 1);
  std::vector<ex> minus_b, minus_a_free;
  for (size_t r = 1; r < m; ++r) {
    const ex D = centred.closure[r] - centred.closure[0];
    for (size_t j = 0, col = 0; j < m; ++j) {
      const ex a = GiNaC::expand(D.diff(delta[j]));
      if (j == free) minus_a_free.push_back(-a);
      else M(r - 1, col++) = a;
    }
    minus_b.push_back(form.expanded_constants ? -GiNaC::expand(D.subs(zero)) : -D.subs(zero));
  }
  // When every row's entries are one expression times numbers (rails on a regular triangle:
  // 2(a_1 − a_r), all proportional to its side), each row is divided by its expression: M
  // becomes numeric, so its determinant is a number folded at generation time, and what remains
  // is one parameter divisor, not det M's square of it. (Multiplying the quadratic by that
  // divisor's square instead, to take the division off the root's path, measured faster but
  // lost float accuracy: kept out.)
  std::vector<ex> row_factor(m - 1, 0);
  bool every_row = form.scaled_rows;
  for (size_t r = 0; r + 1 < m && every_row; ++r) {
    ex& factor = row_factor[r];
    for (size_t j = 0; j + 1 < m && factor.is_zero(); ++j) factor = M(r, j);
    every_row = !factor.is_zero();
    for (size_t j = 0; j + 1 < m && every_row; ++j) every_row = is_number(GiNaC::normal(M(r, j) / factor));
  }
  for (size_t r = 0; r + 1 < m && every_row; ++r) {
    for (size_t j = 0; j + 1 < m; ++j) M(r, j) = GiNaC::normal(M(r, j) / row_factor[r]);
    minus_b[r] = minus_b[r] / row_factor[r];
    minus_a_free[r] = minus_a_free[r] / row_factor[r];
  }
  // the other coordinates along the free one: δ_rest = c + d t
  Kernel scratch;
  const std::vector<ex> c = solve_small(scratch, M, minus_b, "fk");
  const std::vector<ex> slope = solve_small(scratch, M, minus_a_free, "fk");
  DirectKinematicsResult result;
  result.bindings = scratch.bindings;
  std::vector<symbol> c_sym, d_sym;
  for (size_t j = 0; j + 1 < m; ++j) {
    c_sym.push_back(symbol("fk_c" + std::to_string(j + 1)));
    d_sym.push_back(symbol("fk_d" + std::to_string(j + 1)));
    result.bindings.push_back({c_sym.back(), c[j], nullptr});
    result.bindings.push_back({d_sym.back(), slope[j], nullptr});
  }
  // Γ_0 along δ_rest = c + d t: a quadratic in t
  const symbol t("fk_t");
  GiNaC::exmap along;
  for (size_t j = 0, k = 0; j < m; ++j) along[delta[j]] = j == free ? ex(t) : c_sym[k] + d_sym[k] * t, k += j != free;
  const ex G = centred.closure[0].subs(along);
  const ex a2 = GiNaC::expand(G.diff(t, 2) / 2);
  if (a2.has(t)) throw ModelError(where, "closed_form: the last equation is not quadratic", "");
  const ex b1 = G.diff(t).subs(t == 0), c0 = G.subs(t == 0);
  // a2 t² + b1 t + c0 = 0: t = −h ± √(h² − c0/a2), h = b1/(2 a2), `branch` the sign (− the
  // smaller root for either sign of a2). h is bound on its own, so that h² is a product of it
  // and a2 a divisor once (1/a2 shared), not β²/a2² again.
  const symbol half("fk_half"), root("fk_" + s.closed_form_free);
  result.bindings.push_back({half, b1 / (2 * a2), nullptr});
  result.bindings.push_back({root, -half + s.closed_form_branch * GiNaC::sqrt(GiNaC::pow(half, 2) - c0 / a2), nullptr});
  for (size_t j = 0, k = 0; j < m; ++j) {
    result.dependent.push_back(centred.origin[j] + (j == free ? ex(root) : c_sym[k] + d_sym[k] * root));
    k += j != free;
  }
  return result;
}

}  // namespace

std::optional<DirectKinematicsResult> try_affine_difference_direct(const Derivation& d) {
  const ForwardKinematicsSettings& s = d.model->forward_kinematics;
  if (s.closed_form_branch == 0) return std::nullopt;
  const SourceLocation& where = s.closed_form_where;
  const size_t m = d.q_dep.size();
  if (m < 2 || m > 4) throw ModelError(where, "closed_form needs 2 to 4 dependent coordinates", "");
  require_one_constant_hessian(d, where);
  size_t free = 0;
  while (d.q_dep[free].get_name() != s.closed_form_free) ++free;
  // The same solution written several ways; which is cheapest depends on the mechanism
  // (spheres about points fixed to the frame are best centred; centres that move with sines and
  // cosines of the actuated joints best expanded, where sin² + cos² cancels): the one the
  // optimiser makes the fewest operations of, the first on a tie.
  // Centred on the first equation's stationary point (the centre of the first sphere): u = u0 + δ,
  // so Γ_0 has no linear term in δ and the other equations' constants are differences of
  // centres. The same solution; the hand-written trilateration's w = z − q1 without coding it.
  const CentredClosure about_centre = centre_on_first_equation(d), as_is = uncentred(d);
  std::optional<DirectKinematicsResult> best;
  int best_cost = 0;
  for (const CentredClosure* closure : {&about_centre, &as_is})
    for (const bool expanded : {false, true})
      for (const bool scaled : {true, false}) {
        DirectKinematicsResult candidate = closed_form(d, free, Form{*closure, expanded, scaled});
        const int cost = optimised_operations(d, candidate);
        if (!best || cost < best_cost) best = std::move(candidate), best_cost = cost;
      }
  return best;
}

}  // namespace mechgen

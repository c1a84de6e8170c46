// The direct kinematics in closed form when the closure equations share one constant Hessian
// in the dependent coordinates (spheres of equal radius, as the rods of a linear delta are; the
// Hessian may depend on parameters, e.g. a sheared frame such as a tilted bed's, not on the state):
// their differences Γ_i − Γ_1 are affine, so they give all but one coordinate as affine
// functions of the free one, and Γ_1 becomes a quadratic in it. This is the three-spheres
// intersection, found from the model's equations rather than coded for a mechanism; the model
// asks for it with forward_kinematics: closed_form: {free: <coordinate>, branch: ±}.
#include "derive/strategies/strategies.hpp"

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
  // D_r = Γ_r − Γ_0 = Σ_j a_rj u_j + b_r, affine in u
  GiNaC::exmap zero;
  for (const symbol& u : d.q_dep) zero[u] = 0;
  matrix M(m - 1, m - 1);
  std::vector<ex> minus_b, minus_a_free;
  for (size_t r = 1; r < m; ++r) {
    const ex D = d.closure[r] - d.closure[0];
    for (size_t j = 0, col = 0; j < m; ++j) {
      const ex a = GiNaC::expand(D.diff(d.q_dep[j]));
      if (j == free) minus_a_free.push_back(-a);
      else M(r - 1, col++) = a;
    }
    minus_b.push_back(-GiNaC::expand(D.subs(zero)));
  }
  // the other coordinates along the free one: u_rest = c + d t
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
  // Γ_0 along u_rest = c + d t: a quadratic in t
  const symbol t("fk_t");
  GiNaC::exmap along;
  for (size_t j = 0, k = 0; j < m; ++j) along[d.q_dep[j]] = j == free ? ex(t) : c_sym[k] + d_sym[k] * t, k += j != free;
  const ex G = d.closure[0].subs(along);
  const ex a2 = GiNaC::expand(G.diff(t, 2) / 2);
  if (a2.has(t)) throw ModelError(where, "closed_form: the last equation is not quadratic", "");
  const ex b1 = G.diff(t).subs(t == 0), c0 = G.subs(t == 0);
  const ex half = b1 / (2 * a2);
  const symbol root("fk_" + s.closed_form_free);
  result.bindings.push_back({root, -half + s.closed_form_branch * GiNaC::sqrt(GiNaC::pow(half, 2) - c0 / a2), nullptr});
  for (size_t j = 0, k = 0; j < m; ++j) {
    result.dependent.push_back(j == free ? ex(root) : c_sym[k] + d_sym[k] * root);
    k += j != free;
  }
  return result;
}

}  // namespace mechgen

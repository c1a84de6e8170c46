#include "derive/derivation.hpp"

#include "derive/kernels.hpp"
#include "derive/linear_algebra.hpp"
#include "load/loader.hpp"
#include "derive/strategies/strategies.hpp"

#include <stdexcept>

namespace mechgen {

using GiNaC::ex;
using GiNaC::matrix;
using GiNaC::symbol;

std::vector<symbol> all_coordinates(const Derivation& d) {
  std::vector<symbol> all = d.q_ind;
  all.insert(all.end(), d.q_dep.begin(), d.q_dep.end());
  return all;
}

namespace {

std::vector<ex> point_vector(const Model& model, const std::string& name) {
  const Point* p = model.find_point(name);
  if (!p) throw std::runtime_error("unknown point " + name);
  return {p->x, p->y, p->z};
}

/// The closure rows of one constraint: |b − a|² − L² for a distance (the squared form, which
/// makes λ a force per unit length of the rod), the three components of b − a for a
/// coincidence, or the raw equation.
std::vector<ex> closure_equations(const Model& model, const Constraint& c) {
  if (c.kind == Constraint::Kind::equation) return {c.expression};
  const std::vector<ex> a = point_vector(model, c.point_a), b = point_vector(model, c.point_b);
  if (c.kind == Constraint::Kind::coincident) return {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  ex sum = 0;
  for (int k = 0; k < 3; ++k) sum += GiNaC::pow(b[k] - a[k], 2);
  return {sum - GiNaC::pow(c.length, 2)};
}

/// The time derivative of e along q̇ (and q̈ when given): Σ ∂e/∂q_j q̇_j.
ex time_derivative(const ex& e, const std::vector<symbol>& q, const std::vector<symbol>& q_d) {
  ex result = 0;
  for (size_t j = 0; j < q.size(); ++j) result += e.diff(q[j]) * q_d[j];
  return result;
}


/// The first inverse-kinematics strategy that applies, or why none does.
void derive_inverse_kinematics(Derivation& d) {
  std::string why_not;
  for (const InverseKinematicsStrategy strategy : inverse_kinematics_strategies()) {
    InverseKinematicsResult result = strategy(d);
    if (!result.actuated.empty()) {
      d.inverse_kinematics = std::move(result.actuated);
      d.inverse_kinematics_equation = std::move(result.equation);
      return;
    }
    // strategies that share a precondition give the same reason: say it once
    const bool said = ("; " + why_not + "; ").find("; " + result.why_not + "; ") != std::string::npos;
    if (!said) why_not += (why_not.empty() ? "" : "; ") + result.why_not;
  }
  d.inverse_kinematics_note = why_not;
}

/// T, U and E = d/dt ∂T/∂q̇ − ∂T/∂q + ∂U/∂q (= M q̈ + h + ∂U/∂q) from the model's bodies.
void derive_dynamics(Derivation& d) {
  const Model& model = *d.model;
  if (model.bodies.empty()) return;
  const std::vector<symbol> q = all_coordinates(d);
  std::vector<symbol> q_d = d.q_ind_d, q_dd = d.q_ind_dd;
  q_d.insert(q_d.end(), d.q_dep_d.begin(), d.q_dep_d.end());
  q_dd.insert(q_dd.end(), d.q_dep_dd.begin(), d.q_dep_dd.end());
  const std::vector<ex> gravity = model.gravity ? *model.gravity : std::vector<ex>{0, 0, 0};
  auto velocity = [&](const std::vector<ex>& p) {
    std::vector<ex> v;
    for (const ex& component : p) v.push_back(time_derivative(component, q, q_d));
    return v;
  };
  auto dot = [](const std::vector<ex>& a, const std::vector<ex>& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  };
  // T and U of one body
  auto energies = [&](const Body& body, ex& T, ex& U) {
    if (body.kind == Body::Kind::rigid) {
      const Frame& f = *model.find_frame(body.frame);
      std::vector<ex> G(3);
      for (unsigned i = 0; i < 3; ++i) {
        G[i] = f.origin[i];
        for (unsigned j = 0; j < 3; ++j) G[i] += f.rotation(i, j) * body.centre[j];
      }
      const std::vector<ex> vG = velocity(G);
      // body angular velocity from the skew matrix Rᵀ Ṙ
      GiNaC::matrix R_dot(3, 3);
      for (unsigned i = 0; i < 3; ++i)
        for (unsigned j = 0; j < 3; ++j) R_dot(i, j) = time_derivative(f.rotation(i, j), q, q_d);
      const GiNaC::matrix W = f.rotation.transpose().mul(R_dot);
      const std::vector<ex> w{W(2, 1), W(0, 2), W(1, 0)};
      ex rotational = 0;
      for (unsigned i = 0; i < 3; ++i)
        for (unsigned j = 0; j < 3; ++j) rotational += w[i] * body.inertia(i, j) * w[j];
      T = body.mass / 2 * dot(vG, vG) + rotational / 2;
      U = -body.mass * dot(gravity, G);
      return;
    }
    const std::vector<ex> a = point_vector(model, body.point_a);
    const std::vector<ex> va = velocity(a);
    if (body.kind == Body::Kind::point_mass) {
      T = body.mass / 2 * dot(va, va);
      U = -body.mass * dot(gravity, a);
      return;
    }
    const std::vector<ex> b = point_vector(model, body.point_b);
    const std::vector<ex> vb = velocity(b);
    if (body.kind == Body::Kind::lumped_link)  // lumped: half the mass at each end
      T = body.mass / 4 * (dot(va, va) + dot(vb, vb));
    else  // slender uniform rod: ∫ ½ |v_a + s (v_b − v_a)|² m ds over s ∈ [0, 1]
      T = body.mass / 6 * (dot(va, va) + dot(va, vb) + dot(vb, vb));
    U = -body.mass * dot(gravity, {(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2});
  };
  // E = d/dt ∂T/∂q̇ − ∂T/∂q + ∂U/∂q of the given energies
  auto lagrange = [&](const ex& T, const ex& U) {
    std::vector<ex> E;
    for (size_t j = 0; j < q.size(); ++j) {
      const ex momentum = T.diff(q_d[j]);
      ex rate = 0;  // d/dt ∂T/∂q̇_j along (q̇, q̈)
      for (size_t k = 0; k < q.size(); ++k)
        rate += momentum.diff(q[k]) * q_d[k] + momentum.diff(q_d[k]) * q_dd[k];
      E.push_back(rate - T.diff(q[j]) + U.diff(q[j]));
    }
    return E;
  };
  const std::vector<std::string> groups = model.groups();
  std::vector<ex> group_T(groups.size(), 0), group_U(groups.size(), 0);
  ex T = 0, U = 0;
  for (const Body& body : model.bodies) {
    ex t, u;
    energies(body, t, u);
    T += t;
    U += u;
    for (size_t g = 0; g < groups.size(); ++g)
      if (body.group == groups[g]) group_T[g] += t, group_U[g] += u;
  }
  d.kinetic_energy = T;
  d.potential_energy = U;
  d.generalized_forces = lagrange(T, U);
  for (size_t g = 0; g < groups.size(); ++g) d.group_forces.push_back(lagrange(group_T[g], group_U[g]));
  d.has_dynamics = true;
}

}  // namespace

namespace {

Derivation derive_unlocated(const Model& model) {
  Derivation d;
  d.model = &model;
  for (const Coordinate& c : model.actuated) {
    d.q_ind.push_back(c.symbol);
    d.q_ind_d.push_back(symbol(c.name + "_d"));
    d.q_ind_dd.push_back(symbol(c.name + "_dd"));
  }
  for (const Coordinate& c : model.dependent) {
    d.q_dep.push_back(c.symbol);
    d.q_dep_d.push_back(symbol(c.name + "_d"));
    d.q_dep_dd.push_back(symbol(c.name + "_dd"));
  }
  const std::vector<symbol> q = all_coordinates(d);
  std::vector<symbol> q_d = d.q_ind_d;
  q_d.insert(q_d.end(), d.q_dep_d.begin(), d.q_dep_d.end());

  const size_t n = d.q_ind.size(), m = d.q_dep.size();
  for (const Constraint& c : model.constraints) {
    d.constraint_row.push_back(d.closure.size());
    for (const ex& row : closure_equations(model, c)) d.closure.push_back(row);
  }
  d.gamma_ind = matrix(m, n);
  d.gamma_dep = matrix(m, m);
  for (size_t i = 0; i < m; ++i) {
    for (size_t j = 0; j < n; ++j) d.gamma_ind(i, j) = d.closure[i].diff(d.q_ind[j]);
    for (size_t j = 0; j < m; ++j) d.gamma_dep(i, j) = d.closure[i].diff(d.q_dep[j]);
    // γ_i = d/dt (Γ_q q̇) at q̈ = 0 = Σ_jk ∂²Γ_i/∂q_j∂q_k q̇_j q̇_k
    d.gamma2.push_back(time_derivative(time_derivative(d.closure[i], q, q_d), q, q_d));
  }
  // A closure Jacobian that is singular at the home pose makes every kernel meaningless.
  {
    GiNaC::exmap home;
    for (const Coordinate& c : model.actuated) home[c.symbol] = c.home;
    for (const Coordinate& c : model.dependent) home[c.symbol] = c.home;
    for (const Parameter& p : model.parameters) home[p.symbol] = p.value;
    const ex det = substituted(d.gamma_dep, home).determinant();
    if (GiNaC::evalf(det).is_zero())
      throw ModelError(model.dependent.front().where, "the closure Jacobian Γ_dep is singular at the home pose",
                       model.dependent.front().name);
  }
  derive_inverse_kinematics(d);
  derive_dynamics(d);

  build_kernels(d);
  return d;
}

}  // namespace

Derivation derive(const Model& model) {
  return located(model, "derive", [&] { return derive_unlocated(model); });
}

}  // namespace mechgen

// Benchmarks of the prismatic delta's forward dynamics and reduced mass matrix: the emitted kernels
// against the generic numeric path (bench/generic/numeric_mechanism.hpp: Γ_q, γ and the point
// Jacobians by differences, M = Σ m JᵀJ, the rate map by an LU of Γ_dep, the reduced system by
// Cholesky, λ by the partition) — what a user of a numeric library writes. The actuator forces
// of each state are the reference's inverse dynamics at it (the fixture's Q1..Q3).
#include "fixture.hpp"
#include "support/harness.hpp"
#include "support/names.hpp"
#include "support/registry.hpp"

#include <array>
#include <cstddef>

namespace bench::prismatic_delta {
namespace {

using Vec3 = ref::Vec3;
using Coords = Generic::Coordinates;
using Index3 = std::array<std::size_t, 3>;
const Generic::Unknowns platform{3, 4, 5};  // x y z

template <class A>
Vec3 gather(const A& in, const Index3& i) {
  return Vec3(in[i[0]], in[i[1]], in[i[2]]);
}
template <class A>
void scatter(A& out, const Index3& i, const Vec3& v) {
  out[i[0]] = v[0], out[i[1]] = v[1], out[i[2]] = v[2];
}

MECHGEN_BENCH_KERNEL(MassMatrix, pd, mass_matrix, states);
MECHGEN_BENCH_KERNEL(ForwardDynamics, pd, forward_dynamics, states);
MECHGEN_BENCH_KERNEL(ForwardDynamicsJoint, pd, forward_dynamics_joint, states);

using R = Registry<Fixture>;

/// q̈ and λ to a q1_dd..q3_dd lambda1..3 output.
#define PUT_ACCELERATIONS(names, out, qdd, lambda)                   \
  (scatter(out, IDX3(names, "q1_dd", "q2_dd", "q3_dd"), qdd),         \
   scatter(out, IDX3(names, "lambda1", "lambda2", "lambda3"), lambda))

void register_forward_dynamics() {
  R::add_emitted<MassMatrix>();
  static_assert(IDX(pd::mass_matrix_output_names, "M_1_2") == 1 && IDX(pd::mass_matrix_output_names, "M_2_1") == 3,
                "mass_matrix: row-major");
  R::add_generic<MassMatrix>("FD Γ_q and J, M = Σ m JᵀJ, Ĝ by LU, Ĝᵀ M Ĝ", [](const Generic& g, const auto& in, auto& out) {
    constexpr auto& names = pd::mass_matrix_input_names;
    Coords q;
    q << gather(in, IDX3(names, "q1", "q2", "q3")), gather(in, IDX3(names, "x", "y", "z"));
    Eigen::Matrix3d M_r;
    if (!g.reduced_mass_matrix(q, g.closure_jacobian(q), M_r)) return false;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) out[static_cast<std::size_t>(3 * i + j)] = M_r(i, j);
    return true;
  });

  R::add_emitted<ForwardDynamics>();
  R::add_generic<ForwardDynamics>("FD Γ_q, γ, J; M, h, ∂U/∂q; Ĝ by LU, Cholesky of Ĝᵀ M Ĝ, λ by LU",
                                  [](const Generic& g, const auto& in, auto& out) {
    constexpr auto& names = pd::forward_dynamics_input_names;
    Coords q, qd;
    q << gather(in, IDX3(names, "q1", "q2", "q3")), gather(in, IDX3(names, "x", "y", "z"));
    qd << gather(in, IDX3(names, "q1_d", "q2_d", "q3_d")), gather(in, IDX3(names, "x_d", "y_d", "z_d"));
    Vec3 qdd, lambda;
    if (!g.forward_dynamics(q, qd, g.closure_jacobian(q), gather(in, IDX3(names, "Q1", "Q2", "Q3")), qdd, lambda))
      return false;
    PUT_ACCELERATIONS(pd::forward_dynamics_output_names, out, qdd, lambda);
    return true;
  });

  R::add_emitted<ForwardDynamicsJoint>();
  R::add_generic<ForwardDynamicsJoint>("Newton FK from the model's guess, rate solve, then as forward_dynamics",
                                       [](const Generic& g, const auto& in, auto& out) {
    constexpr auto& names = pd::forward_dynamics_joint_input_names;
    const Vec3 qa = gather(in, IDX3(names, "q1", "q2", "q3"));
    Coords q, qd;
    q << qa, g.model().platform_guess(qa);
    if (!g.solve(q, platform)) return false;
    const Generic::ClosureJacobian Gq = g.closure_jacobian(q);
    qd << gather(in, IDX3(names, "q1_d", "q2_d", "q3_d")), 0, 0, 0;
    Vec3 qdd, lambda;
    if (!g.complete_rates(Gq, platform, qd) ||
        !g.forward_dynamics(q, qd, Gq, gather(in, IDX3(names, "Q1", "Q2", "Q3")), qdd, lambda))
      return false;
    PUT_ACCELERATIONS(pd::forward_dynamics_joint_output_names, out, qdd, lambda);
    return true;
  });
}

const bool registered = [] {
  register_forward_dynamics();
  return true;
}();

}  // namespace
}  // namespace bench::prismatic_delta

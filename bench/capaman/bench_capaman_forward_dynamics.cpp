// Benchmarks of the CaPaMan's forward dynamics and reduced mass matrix: the emitted kernels (their
// 9×9 solves with Γ_dep by the planned elimination) against the generic numeric path
// (bench/generic/numeric_mechanism.hpp: Γ_q, γ and the point Jacobians by differences,
// M = Σ m JᵀJ, the rate map by an LU of Γ_dep, the reduced system by Cholesky, λ by the
// partition) — what a user of a numeric library writes. The actuator torques of each state are
// the reference's inverse dynamics at it (the fixture's Q1..Q3).
#include "fixture.hpp"
#include "support/harness.hpp"
#include "support/names.hpp"
#include "support/registry.hpp"

#include <array>
#include <cstddef>

namespace bench::capaman {
namespace {

using Vec3 = ref::Vec3;
using Vec9 = ref::Vec9;
using Coords = Generic::Coordinates;
using Index12 = std::array<std::size_t, 12>;
const Generic::Unknowns pose_unknowns{3, 4, 5, 6, 7, 8, 9, 10, 11};  // x y z yaw pitch roll s1 s2 s3

/// The positions of the 12 coordinates (or of their rates, by suffix) in a kernel's inputs.
#define IDX12(names, sfx)                                                                                    \
  (Index12{IDX(names, "alpha1" sfx), IDX(names, "alpha2" sfx), IDX(names, "alpha3" sfx), IDX(names, "x" sfx), \
           IDX(names, "y" sfx), IDX(names, "z" sfx), IDX(names, "yaw" sfx), IDX(names, "pitch" sfx),         \
           IDX(names, "roll" sfx), IDX(names, "s1" sfx), IDX(names, "s2" sfx), IDX(names, "s3" sfx)})
#define IDX_A(names, sfx) IDX3(names, "alpha1" sfx, "alpha2" sfx, "alpha3" sfx)

template <class A, std::size_t N>
Eigen::Matrix<double, static_cast<int>(N), 1> gather(const A& in, const std::array<std::size_t, N>& i) {
  Eigen::Matrix<double, static_cast<int>(N), 1> v;
  for (std::size_t j = 0; j < N; ++j) v[static_cast<int>(j)] = in[i[j]];
  return v;
}
template <class A, std::size_t N, class V>
void scatter(A& out, const std::array<std::size_t, N>& i, const V& v) {
  for (std::size_t j = 0; j < N; ++j) out[i[j]] = v[static_cast<int>(j)];
}

MECHGEN_BENCH_KERNEL(MassMatrix, cm, mass_matrix, states);
MECHGEN_BENCH_KERNEL(ForwardDynamics, cm, forward_dynamics, states);
MECHGEN_BENCH_KERNEL(ForwardDynamicsJoint, cm, forward_dynamics_joint, states);

using R = Registry<Fixture>;

/// α̈ and the nine λ to an alpha1_dd..alpha3_dd lambda1..9 output (positions at compile time).
#define PUT_ACCELERATIONS(names, out, alpha_dd, lambda)                                                    \
  (scatter(out, IDX_A(names, "_dd"), alpha_dd),                                                             \
   scatter(out,                                                                                             \
           std::array<std::size_t, 9>{IDX(names, "lambda1"), IDX(names, "lambda2"), IDX(names, "lambda3"),  \
                                      IDX(names, "lambda4"), IDX(names, "lambda5"), IDX(names, "lambda6"),  \
                                      IDX(names, "lambda7"), IDX(names, "lambda8"), IDX(names, "lambda9")}, \
           lambda))

void register_forward_dynamics() {
  R::add_emitted<MassMatrix>();
  static_assert(IDX(cm::mass_matrix_output_names, "M_1_2") == 1 && IDX(cm::mass_matrix_output_names, "M_2_1") == 3,
                "mass_matrix: row-major");
  R::add_generic<MassMatrix>("FD Γ_q and J, M = Σ m JᵀJ, Ĝ by LU, Ĝᵀ M Ĝ", [](const Generic& g, const auto& in, auto& out) {
    const Coords q = gather(in, IDX12(cm::mass_matrix_input_names, ""));
    Eigen::Matrix3d M_r;
    if (!g.reduced_mass_matrix(q, g.closure_jacobian(q), M_r)) return false;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) out[static_cast<std::size_t>(3 * i + j)] = M_r(i, j);
    return true;
  });

  R::add_emitted<ForwardDynamics>();
  R::add_generic<ForwardDynamics>("FD Γ_q, γ, J; M, h, ∂U/∂q; Ĝ by LU, Cholesky of Ĝᵀ M Ĝ, λ by LU",
                                  [](const Generic& g, const auto& in, auto& out) {
    constexpr auto& names = cm::forward_dynamics_input_names;
    const Coords q = gather(in, IDX12(names, "")), qd = gather(in, IDX12(names, "_d"));
    Vec3 alpha_dd;
    Vec9 lambda;
    if (!g.forward_dynamics(q, qd, g.closure_jacobian(q), gather(in, IDX3(names, "Q1", "Q2", "Q3")), alpha_dd, lambda))
      return false;
    PUT_ACCELERATIONS(cm::forward_dynamics_output_names, out, alpha_dd, lambda);
    return true;
  });

  R::add_emitted<ForwardDynamicsJoint>();
  R::add_generic<ForwardDynamicsJoint>("Newton FK from the model's guess, rate solve, then as forward_dynamics",
                                       [](const Generic& g, const auto& in, auto& out) {
    constexpr auto& names = cm::forward_dynamics_joint_input_names;
    const Vec3 alpha = gather(in, IDX_A(names, ""));
    Coords q, qd;
    q << alpha, g.model().pose_guess(alpha);
    if (!g.solve(q, pose_unknowns)) return false;
    const Generic::ClosureJacobian Gq = g.closure_jacobian(q);
    qd << gather(in, IDX_A(names, "_d")), Vec9::Zero();
    Vec3 alpha_dd;
    Vec9 lambda;
    if (!g.complete_rates(Gq, pose_unknowns, qd) ||
        !g.forward_dynamics(q, qd, Gq, gather(in, IDX3(names, "Q1", "Q2", "Q3")), alpha_dd, lambda))
      return false;
    PUT_ACCELERATIONS(cm::forward_dynamics_joint_output_names, out, alpha_dd, lambda);
    return true;
  });
}

const bool registered = [] {
  register_forward_dynamics();
  return true;
}();

}  // namespace
}  // namespace bench::capaman

// Benchmarks of the Cassino Parallel Manipulator (paper 002): every emitted kernel, double and
// float, side by side with the reference (tests/reference/capaman_reference.hpp: Newton with an
// analytic Jacobian for the pose, Newton–Euler of the platform plus virtual work of the legs), the
// hand-written closed form of eq. 1 (bench/handwritten/capaman_handwritten.hpp) and the generic
// numeric path (bench/generic), over the fixture's batch of consistent states.
//
// Every variant receives exactly the emitted kernel's inputs (unpacked through the kernel's
// `_input_names`) and computes everything else itself.
#include "fixture.hpp"
#include "support/harness.hpp"
#include "support/names.hpp"
#include "support/registry.hpp"

#include <array>
#include <cstddef>
#include <string>
#include <type_traits>
#include <vector>

namespace bench::capaman {
namespace {

using Vec3 = ref::Vec3;
using Vec9 = ref::Vec9;
using Coords = Generic::Coordinates;
using Index12 = std::array<std::size_t, 12>;
const Generic::Unknowns pose_unknowns{3, 4, 5, 6, 7, 8, 9, 10, 11};  // x y z yaw pitch roll s1 s2 s3

/// The positions of the 12 coordinates (or of their rates / accelerations, by suffix) in a kernel's
/// input or output array, at compile time.
#define IDX12(names, sfx)                                                                                    \
  (Index12{IDX(names, "alpha1" sfx), IDX(names, "alpha2" sfx), IDX(names, "alpha3" sfx), IDX(names, "x" sfx), \
           IDX(names, "y" sfx), IDX(names, "z" sfx), IDX(names, "yaw" sfx), IDX(names, "pitch" sfx),         \
           IDX(names, "roll" sfx), IDX(names, "s1" sfx), IDX(names, "s2" sfx), IDX(names, "s3" sfx)})
/// The 9 dependent ones only (outputs of the direct kinematics and its derivatives).
#define IDX9(names, sfx)                                                                                        \
  (std::array<std::size_t, 9>{IDX(names, "x" sfx), IDX(names, "y" sfx), IDX(names, "z" sfx),                  \
                              IDX(names, "yaw" sfx), IDX(names, "pitch" sfx), IDX(names, "roll" sfx),         \
                              IDX(names, "s1" sfx), IDX(names, "s2" sfx), IDX(names, "s3" sfx)})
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

/// Writes Q and the nine λ (Q1..Q3 lambda1..9) to an output.
#define PUT_Q_LAMBDA(names, out, Q, lambda)                                                                \
  (scatter(out, IDX3(names, "Q1", "Q2", "Q3"), Q),                                                          \
   scatter(out,                                                                                             \
           std::array<std::size_t, 9>{IDX(names, "lambda1"), IDX(names, "lambda2"), IDX(names, "lambda3"),  \
                                      IDX(names, "lambda4"), IDX(names, "lambda5"), IDX(names, "lambda6"),  \
                                      IDX(names, "lambda7"), IDX(names, "lambda8"), IDX(names, "lambda9")}, \
           lambda))

MECHGEN_BENCH_KERNEL(Closure, cm, closure, perturbed);  // off the manifold, so that Γ ≠ 0 means something
MECHGEN_BENCH_KERNEL(Jacobians, cm, jacobians, states);
MECHGEN_BENCH_KERNEL(ForwardKinematics, cm, forward_kinematics, states);
MECHGEN_BENCH_WARM_KERNEL(ForwardKinematicsWarm, cm, forward_kinematics, 9);
MECHGEN_BENCH_KERNEL(ForwardVelocity, cm, forward_velocity, states);
MECHGEN_BENCH_KERNEL(ForwardAcceleration, cm, forward_acceleration, states);
MECHGEN_BENCH_KERNEL(InverseDynamics, cm, inverse_dynamics, states);
MECHGEN_BENCH_KERNEL(InverseDynamicsJoint, cm, inverse_dynamics_joint, states);
MECHGEN_BENCH_WARM_KERNEL(InverseDynamicsJointWarm, cm, inverse_dynamics_joint, 9);
MECHGEN_BENCH_KERNEL(StaticForces, cm, static_forces, states);
MECHGEN_BENCH_KERNEL(Energy, cm, energy, states);
MECHGEN_BENCH_KERNEL(Power, cm, power, states);

using R = Registry<Fixture>;

// ---------------------------------------------------------------------------------------------
// Shared pieces
// ---------------------------------------------------------------------------------------------

/// The reference's state from the coordinates, rates and accelerations (the 12 of each, in the
/// generic order): ω = E ȧ, ω̇ = E ä + Ė ȧ for the angles a = (yaw, pitch, roll).
ref::State reference_state(const Coords& q, const Coords& qd, const Coords& qdd) {
  ref::State s;
  s.alpha = q.head<3>(), s.alpha_d = qd.head<3>(), s.alpha_dd = qdd.head<3>();
  s.pose.H = q.segment<3>(3), s.pose.angles = q.segment<3>(6), s.pose.s = q.segment<3>(9);
  s.rates.v = qd.segment<3>(3), s.rates.angles_d = qd.segment<3>(6), s.rates.s_d = qd.segment<3>(9);
  s.acc.a = qdd.segment<3>(3), s.acc.angles_dd = qdd.segment<3>(6), s.acc.s_dd = qdd.segment<3>(9);
  const ref::Mat3 E = ref::angular_velocity_map(s.pose.angles);
  s.rates.omega = E * s.rates.angles_d;
  s.acc.omega_d = E * s.acc.angles_dd + ref::angular_velocity_map_dot(s.pose.angles, s.rates.angles_d) * s.rates.angles_d;
  return s;
}

/// λ_k = F_k, the force of leg k on the platform in the base frame (Γ_k = platform − leg joint).
Vec9 reference_lambda(const ref::Torques& t) {
  Vec9 lambda;
  for (int k = 0; k < 3; ++k) lambda.segment<3>(3 * k) = ref::joint_force(k, t.F_y, t.F_z);
  return lambda;
}

/// Direct kinematics by Newton from `start` (9 pose values).
bool generic_pose(const Generic& g, const Vec3& alpha, const Vec9& start, Coords& q, int* iterations = nullptr) {
  q << alpha, start;
  return g.solve(q, pose_unknowns, iterations);
}

/// Full state from the joint motion: Newton from `start`, then the rate and acceleration solves.
bool generic_state(const Generic& g, const Vec3& alpha, const Vec3& alpha_d, const Vec3& alpha_dd, const Vec9& start,
                   Coords& q, Coords& qd, Coords& qdd, Generic::ClosureJacobian& Gq) {
  if (!generic_pose(g, alpha, start, q)) return false;
  Gq = g.closure_jacobian(q);
  qd << alpha_d, Vec9::Zero();
  qdd << alpha_dd, Vec9::Zero();
  return g.complete_rates(Gq, pose_unknowns, qd) && g.complete_accelerations(q, Gq, pose_unknowns, qd, qdd);
}

Vec9 to_vec9(const std::array<double, 9>& a) { return Eigen::Map<const Vec9>(a.data()); }

// ---------------------------------------------------------------------------------------------
// Registration, kernel by kernel
// ---------------------------------------------------------------------------------------------

void register_geometry() {
  R::add_emitted<Closure>();
  R::add_reference<Closure>("closure (H + R r_p u_k − H_k)", [](const ref::Params& p, const auto& in, auto& out) {
    const Coords q = gather(in, IDX12(cm::closure_input_names, ""));
    const Vec9 G = ref::closure(p, q.head<3>(), ref::pose_from_vector(q.tail<9>()));
    for (int j = 0; j < 9; ++j) out[static_cast<std::size_t>(j)] = G[j];
    return true;
  });
  R::add_generic<Closure>("Γ from the points", [](const Generic& g, const auto& in, auto& out) {
    const Vec9 G = g.closure(gather(in, IDX12(cm::closure_input_names, "")));
    for (int j = 0; j < 9; ++j) out[static_cast<std::size_t>(j)] = G[j];
    return true;
  });

  R::add_emitted<Jacobians>();
  static_assert(IDX(cm::jacobians_output_names, "Gamma_dep_1_2") == 1 &&
                    IDX(cm::jacobians_output_names, "Gamma_ind_1_1") == 81 &&
                    IDX(cm::jacobians_output_names, "Gamma_ind_2_1") == 84,
                "jacobians: Gamma_dep (9×9) then Gamma_ind (9×3), row-major");
  R::add_reference<Jacobians>("closure_jacobian_dep, closure_jacobian_ind (hand-derived)",
                              [](const ref::Params& p, const auto& in, auto& out) {
    const Coords q = gather(in, IDX12(cm::jacobians_input_names, ""));
    const ref::Mat9 Jd = ref::closure_jacobian_dep(p, ref::pose_from_vector(q.tail<9>()));
    const ref::Mat93 Ji = ref::closure_jacobian_ind(p, q.head<3>());
    for (int r = 0; r < 9; ++r) {
      for (int c = 0; c < 9; ++c) out[static_cast<std::size_t>(9 * r + c)] = Jd(r, c);
      for (int c = 0; c < 3; ++c) out[static_cast<std::size_t>(81 + 3 * r + c)] = Ji(r, c);
    }
    return true;
  });
  R::add_generic<Jacobians>("Γ_q by central differences", [](const Generic& g, const auto& in, auto& out) {
    const Generic::ClosureJacobian G = g.closure_jacobian(gather(in, IDX12(cm::jacobians_input_names, "")));
    for (int r = 0; r < 9; ++r) {
      for (int c = 0; c < 9; ++c) out[static_cast<std::size_t>(9 * r + c)] = G(r, 3 + c);
      for (int c = 0; c < 3; ++c) out[static_cast<std::size_t>(81 + 3 * r + c)] = G(r, c);
    }
    return true;
  });
}

void register_kinematics() {
  // Cold (the model's initial guess) and warm (the previous pose); eq. 1 needs neither.
  auto hand_fk = [](const auto& k, const auto& in, auto& out) {
    using T = typename std::decay_t<decltype(out)>::value_type;
    constexpr auto A = IDX_A(cm::forward_kinematics_input_names, "");
    constexpr auto P = IDX9(cm::forward_kinematics_output_names, "");
    const T alpha[3] = {in[A[0]], in[A[1]], in[A[2]]};
    T pose[9];
    if (!hw::forward_kinematics(k, alpha, pose)) return false;
    for (std::size_t j = 0; j < 9; ++j) out[P[j]] = pose[j];
    return true;
  };
  auto reference_fk = [](const ref::Params& p, const auto& in, const ref::Pose* start, auto& out) {
    ref::Pose pose;
    if (!ref::forward_kinematics(p, gather(in, IDX_A(cm::forward_kinematics_input_names, "")), pose, start))
      return false;
    scatter(out, IDX9(cm::forward_kinematics_output_names, ""), ref::pose_vector(pose));
    return true;
  };
  auto generic_fk = [](const Generic& g, const auto& in, const Vec9* start, auto& out) {
    const Vec3 alpha = gather(in, IDX_A(cm::forward_kinematics_input_names, ""));
    Coords q;
    if (!generic_pose(g, alpha, start ? *start : g.model().pose_guess(alpha), q)) return false;
    scatter(out, IDX9(cm::forward_kinematics_output_names, ""), Vec9(q.tail<9>()));
    return true;
  };
  R::add_emitted<ForwardKinematics>();
  R::add_handwritten<ForwardKinematics>("eq. 1 (corrected), closed form", hand_fk);
  R::add_reference<ForwardKinematics>("Newton + line search, analytic Jacobian, LU; from home",
                                      [reference_fk](const ref::Params& p, const auto& in, auto& out) {
                                        return reference_fk(p, in, nullptr, out);
                                      });
  R::add_generic<ForwardKinematics>("Newton, FD Jacobian, LU; from the model's guess",
                                    [generic_fk](const Generic& g, const auto& in, auto& out) {
                                      return generic_fk(g, in, nullptr, out);
                                    });
  R::add_emitted<ForwardKinematicsWarm>();
  R::add_handwritten<ForwardKinematicsWarm>("eq. 1 (needs no start)", [hand_fk](const auto& k, const auto& in, auto& out) {
    return hand_fk(k, in.in, out);
  });
  R::add_reference<ForwardKinematicsWarm>("Newton + line search from x − ẋ·1 ms",
                                          [reference_fk](const ref::Params& p, const auto& in, auto& out) {
                                            const ref::Pose start = ref::pose_from_vector(to_vec9(in.warm));
                                            return reference_fk(p, in.in, &start, out);
                                          });
  R::add_generic<ForwardKinematicsWarm>("Newton, FD Jacobian, LU; from x − ẋ·1 ms",
                                        [generic_fk](const Generic& g, const auto& in, auto& out) {
                                          const Vec9 start = to_vec9(in.warm);
                                          return generic_fk(g, in.in, &start, out);
                                        });

  R::add_emitted<ForwardVelocity>();
  R::add_reference<ForwardVelocity>("forward_velocity (9×9 LU, then E⁻¹ ω)", [](const ref::Params& p, const auto& in, auto& out) {
    constexpr auto& names = cm::forward_velocity_input_names;
    const Coords q = gather(in, IDX12(names, ""));
    ref::Rates r;
    if (!ref::forward_velocity(p, q.head<3>(), ref::pose_from_vector(q.tail<9>()), gather(in, IDX_A(names, "_d")), r))
      return false;
    Vec9 v;
    v << r.v, r.angles_d, r.s_d;
    scatter(out, IDX9(cm::forward_velocity_output_names, "_d"), v);
    return true;
  });
  R::add_generic<ForwardVelocity>("FD Γ_q, LU solve", [](const Generic& g, const auto& in, auto& out) {
    constexpr auto& names = cm::forward_velocity_input_names;
    const Coords q = gather(in, IDX12(names, ""));
    Coords qd;
    qd << gather(in, IDX_A(names, "_d")), Vec9::Zero();
    if (!g.complete_rates(g.closure_jacobian(q), pose_unknowns, qd)) return false;
    scatter(out, IDX9(cm::forward_velocity_output_names, "_d"), Vec9(qd.tail<9>()));
    return true;
  });

  R::add_emitted<ForwardAcceleration>();
  R::add_reference<ForwardAcceleration>("forward_velocity + forward_acceleration (two 9×9 LU)",
                                        [](const ref::Params& p, const auto& in, auto& out) {
    constexpr auto& names = cm::forward_acceleration_input_names;
    const Coords q = gather(in, IDX12(names, ""));
    const Vec3 alpha = q.head<3>(), alpha_d = gather(in, IDX_A(names, "_d"));
    const ref::Pose pose = ref::pose_from_vector(q.tail<9>());
    ref::Rates r;
    ref::Accelerations a;
    if (!ref::forward_velocity(p, alpha, pose, alpha_d, r) ||
        !ref::forward_acceleration(p, alpha, pose, alpha_d, r, gather(in, IDX_A(names, "_dd")), a))
      return false;
    Vec9 v;
    v << a.a, a.angles_dd, a.s_dd;
    scatter(out, IDX9(cm::forward_acceleration_output_names, "_dd"), v);
    return true;
  });
  R::add_generic<ForwardAcceleration>("FD Γ_q and γ, LU solves", [](const Generic& g, const auto& in, auto& out) {
    constexpr auto& names = cm::forward_acceleration_input_names;
    const Coords q = gather(in, IDX12(names, ""));
    Coords qd, qdd;
    qd << gather(in, IDX_A(names, "_d")), Vec9::Zero();
    qdd << gather(in, IDX_A(names, "_dd")), Vec9::Zero();
    const Generic::ClosureJacobian Gq = g.closure_jacobian(q);
    if (!g.complete_rates(Gq, pose_unknowns, qd) || !g.complete_accelerations(q, Gq, pose_unknowns, qd, qdd))
      return false;
    scatter(out, IDX9(cm::forward_acceleration_output_names, "_dd"), Vec9(qdd.tail<9>()));
    return true;
  });
}

void register_dynamics() {
  R::add_emitted<InverseDynamics>();
  R::add_reference<InverseDynamics>("Newton–Euler (6×6 LU) + virtual work of the legs",
                                    [](const ref::Params& p, const auto& in, auto& out) {
    constexpr auto& names = cm::inverse_dynamics_input_names;
    const ref::State s = reference_state(gather(in, IDX12(names, "")), gather(in, IDX12(names, "_d")),
                                         gather(in, IDX12(names, "_dd")));
    ref::Torques t;
    if (!ref::inverse_dynamics(p, s, t)) return false;
    PUT_Q_LAMBDA(cm::inverse_dynamics_output_names, out, t.Q, reference_lambda(t));
    return true;
  });
  R::add_generic<InverseDynamics>("FD Γ_q, M = Σ m JᵀJ, h, ∂U/∂q; partitioned LU",
                                  [](const Generic& g, const auto& in, auto& out) {
    constexpr auto& names = cm::inverse_dynamics_input_names;
    const Coords q = gather(in, IDX12(names, ""));
    Vec3 Q;
    Vec9 lambda;
    if (!g.inverse_dynamics(q, gather(in, IDX12(names, "_d")), gather(in, IDX12(names, "_dd")), g.closure_jacobian(q),
                            Q, lambda))
      return false;
    PUT_Q_LAMBDA(cm::inverse_dynamics_output_names, out, Q, lambda);
    return true;
  });

  // Joint motion, with the paper's split of Q into the platform's and the legs' shares.
  auto put_joint = [](auto& out, const Vec3& Q, const Vec3& Q_platform, const Vec3& Q_legs, const Vec9& lambda) {
    constexpr auto& names = cm::inverse_dynamics_joint_output_names;
    PUT_Q_LAMBDA(names, out, Q, lambda);
    scatter(out, IDX3(names, "Q1_platform", "Q2_platform", "Q3_platform"), Q_platform);
    scatter(out, IDX3(names, "Q1_legs", "Q2_legs", "Q3_legs"), Q_legs);
  };
  auto reference_joint = [put_joint](const ref::Params& p, const auto& in, const ref::Pose* start, auto& out) {
    constexpr auto& names = cm::inverse_dynamics_joint_input_names;
    ref::Torques t;
    if (!ref::inverse_dynamics_joint(p, gather(in, IDX_A(names, "")), gather(in, IDX_A(names, "_d")),
                                     gather(in, IDX_A(names, "_dd")), t, nullptr, start))
      return false;
    put_joint(out, t.Q, t.Q_platform, t.Q_legs, reference_lambda(t));
    return true;
  };
  auto generic_joint = [put_joint](const Generic& g, const auto& in, const Vec9* start, auto& out) {
    constexpr auto& names = cm::inverse_dynamics_joint_input_names;
    const Vec3 alpha = gather(in, IDX_A(names, ""));
    Coords q, qd, qdd;
    Generic::ClosureJacobian Gq;
    if (!generic_state(g, alpha, gather(in, IDX_A(names, "_d")), gather(in, IDX_A(names, "_dd")),
                       start ? *start : g.model().pose_guess(alpha), q, qd, qdd, Gq))
      return false;
    // the platform's and the legs' generalized forces, each through the partition (it is linear)
    Generic::Weights platform = Generic::Weights::Zero();
    platform.head<NumericModel::platform_points>().setOnes();
    const Generic::PointJacobian J = g.point_jacobian(q);
    Vec3 Qp, Ql;
    Vec9 lp, ll;
    if (!g.partition(Gq, g.generalized_force(q, qd, qdd, J, platform), Qp, lp) ||
        !g.partition(Gq, g.generalized_force(q, qd, qdd, J, Generic::Weights::Ones() - platform), Ql, ll))
      return false;
    put_joint(out, Vec3(Qp + Ql), Qp, Ql, Vec9(lp + ll));
    return true;
  };
  R::add_emitted<InverseDynamicsJoint>();
  R::add_reference<InverseDynamicsJoint>("Newton FK from home, rates, Newton–Euler + virtual work",
                                         [reference_joint](const ref::Params& p, const auto& in, auto& out) {
                                           return reference_joint(p, in, nullptr, out);
                                         });
  R::add_generic<InverseDynamicsJoint>("Newton FK from the model's guess, solves, M, h, LU (per group)",
                                       [generic_joint](const Generic& g, const auto& in, auto& out) {
                                         return generic_joint(g, in, nullptr, out);
                                       });
  R::add_emitted<InverseDynamicsJointWarm>();
  R::add_reference<InverseDynamicsJointWarm>("the same from x − ẋ·1 ms",
                                             [reference_joint](const ref::Params& p, const auto& in, auto& out) {
                                               const ref::Pose start = ref::pose_from_vector(to_vec9(in.warm));
                                               return reference_joint(p, in.in, &start, out);
                                             });
  R::add_generic<InverseDynamicsJointWarm>("the same from x − ẋ·1 ms",
                                           [generic_joint](const Generic& g, const auto& in, auto& out) {
                                             const Vec9 start = to_vec9(in.warm);
                                             return generic_joint(g, in.in, &start, out);
                                           });

  R::add_emitted<StaticForces>();
  R::add_reference<StaticForces>("Newton–Euler + virtual work at rest", [](const ref::Params& p, const auto& in, auto& out) {
    const ref::State s = reference_state(gather(in, IDX12(cm::static_forces_input_names, "")), Coords::Zero(), Coords::Zero());
    ref::Torques t;
    if (!ref::inverse_dynamics(p, s, t)) return false;
    scatter(out, IDX3(cm::static_forces_output_names, "Q1", "Q2", "Q3"), t.Q);
    return true;
  });
  R::add_generic<StaticForces>("FD Γ_q, ∂U/∂q, partitioned LU", [](const Generic& g, const auto& in, auto& out) {
    const Coords q = gather(in, IDX12(cm::static_forces_input_names, ""));
    Vec3 Q;
    Vec9 lambda;
    if (!g.static_forces(q, g.closure_jacobian(q), Q, lambda)) return false;
    scatter(out, IDX3(cm::static_forces_output_names, "Q1", "Q2", "Q3"), Q);
    return true;
  });

  R::add_emitted<Energy>();
  R::add_reference<Energy>("energy (each body from its velocity)", [](const ref::Params& p, const auto& in, auto& out) {
    constexpr auto& names = cm::energy_input_names;
    const ref::Energy e =
        ref::energy(p, reference_state(gather(in, IDX12(names, "")), gather(in, IDX12(names, "_d")), Coords::Zero()));
    out[IDX(cm::energy_output_names, "T")] = e.T;
    out[IDX(cm::energy_output_names, "U")] = e.U;
    return true;
  });
  R::add_generic<Energy>("½ q̇ᵀ M q̇ with M = Σ m JᵀJ by FD, U = −Σ m g·p", [](const Generic& g, const auto& in, auto& out) {
    constexpr auto& names = cm::energy_input_names;
    const Coords q = gather(in, IDX12(names, ""));
    out[IDX(cm::energy_output_names, "T")] = g.kinetic_energy(q, gather(in, IDX12(names, "_d")));
    out[IDX(cm::energy_output_names, "U")] = g.potential_energy(q);
    return true;
  });

  R::add_emitted<Power>();
  R::add_reference<Power>("inverse_dynamics, then Qᵀ α̇", [](const ref::Params& p, const auto& in, auto& out) {
    constexpr auto& names = cm::power_input_names;
    const ref::State s = reference_state(gather(in, IDX12(names, "")), gather(in, IDX12(names, "_d")),
                                         gather(in, IDX12(names, "_dd")));
    ref::Torques t;
    if (!ref::inverse_dynamics(p, s, t)) return false;
    out[IDX(cm::power_output_names, "P")] = ref::power(t.Q, s.alpha_d);
    return true;
  });
  R::add_generic<Power>("numeric inverse dynamics, then Qᵀ α̇", [](const Generic& g, const auto& in, auto& out) {
    constexpr auto& names = cm::power_input_names;
    const Coords q = gather(in, IDX12(names, "")), qd = gather(in, IDX12(names, "_d"));
    Vec3 Q;
    Vec9 lambda;
    if (!g.inverse_dynamics(q, qd, gather(in, IDX12(names, "_dd")), g.closure_jacobian(q), Q, lambda)) return false;
    out[IDX(cm::power_output_names, "P")] = Q.dot(qd.head<3>());
    return true;
  });
}

/// Mean Newton iterations of the generic direct kinematics from the model's guess and from the
/// warm start (the emitted Newton starts from the same points with the same stopping rule, runtime/mechgen/newton.hpp).
void register_newton_counts() {
  auto count = [](bool warm) {
    return [warm](benchmark::State& state) {
      const Fixture& f = Fixture::instance();
      long total = 0;
      for (auto _ : state) {
        total = 0;
        for (const ref::State& s : f.states) {
          Coords q;
          int iterations = 0;
          const Vec9 start = warm ? to_vec9(Fixture::warm_start<double>(s)) : f.generic.model().pose_guess(s.alpha);
          if (!generic_pose(f.generic, s.alpha, start, q, &iterations)) iterations = f.generic.settings().max_iterations;
          total += iterations;
        }
        benchmark::DoNotOptimize(total);
      }
      state.counters["iterations"] = static_cast<double>(total) / static_cast<double>(f.states.size());
    };
  };
  benchmark::RegisterBenchmark("capaman/newton/from_guess", count(false))->Iterations(1);
  benchmark::RegisterBenchmark("capaman/newton/from_warm_start", count(true))->Iterations(1);
}

const bool registered = [] {
  register_geometry();
  register_kinematics();
  register_dynamics();
  register_newton_counts();
  return true;
}();

}  // namespace
}  // namespace bench::capaman

// Benchmarks of the prismatic delta (paper 001): every emitted kernel, double and float, side by
// side with the reference (tests/reference, Eigen), the hand-written closed forms of
// bench/handwritten (Marlin-style IK, Klipper-style trilateration, eqs. 6–8 + 13–14) and the
// generic numeric path (bench/generic), over the fixture's batch of consistent states.
//
// Every variant receives exactly the emitted kernel's inputs (unpacked through the kernel's
// `_input_names`) and computes everything else itself: e.g. the reference inverse velocity
// first runs its inverse kinematics, because the emitted kernel takes only x and ẋ.
#include "fixture.hpp"
#include "support/harness.hpp"
#include "support/names.hpp"
#include "support/registry.hpp"

#include <array>
#include <cstddef>
#include <string>
#include <type_traits>
#include <vector>

namespace bench::prismatic_delta {
namespace {

using Vec3 = ref::Vec3;
using Coords = Generic::Coordinates;
using Index3 = std::array<std::size_t, 3>;
const Generic::Unknowns carts{0, 1, 2};     // q1 q2 q3
const Generic::Unknowns platform{3, 4, 5};  // x y z

template <class A>
Vec3 gather(const A& in, const Index3& i) {
  return Vec3(in[i[0]], in[i[1]], in[i[2]]);
}
template <class A>
void scatter(A& out, const Index3& i, const Vec3& v) {
  out[i[0]] = v[0], out[i[1]] = v[1], out[i[2]] = v[2];
}

// ---------------------------------------------------------------------------------------------
// Kernels: inputs drawn from the fixture and the emitted call; everything else is per variant.
// ---------------------------------------------------------------------------------------------

MECHGEN_BENCH_KERNEL(Closure, pd, closure, perturbed);  // off the manifold, so that Γ ≠ 0 means something
MECHGEN_BENCH_KERNEL(Jacobians, pd, jacobians, states);
MECHGEN_BENCH_KERNEL(Singularity, pd, singularity, states);
MECHGEN_BENCH_KERNEL(InverseKinematics, pd, inverse_kinematics, states);
MECHGEN_BENCH_KERNEL(ForwardKinematics, pd, forward_kinematics, states);
MECHGEN_BENCH_WARM_KERNEL(ForwardKinematicsWarm, pd, forward_kinematics, 3);
MECHGEN_BENCH_KERNEL(InverseVelocity, pd, inverse_velocity, states);
MECHGEN_BENCH_KERNEL(ForwardVelocity, pd, forward_velocity, states);
MECHGEN_BENCH_KERNEL(InverseAcceleration, pd, inverse_acceleration, states);
MECHGEN_BENCH_KERNEL(ForwardAcceleration, pd, forward_acceleration, states);
MECHGEN_BENCH_KERNEL(InverseDynamics, pd, inverse_dynamics, states);
MECHGEN_BENCH_KERNEL(InverseDynamicsTask, pd, inverse_dynamics_task, states);
MECHGEN_BENCH_KERNEL(InverseDynamicsJoint, pd, inverse_dynamics_joint, states);
MECHGEN_BENCH_WARM_KERNEL(InverseDynamicsJointWarm, pd, inverse_dynamics_joint, 3);
MECHGEN_BENCH_KERNEL(StaticForces, pd, static_forces, states);
MECHGEN_BENCH_KERNEL(Energy, pd, energy, states);
MECHGEN_BENCH_KERNEL(Power, pd, power, states);
MECHGEN_BENCH_KERNEL(RodTension, pd, rod_tension, states);

using R = Registry<Fixture>;

// ---------------------------------------------------------------------------------------------
// Shared pieces of the generic numeric path
// ---------------------------------------------------------------------------------------------

/// Inverse kinematics by Newton: the carts for the platform x.
bool generic_pose_from_task(const Generic& g, const Vec3& x, Coords& q) {
  q << g.model().cart_guess(x), x;
  return g.solve(q, carts);
}

/// Direct kinematics by Newton from `start`: the platform for the carts qa.
bool generic_pose_from_joints(const Generic& g, const Vec3& qa, const Vec3& start, Coords& q, int* iterations = nullptr) {
  q << qa, start;
  return g.solve(q, platform, iterations);
}

/// Full state from the task motion: Newton, then the rate and acceleration solves.
bool generic_state_from_task(const Generic& g, const Vec3& x, const Vec3& xd, const Vec3& xdd, Coords& q, Coords& qd,
                             Coords& qdd, Generic::ClosureJacobian& Gq) {
  if (!generic_pose_from_task(g, x, q)) return false;
  Gq = g.closure_jacobian(q);
  qd << 0, 0, 0, xd;
  qdd << 0, 0, 0, xdd;
  return g.complete_rates(Gq, carts, qd) && g.complete_accelerations(q, Gq, carts, qd, qdd);
}

/// Full state from the joint motion: Newton from `start`, then the rate and acceleration solves.
bool generic_state_from_joints(const Generic& g, const Vec3& qa, const Vec3& qad, const Vec3& qadd, const Vec3& start,
                               Coords& q, Coords& qd, Coords& qdd, Generic::ClosureJacobian& Gq) {
  if (!generic_pose_from_joints(g, qa, start, q)) return false;
  Gq = g.closure_jacobian(q);
  qd << qad, 0, 0, 0;
  qdd << qadd, 0, 0, 0;
  return g.complete_rates(Gq, platform, qd) && g.complete_accelerations(q, Gq, platform, qd, qdd);
}

/// Writes Q and λ to a Q1..Q3 lambda1..3 output.
#define PUT_FORCES(names, out, Q, lambda)                         \
  (scatter(out, IDX3(names, "Q1", "Q2", "Q3"), Q),                \
   scatter(out, IDX3(names, "lambda1", "lambda2", "lambda3"), lambda))

/// The model's guess for the platform, for Newton without a warm start (as the emitted kernel).
Vec3 platform_guess(const Generic& g, const Vec3& qa) { return g.model().platform_guess(qa); }

// ---------------------------------------------------------------------------------------------
// Registration, kernel by kernel
// ---------------------------------------------------------------------------------------------

void register_geometry() {
  R::add_emitted<Closure>();
  R::add_reference<Closure>("closure (eq. 2)", [](const ref::Params& p, const auto& in, auto& out) {
    constexpr auto& names = pd::closure_input_names;
    constexpr Index3 Q = IDX3(names, "q1", "q2", "q3"), X = IDX3(names, "x", "y", "z");
    const Vec3 G = ref::closure(p, gather(in, Q), gather(in, X));
    scatter(out, IDX3(pd::closure_output_names, "Gamma1", "Gamma2", "Gamma3"), G);
    return true;
  });
  R::add_generic<Closure>("Γ from the points", [](const Generic& g, const auto& in, auto& out) {
    constexpr auto& names = pd::closure_input_names;
    constexpr Index3 Q = IDX3(names, "q1", "q2", "q3"), X = IDX3(names, "x", "y", "z");
    Coords q;
    q << gather(in, Q), gather(in, X);
    scatter(out, IDX3(pd::closure_output_names, "Gamma1", "Gamma2", "Gamma3"), g.closure(q));
    return true;
  });

  R::add_emitted<Jacobians>();
  static_assert(IDX(pd::jacobians_output_names, "J_x_1_1") == 0 &&
                IDX(pd::jacobians_output_names, "J_x_1_2") == 1 &&
                IDX(pd::jacobians_output_names, "J_q_1_1") == 9,
                "jacobians: J_x then J_q, row-major");
  R::add_reference<Jacobians>("jacobian_x, jacobian_q (eq. 3)", [](const ref::Params& p, const auto& in, auto& out) {
    constexpr auto& names = pd::jacobians_input_names;
    constexpr Index3 Q = IDX3(names, "q1", "q2", "q3"), X = IDX3(names, "x", "y", "z");
    const Vec3 q = gather(in, Q), x = gather(in, X);
    const ref::Mat3 Jx = ref::jacobian_x(p, q, x), Jq = ref::jacobian_q(p, q, x);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) out[3 * r + c] = Jx(r, c), out[9 + 3 * r + c] = Jq(r, c);
    return true;
  });
  R::add_generic<Jacobians>("Γ_q by central differences", [](const Generic& g, const auto& in, auto& out) {
    constexpr auto& names = pd::jacobians_input_names;
    constexpr Index3 Q = IDX3(names, "q1", "q2", "q3"), X = IDX3(names, "x", "y", "z");
    Coords q;
    q << gather(in, Q), gather(in, X);
    const Generic::ClosureJacobian G = g.closure_jacobian(q);  // J_x = ½ Γ_dep, J_q = −½ Γ_ind (eq. 3)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) out[3 * r + c] = 0.5 * G(r, 3 + c), out[9 + 3 * r + c] = -0.5 * G(r, c);
    return true;
  });

  R::add_emitted<Singularity>();
  R::add_reference<Singularity>("Eigen determinants of J_x, J_q", [](const ref::Params& p, const auto& in, auto& out) {
    constexpr auto& names = pd::singularity_input_names;
    constexpr Index3 Q = IDX3(names, "q1", "q2", "q3"), X = IDX3(names, "x", "y", "z");
    const Vec3 q = gather(in, Q), x = gather(in, X);
    out[IDX(pd::singularity_output_names, "det_J_x")] = ref::det_jacobian_x(p, q, x);
    out[IDX(pd::singularity_output_names, "det_J_q")] = ref::det_jacobian_q(p, q, x);
    return true;
  });
  R::add_generic<Singularity>("determinants of the FD Jacobians", [](const Generic& g, const auto& in, auto& out) {
    constexpr auto& names = pd::singularity_input_names;
    constexpr Index3 Q = IDX3(names, "q1", "q2", "q3"), X = IDX3(names, "x", "y", "z");
    Coords q;
    q << gather(in, Q), gather(in, X);
    const Generic::ClosureJacobian G = g.closure_jacobian(q);
    const ref::Mat3 Jx = 0.5 * G.rightCols<3>(), Jq = -0.5 * G.leftCols<3>();
    out[IDX(pd::singularity_output_names, "det_J_x")] = Jx.determinant();
    out[IDX(pd::singularity_output_names, "det_J_q")] = Jq.determinant();
    return true;
  });
}

void register_position_kinematics() {
  R::add_emitted<InverseKinematics>();
  R::add_handwritten<InverseKinematics>("Marlin-style, three square roots", [](const auto& k, const auto& in, auto& out) {
    using T = typename std::decay_t<decltype(out)>::value_type;
    constexpr Index3 X = IDX3(pd::inverse_kinematics_input_names, "x", "y", "z");
    constexpr Index3 Q = IDX3(pd::inverse_kinematics_output_names, "q1", "q2", "q3");
    const T x[3] = {in[X[0]], in[X[1]], in[X[2]]};
    T q[3];
    if (!hw::inverse_kinematics(k, x, q)) return false;
    out[Q[0]] = q[0], out[Q[1]] = q[1], out[Q[2]] = q[2];
    return true;
  });
  R::add_reference<InverseKinematics>("inverse_kinematics (eq. 6)", [](const ref::Params& p, const auto& in, auto& out) {
    Vec3 q;
    if (!ref::inverse_kinematics(p, gather(in, IDX3(pd::inverse_kinematics_input_names, "x", "y", "z")), q))
      return false;
    scatter(out, IDX3(pd::inverse_kinematics_output_names, "q1", "q2", "q3"), q);
    return true;
  });
  R::add_generic<InverseKinematics>("Newton, FD Jacobian, LU; from rods vertical", [](const Generic& g, const auto& in, auto& out) {
    Coords q;
    if (!generic_pose_from_task(g, gather(in, IDX3(pd::inverse_kinematics_input_names, "x", "y", "z")), q))
      return false;
    scatter(out, IDX3(pd::inverse_kinematics_output_names, "q1", "q2", "q3"), Vec3(q.head<3>()));
    return true;
  });

  // Cold (the model's initial guess) and warm (the previous pose); the closed forms need neither.
  auto hand_fk = [](const auto& k, const auto& in, auto& out) {
    using T = typename std::decay_t<decltype(out)>::value_type;
    constexpr Index3 Q = IDX3(pd::forward_kinematics_input_names, "q1", "q2", "q3");
    constexpr Index3 X = IDX3(pd::forward_kinematics_output_names, "x", "y", "z");
    const T q[3] = {in[Q[0]], in[Q[1]], in[Q[2]]};
    T x[3];
    if (!hw::forward_kinematics(k, q, x)) return false;
    out[X[0]] = x[0], out[X[1]] = x[1], out[X[2]] = x[2];
    return true;
  };
  auto reference_fk = [](const ref::Params& p, const auto& in, auto& out) {
    Vec3 x;
    if (!ref::forward_kinematics(p, gather(in, IDX3(pd::forward_kinematics_input_names, "q1", "q2", "q3")), x))
      return false;
    scatter(out, IDX3(pd::forward_kinematics_output_names, "x", "y", "z"), x);
    return true;
  };
  R::add_emitted<ForwardKinematics>();
  R::add_handwritten<ForwardKinematics>("Klipper-style trilateration, closed form", hand_fk);
  R::add_reference<ForwardKinematics>("three-spheres trilateration (Eigen)", reference_fk);
  R::add_generic<ForwardKinematics>("Newton, FD Jacobian, LU; from the model's guess", [](const Generic& g, const auto& in, auto& out) {
    const Vec3 qa = gather(in, IDX3(pd::forward_kinematics_input_names, "q1", "q2", "q3"));
    Coords q;
    if (!generic_pose_from_joints(g, qa, platform_guess(g, qa), q)) return false;
    scatter(out, IDX3(pd::forward_kinematics_output_names, "x", "y", "z"), Vec3(q.tail<3>()));
    return true;
  });

  R::add_emitted<ForwardKinematicsWarm>();
  R::add_handwritten<ForwardKinematicsWarm>("trilateration (needs no start)", [hand_fk](const auto& k, const auto& in, auto& out) { return hand_fk(k, in.in, out); });
  R::add_reference<ForwardKinematicsWarm>("trilateration (needs no start)", [reference_fk](const ref::Params& p, const auto& in, auto& out) { return reference_fk(p, in.in, out); });
  R::add_generic<ForwardKinematicsWarm>("Newton, FD Jacobian, LU; from x − ẋ·1 ms", [](const Generic& g, const auto& in, auto& out) {
    const Vec3 qa = gather(in.in, IDX3(pd::forward_kinematics_input_names, "q1", "q2", "q3"));
    Coords q;
    if (!generic_pose_from_joints(g, qa, Vec3(in.warm[0], in.warm[1], in.warm[2]), q)) return false;
    scatter(out, IDX3(pd::forward_kinematics_output_names, "x", "y", "z"), Vec3(q.tail<3>()));
    return true;
  });
}

void register_rates() {
  R::add_emitted<InverseVelocity>();
  R::add_reference<InverseVelocity>("IK, then inverse_velocity (eq. 7)", [](const ref::Params& p, const auto& in, auto& out) {
    constexpr auto& names = pd::inverse_velocity_input_names;
    const Vec3 x = gather(in, IDX3(names, "x", "y", "z")), xd = gather(in, IDX3(names, "x_d", "y_d", "z_d"));
    Vec3 q;
    if (!ref::inverse_kinematics(p, x, q)) return false;
    scatter(out, IDX3(pd::inverse_velocity_output_names, "q1_d", "q2_d", "q3_d"), ref::inverse_velocity(p, q, x, xd));
    return true;
  });
  R::add_generic<InverseVelocity>("Newton IK, FD Γ_q, LU solve", [](const Generic& g, const auto& in, auto& out) {
    constexpr auto& names = pd::inverse_velocity_input_names;
    Coords q, qd;
    if (!generic_pose_from_task(g, gather(in, IDX3(names, "x", "y", "z")), q)) return false;
    qd << 0, 0, 0, gather(in, IDX3(names, "x_d", "y_d", "z_d"));
    if (!g.complete_rates(g.closure_jacobian(q), carts, qd)) return false;
    scatter(out, IDX3(pd::inverse_velocity_output_names, "q1_d", "q2_d", "q3_d"), Vec3(qd.head<3>()));
    return true;
  });

  R::add_emitted<ForwardVelocity>();
  R::add_reference<ForwardVelocity>("forward_velocity (eq. 4, Eigen LU)", [](const ref::Params& p, const auto& in, auto& out) {
    constexpr auto& names = pd::forward_velocity_input_names;
    const Vec3 q = gather(in, IDX3(names, "q1", "q2", "q3")), x = gather(in, IDX3(names, "x", "y", "z"));
    const Vec3 qd = gather(in, IDX3(names, "q1_d", "q2_d", "q3_d"));
    scatter(out, IDX3(pd::forward_velocity_output_names, "x_d", "y_d", "z_d"), ref::forward_velocity(p, q, x, qd));
    return true;
  });
  R::add_generic<ForwardVelocity>("FD Γ_q, LU solve", [](const Generic& g, const auto& in, auto& out) {
    constexpr auto& names = pd::forward_velocity_input_names;
    Coords q, qd;
    q << gather(in, IDX3(names, "q1", "q2", "q3")), gather(in, IDX3(names, "x", "y", "z"));
    qd << gather(in, IDX3(names, "q1_d", "q2_d", "q3_d")), 0, 0, 0;
    if (!g.complete_rates(g.closure_jacobian(q), platform, qd)) return false;
    scatter(out, IDX3(pd::forward_velocity_output_names, "x_d", "y_d", "z_d"), Vec3(qd.tail<3>()));
    return true;
  });

  R::add_emitted<InverseAcceleration>();
  R::add_reference<InverseAcceleration>("state_from_task (eqs. 6–8)", [](const ref::Params& p, const auto& in, auto& out) {
    constexpr auto& names = pd::inverse_acceleration_input_names;
    ref::State s;
    if (!ref::state_from_task(p, gather(in, IDX3(names, "x", "y", "z")), gather(in, IDX3(names, "x_d", "y_d", "z_d")),
                              gather(in, IDX3(names, "x_dd", "y_dd", "z_dd")), s))
      return false;
    scatter(out, IDX3(pd::inverse_acceleration_output_names, "q1_dd", "q2_dd", "q3_dd"), s.qdd);
    return true;
  });
  R::add_generic<InverseAcceleration>("Newton IK, FD Γ_q and γ, LU solves", [](const Generic& g, const auto& in, auto& out) {
    constexpr auto& names = pd::inverse_acceleration_input_names;
    Coords q, qd, qdd;
    Generic::ClosureJacobian Gq;
    if (!generic_state_from_task(g, gather(in, IDX3(names, "x", "y", "z")), gather(in, IDX3(names, "x_d", "y_d", "z_d")),
                                 gather(in, IDX3(names, "x_dd", "y_dd", "z_dd")), q, qd, qdd, Gq))
      return false;
    scatter(out, IDX3(pd::inverse_acceleration_output_names, "q1_dd", "q2_dd", "q3_dd"), Vec3(qdd.head<3>()));
    return true;
  });

  R::add_emitted<ForwardAcceleration>();
  R::add_reference<ForwardAcceleration>("forward_velocity + forward_acceleration (eqs. 4–5)", [](const ref::Params& p, const auto& in, auto& out) {
    constexpr auto& names = pd::forward_acceleration_input_names;
    const Vec3 q = gather(in, IDX3(names, "q1", "q2", "q3")), x = gather(in, IDX3(names, "x", "y", "z"));
    const Vec3 qd = gather(in, IDX3(names, "q1_d", "q2_d", "q3_d"));
    const Vec3 qdd = gather(in, IDX3(names, "q1_dd", "q2_dd", "q3_dd"));
    const Vec3 xd = ref::forward_velocity(p, q, x, qd);
    scatter(out, IDX3(pd::forward_acceleration_output_names, "x_dd", "y_dd", "z_dd"),
            ref::forward_acceleration(p, q, x, xd, qd, qdd));
    return true;
  });
  R::add_generic<ForwardAcceleration>("FD Γ_q and γ, LU solves", [](const Generic& g, const auto& in, auto& out) {
    constexpr auto& names = pd::forward_acceleration_input_names;
    Coords q, qd, qdd;
    q << gather(in, IDX3(names, "q1", "q2", "q3")), gather(in, IDX3(names, "x", "y", "z"));
    qd << gather(in, IDX3(names, "q1_d", "q2_d", "q3_d")), 0, 0, 0;
    qdd << gather(in, IDX3(names, "q1_dd", "q2_dd", "q3_dd")), 0, 0, 0;
    const Generic::ClosureJacobian Gq = g.closure_jacobian(q);
    if (!g.complete_rates(Gq, platform, qd) || !g.complete_accelerations(q, Gq, platform, qd, qdd)) return false;
    scatter(out, IDX3(pd::forward_acceleration_output_names, "x_dd", "y_dd", "z_dd"), Vec3(qdd.tail<3>()));
    return true;
  });
}

/// The full state of a kernel whose inputs are q, x and their rates and accelerations.
#define FULL_STATE(names, in)                                                                    \
  (ref::State{gather(in, IDX3(names, "q1", "q2", "q3")), gather(in, IDX3(names, "q1_d", "q2_d", "q3_d")), \
              gather(in, IDX3(names, "q1_dd", "q2_dd", "q3_dd")), gather(in, IDX3(names, "x", "y", "z")), \
              gather(in, IDX3(names, "x_d", "y_d", "z_d")), gather(in, IDX3(names, "x_dd", "y_dd", "z_dd"))})

void register_dynamics() {
  // Full consistent state. Reference: eq. 14 (Eigen LU of J_xᵀ).
  R::add_emitted<InverseDynamics>();
  R::add_reference<InverseDynamics>("inverse_dynamics_eq14 (Eigen LU)", [](const ref::Params& p, const auto& in, auto& out) {
    const ref::Forces F = ref::inverse_dynamics_eq14(p, FULL_STATE(pd::inverse_dynamics_input_names, in));
    PUT_FORCES(pd::inverse_dynamics_output_names, out, F.Q, F.lambda);
    return true;
  });
  R::add_generic<InverseDynamics>("FD Γ_q, M = Σ m JᵀJ, h, ∂U/∂q; partitioned LU", [](const Generic& g, const auto& in, auto& out) {
    const ref::State s = FULL_STATE(pd::inverse_dynamics_input_names, in);
    Coords q, qd, qdd;
    q << s.q, s.x;
    qd << s.qd, s.xd;
    qdd << s.qdd, s.xdd;
    Vec3 Q, lambda;
    if (!g.inverse_dynamics(q, qd, qdd, g.closure_jacobian(q), Q, lambda)) return false;
    PUT_FORCES(pd::inverse_dynamics_output_names, out, Q, lambda);
    return true;
  });

  // Task motion: the eqs. 6–8 + 13–14 target.
  R::add_emitted<InverseDynamicsTask>();
  R::add_handwritten<InverseDynamicsTask>("eqs. 6–8 + 13–14, det J_x as divisor", [](const auto& k, const auto& in, auto& out) {
    using T = typename std::decay_t<decltype(out)>::value_type;
    constexpr auto& names = pd::inverse_dynamics_task_input_names;
    constexpr Index3 X = IDX3(names, "x", "y", "z"), V = IDX3(names, "x_d", "y_d", "z_d");
    constexpr Index3 A = IDX3(names, "x_dd", "y_dd", "z_dd");
    constexpr Index3 QI = IDX3(pd::inverse_dynamics_task_output_names, "Q1", "Q2", "Q3");
    constexpr Index3 LI = IDX3(pd::inverse_dynamics_task_output_names, "lambda1", "lambda2", "lambda3");
    const T x[3] = {in[X[0]], in[X[1]], in[X[2]]}, xd[3] = {in[V[0]], in[V[1]], in[V[2]]};
    const T xdd[3] = {in[A[0]], in[A[1]], in[A[2]]};
    T Q[3], lambda[3];
    if (!hw::inverse_dynamics_task(k, x, xd, xdd, Q, lambda)) return false;
    for (int i = 0; i < 3; ++i) out[QI[i]] = Q[i], out[LI[i]] = lambda[i];
    return true;
  });
  auto reference_task = [](const ref::Params& p, const auto& in, ref::Forces& F) {
    constexpr auto& names = pd::inverse_dynamics_task_input_names;
    ref::State s;
    if (!ref::state_from_task(p, gather(in, IDX3(names, "x", "y", "z")), gather(in, IDX3(names, "x_d", "y_d", "z_d")),
                              gather(in, IDX3(names, "x_dd", "y_dd", "z_dd")), s))
      return false;
    F = ref::inverse_dynamics_eq14(p, s);
    return true;
  };
  auto generic_task = [](const Generic& g, const auto& in, Vec3& Q, Vec3& lambda) {
    constexpr auto& names = pd::inverse_dynamics_task_input_names;
    Coords q, qd, qdd;
    Generic::ClosureJacobian Gq;
    return generic_state_from_task(g, gather(in, IDX3(names, "x", "y", "z")), gather(in, IDX3(names, "x_d", "y_d", "z_d")),
                                   gather(in, IDX3(names, "x_dd", "y_dd", "z_dd")), q, qd, qdd, Gq) &&
           g.inverse_dynamics(q, qd, qdd, Gq, Q, lambda);
  };
  R::add_reference<InverseDynamicsTask>("state_from_task + inverse_dynamics_eq14", [reference_task](const ref::Params& p, const auto& in, auto& out) {
    ref::Forces F;
    if (!reference_task(p, in, F)) return false;
    PUT_FORCES(pd::inverse_dynamics_task_output_names, out, F.Q, F.lambda);
    return true;
  });
  R::add_generic<InverseDynamicsTask>("Newton IK, rate/acceleration solves, M, h, ∂U/∂q, LU", [generic_task](const Generic& g, const auto& in, auto& out) {
    Vec3 Q, lambda;
    if (!generic_task(g, in, Q, lambda)) return false;
    PUT_FORCES(pd::inverse_dynamics_task_output_names, out, Q, lambda);
    return true;
  });

  // Joint motion: direct kinematics inside. Reference: trilateration, eqs. 4–5, eq. 14.
  auto reference_joint = [](const ref::Params& p, const auto& in, auto& out) {
    constexpr auto& names = pd::inverse_dynamics_joint_input_names;
    ref::State s;
    if (!ref::state_from_joints(p, gather(in, IDX3(names, "q1", "q2", "q3")), gather(in, IDX3(names, "q1_d", "q2_d", "q3_d")),
                                gather(in, IDX3(names, "q1_dd", "q2_dd", "q3_dd")), s))
      return false;
    const ref::Forces F = ref::inverse_dynamics_eq14(p, s);
    PUT_FORCES(pd::inverse_dynamics_joint_output_names, out, F.Q, F.lambda);
    return true;
  };
  auto generic_joint = [](const Generic& g, const auto& in, const Vec3* start, auto& out) {
    constexpr auto& names = pd::inverse_dynamics_joint_input_names;
    const Vec3 qa = gather(in, IDX3(names, "q1", "q2", "q3"));
    Coords q, qd, qdd;
    Generic::ClosureJacobian Gq;
    Vec3 Q, lambda;
    if (!generic_state_from_joints(g, qa, gather(in, IDX3(names, "q1_d", "q2_d", "q3_d")),
                                   gather(in, IDX3(names, "q1_dd", "q2_dd", "q3_dd")),
                                   start ? *start : platform_guess(g, qa), q, qd, qdd, Gq) ||
        !g.inverse_dynamics(q, qd, qdd, Gq, Q, lambda))
      return false;
    PUT_FORCES(pd::inverse_dynamics_joint_output_names, out, Q, lambda);
    return true;
  };
  R::add_emitted<InverseDynamicsJoint>();
  R::add_reference<InverseDynamicsJoint>("state_from_joints (trilateration) + eq. 14", reference_joint);
  R::add_generic<InverseDynamicsJoint>("Newton FK from the model's guess, solves, M, h, LU", [generic_joint](const Generic& g, const auto& in, auto& out) { return generic_joint(g, in, nullptr, out); });
  R::add_emitted<InverseDynamicsJointWarm>();
  R::add_reference<InverseDynamicsJointWarm>("state_from_joints + eq. 14 (needs no start)", [reference_joint](const ref::Params& p, const auto& in, auto& out) { return reference_joint(p, in.in, out); });
  R::add_generic<InverseDynamicsJointWarm>("Newton FK from x − ẋ·1 ms, solves, M, h, LU", [generic_joint](const Generic& g, const auto& in, auto& out) {
    const Vec3 start(in.warm[0], in.warm[1], in.warm[2]);
    return generic_joint(g, in.in, &start, out);
  });

  R::add_emitted<StaticForces>();
  R::add_reference<StaticForces>("IK + static_forces (eq. 15)", [](const ref::Params& p, const auto& in, auto& out) {
    const Vec3 x = gather(in, IDX3(pd::static_forces_input_names, "x", "y", "z"));
    Vec3 q;
    if (!ref::inverse_kinematics(p, x, q)) return false;
    scatter(out, IDX3(pd::static_forces_output_names, "Q1", "Q2", "Q3"), ref::static_forces(p, q, x));
    return true;
  });
  R::add_generic<StaticForces>("Newton IK, FD Γ_q, ∂U/∂q, partitioned LU", [](const Generic& g, const auto& in, auto& out) {
    Coords q;
    Vec3 Q, lambda;
    if (!generic_pose_from_task(g, gather(in, IDX3(pd::static_forces_input_names, "x", "y", "z")), q) ||
        !g.static_forces(q, g.closure_jacobian(q), Q, lambda))
      return false;
    scatter(out, IDX3(pd::static_forces_output_names, "Q1", "Q2", "Q3"), Q);
    return true;
  });

  R::add_emitted<Energy>();
  R::add_reference<Energy>("kinetic_energy (lumped) + potential_energy", [](const ref::Params& p, const auto& in, auto& out) {
    constexpr auto& names = pd::energy_input_names;
    const Vec3 q = gather(in, IDX3(names, "q1", "q2", "q3")), x = gather(in, IDX3(names, "x", "y", "z"));
    const Vec3 qd = gather(in, IDX3(names, "q1_d", "q2_d", "q3_d")), xd = gather(in, IDX3(names, "x_d", "y_d", "z_d"));
    out[IDX(pd::energy_output_names, "T")] = ref::kinetic_energy(p, qd, xd, ref::RodModel::lumped);
    out[IDX(pd::energy_output_names, "U")] = ref::potential_energy(p, q, x);
    return true;
  });
  R::add_generic<Energy>("½ q̇ᵀ M q̇ with M = Σ m JᵀJ by FD, U = −Σ m g·p", [](const Generic& g, const auto& in, auto& out) {
    constexpr auto& names = pd::energy_input_names;
    Coords q, qd;
    q << gather(in, IDX3(names, "q1", "q2", "q3")), gather(in, IDX3(names, "x", "y", "z"));
    qd << gather(in, IDX3(names, "q1_d", "q2_d", "q3_d")), gather(in, IDX3(names, "x_d", "y_d", "z_d"));
    out[IDX(pd::energy_output_names, "T")] = g.kinetic_energy(q, qd);
    out[IDX(pd::energy_output_names, "U")] = g.potential_energy(q);
    return true;
  });

  R::add_emitted<Power>();
  R::add_reference<Power>("eq. 14, then Qᵀ q̇", [](const ref::Params& p, const auto& in, auto& out) {
    const ref::State s = FULL_STATE(pd::power_input_names, in);
    out[IDX(pd::power_output_names, "P")] = ref::inverse_dynamics_eq14(p, s).Q.dot(s.qd);
    return true;
  });
  R::add_generic<Power>("numeric inverse dynamics, then Qᵀ q̇", [](const Generic& g, const auto& in, auto& out) {
    const ref::State s = FULL_STATE(pd::power_input_names, in);
    Coords q, qd, qdd;
    q << s.q, s.x;
    qd << s.qd, s.xd;
    qdd << s.qdd, s.xdd;
    Vec3 Q, lambda;
    if (!g.inverse_dynamics(q, qd, qdd, g.closure_jacobian(q), Q, lambda)) return false;
    out[IDX(pd::power_output_names, "P")] = Q.dot(s.qd);
    return true;
  });

  // Leg tensions −2 l λ_i (the tension of a distance constraint, docs/architecture.md).
  R::add_emitted<RodTension>();
  R::add_reference<RodTension>("state_from_task + eq. 14, −2 l λ", [reference_task](const ref::Params& p, const auto& in, auto& out) {
    ref::Forces F;
    if (!reference_task(p, in, F)) return false;
    scatter(out, IDX3(pd::rod_tension_output_names, "tension1", "tension2", "tension3"), ref::rod_tension(p, F.lambda));
    return true;
  });
  R::add_generic<RodTension>("numeric task inverse dynamics, −2 l λ", [generic_task](const Generic& g, const auto& in, auto& out) {
    Vec3 Q, lambda;
    if (!generic_task(g, in, Q, lambda)) return false;
    scatter(out, IDX3(pd::rod_tension_output_names, "tension1", "tension2", "tension3"),
            Vec3(-2 * g.model().rod_length() * lambda));
    return true;
  });
}

/// Mean Newton iterations of the generic direct kinematics from the model's guess and from the
/// warm start — the same iterates as the emitted Newton (same start, exact Jacobian up to rounding,
/// same stopping rule), which runs one fused step per iteration. Listed as `<model>/newton/...`.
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
          const Vec3 start = warm ? Vec3(s.x - Fixture::warm_start_dt * s.xd) : platform_guess(f.generic, s.q);
          if (!generic_pose_from_joints(f.generic, s.q, start, q, &iterations)) iterations = f.generic.settings().max_iterations;
          total += iterations;
        }
        benchmark::DoNotOptimize(total);
      }
      state.counters["iterations"] = static_cast<double>(total) / static_cast<double>(f.states.size());
    };
  };
  benchmark::RegisterBenchmark("prismatic_delta/newton/from_guess", count(false))->Iterations(1);
  benchmark::RegisterBenchmark("prismatic_delta/newton/from_warm_start", count(true))->Iterations(1);
}

const bool registered = [] {
  register_geometry();
  register_position_kinematics();
  register_rates();
  register_dynamics();
  register_newton_counts();
  return true;
}();

}  // namespace
}  // namespace bench::prismatic_delta

// Benchmarks of the rotary (Clavel) delta: the emitted inverse kinematics (double and float,
// closed form A cos θ + B sin θ + C per leg) side by side with the classic hand-written closed
// form of bench/handwritten (radical line, one square root and one atan2 per leg) and the
// long-double reference (circle–sphere intersection, tests/reference), and the emitted
// inverse_dynamics_task against the reference's virtual work, over the fixture's states.
#include "fixture.hpp"
#include "support/harness.hpp"
#include "support/names.hpp"
#include "support/registry.hpp"

#include <array>
#include <cstddef>
#include <type_traits>

namespace bench::rotary_delta {
namespace {

using Vec3 = ref::Vec3;
using Index3 = std::array<std::size_t, 3>;

template <class A>
Vec3 gather(const A& in, const Index3& i) {
  return Vec3(in[i[0]], in[i[1]], in[i[2]]);
}
template <class A>
void scatter(A& out, const Index3& i, const Vec3& v) {
  for (int k = 0; k < 3; ++k) out[i[k]] = static_cast<typename A::value_type>(v[k]);
}

MECHGEN_BENCH_KERNEL(InverseKinematics, rd, inverse_kinematics, states);
MECHGEN_BENCH_KERNEL(InverseDynamicsTask, rd, inverse_dynamics_task, states);

using R = Registry<Fixture>;

constexpr Index3 X = IDX3(rd::inverse_kinematics_input_names, "x", "y", "z");
constexpr Index3 TH = IDX3(rd::inverse_kinematics_output_names, "th1", "th2", "th3");

void register_inverse_kinematics() {
  R::add_emitted<InverseKinematics>();
  R::add_handwritten<InverseKinematics>("radical line, one sqrt and one atan2 per leg", [](const auto& k, const auto& in, auto& out) {
    using T = typename std::decay_t<decltype(out)>::value_type;
    const T p[3] = {in[X[0]], in[X[1]], in[X[2]]};
    T th[3];
    if (!hw::inverse_kinematics(k, p, th)) return false;
    out[TH[0]] = th[0], out[TH[1]] = th[1], out[TH[2]] = th[2];
    return true;
  });
  R::add_reference<InverseKinematics>("circle–sphere intersection per leg (long double)", [](const ref::Params& q, const auto& in, auto& out) {
    Vec3 th;
    if (!ref::inverse_kinematics(q, gather(in, X), th)) return false;
    scatter(out, TH, th);
    return true;
  });
}

void register_inverse_dynamics_task() {
  R::add_emitted<InverseDynamicsTask>();
  R::add_reference<InverseDynamicsTask>("IK, rates, virtual work, platform force balance (long double)",
                                        [](const ref::Params& q, const auto& in, auto& out) {
    const auto& names = rd::inverse_dynamics_task_input_names;
    ref::State s;
    if (!ref::state_from_task(q, gather(in, IDX3(names, "x", "y", "z")), gather(in, IDX3(names, "x_d", "y_d", "z_d")),
                              gather(in, IDX3(names, "x_dd", "y_dd", "z_dd")), s))
      return false;
    const ref::Forces f = ref::inverse_dynamics(q, s);
    scatter(out, IDX3(rd::inverse_dynamics_task_output_names, "Q1", "Q2", "Q3"), f.Q);
    scatter(out, IDX3(rd::inverse_dynamics_task_output_names, "lambda1", "lambda2", "lambda3"),
            Vec3(-f.tension / (2 * q.L_b)));
    return true;
  });
}

const bool registered = [] {
  register_inverse_kinematics();
  register_inverse_dynamics_task();
  return true;
}();

}  // namespace
}  // namespace bench::rotary_delta

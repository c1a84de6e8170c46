// The prismatic delta's kernels called out of line, as firmware and FFI call them: the emitted
// C ABI (generated/prismatic_delta/mechgen_prismatic_delta.cpp) beside the SymPy peer
// (bench/sympy: SymPy's cse + C99 printer on the same mechanics), each in its own translation
// unit. The inlined template rows (emitted, hand-written) are in bench_prismatic_delta.cpp.
#include "fixture.hpp"
#include "support/harness.hpp"
#include "support/registry.hpp"

#include <prismatic_delta/mechgen_prismatic_delta.h>
#include <sympy/prismatic_delta_sympy.h>

#include <array>

namespace bench::prismatic_delta {
namespace {

MECHGEN_BENCH_KERNEL(InverseKinematics, pd, inverse_kinematics, states);
MECHGEN_BENCH_KERNEL(ForwardKinematics, pd, forward_kinematics, states);
MECHGEN_BENCH_KERNEL(InverseDynamicsTask, pd, inverse_dynamics_task, states);

using R = Registry<Fixture>;

/// The C ABI's parameter array (MECHGEN_PRISMATIC_DELTA_PARAMS order) from the emitted defaults.
using ParamArray = std::array<double, MECHGEN_PRISMATIC_DELTA_N_PARAMS>;
ParamArray param_array(const Fixture& f) {
  const pd::Params<double>& p = f.emitted_d;
  return {p.s_B, p.s_P, p.l, p.PQ, p.m_cart, p.m_link, p.m_plat, p.g};
}

template <class K, class Function>
void add_c_abi(Function kernel) {
  R::template add<K, double>("emitted_c_abi", "mechgen_prismatic_delta_<kernel>_d (C ABI, out of line)", tol_exact,
                             param_array, [kernel](const ParamArray& p, const auto& in, auto& out) {
                               return kernel(p.data(), in.data(), out.data()) == MECHGEN_OK;
                             });
}

template <class K, class Function>
void add_sympy(Function kernel) {
  R::template add<K, double>("sympy", "bench/sympy: SymPy cse + C99 (out of line)", tol_double, param_array,
                             [kernel](const ParamArray& p, const auto& in, auto& out) {
                               kernel(p.data(), in.data(), out.data());
                               return true;
                             });
}

const bool registered = [] {
  add_c_abi<InverseKinematics>(mechgen_prismatic_delta_inverse_kinematics_d);
  add_sympy<InverseKinematics>(sympy_prismatic_delta_inverse_kinematics);
  add_c_abi<ForwardKinematics>(mechgen_prismatic_delta_forward_kinematics_d);
  add_c_abi<InverseDynamicsTask>(mechgen_prismatic_delta_inverse_dynamics_task_d);
  add_sympy<InverseDynamicsTask>(sympy_prismatic_delta_inverse_dynamics_task);
  return true;
}();

}  // namespace
}  // namespace bench::prismatic_delta

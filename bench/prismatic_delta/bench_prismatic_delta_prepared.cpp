// The prismatic delta's kernels in their prepared form: prepare_<kernel> once for the fixture's
// parameters (as the hand-written code makes its invariants once), then the kernel reading
// those values — through the template (inlined, as the hand-written code is) and through the C
// ABI's _prepared_d (out of line). The rows with Params are in bench_prismatic_delta.cpp and
// bench_prismatic_delta_peers.cpp.
#include "fixture.hpp"
#include "support/harness.hpp"
#include "support/registry.hpp"

#include <prismatic_delta/mechgen_prismatic_delta.h>

#include <array>
#include <vector>

namespace bench::prismatic_delta {
namespace {

MECHGEN_BENCH_KERNEL(InverseKinematics, pd, inverse_kinematics, states);
MECHGEN_BENCH_KERNEL(ForwardKinematics, pd, forward_kinematics, states);
MECHGEN_BENCH_KERNEL(InverseDynamicsTask, pd, inverse_dynamics_task, states);

using R = Registry<Fixture>;

/// The template's prepared form: `prepare(params, values)` once, `kernel(values, in, out)` per call.
template <class K, class Prepared, class Prepare, class Kernel>
void add_prepared(Prepare prepare, Kernel kernel) {
  R::template add<K, double>(
      "emitted_prepared", std::string("generated/prismatic_delta/") + K::emitted_file + ".hpp, prepared once", tol_exact,
      [prepare](const Fixture& f) {
        Prepared values{};
        if (prepare(f.emitted_d, values) != mechgen::Status::ok) values.fill(std::nan(""));  // every call then errs
        return values;
      },
      [kernel](const Prepared& values, const auto& in, auto& out) { return kernel(values, in, out) == mechgen::Status::ok; });
}

/// The C ABI's: _prepare_d once from the parameter array, _prepared_d per call.
template <class K, std::size_t N, class Prepare, class Kernel>
void add_prepared_c_abi(Prepare prepare, Kernel kernel) {
  using Values = std::array<double, N>;
  R::template add<K, double>(
      "emitted_prepared_c_abi", "mechgen_prismatic_delta_<kernel>_prepared_d (C ABI, out of line, prepared once)",
      tol_exact,
      [prepare](const Fixture& f) {
        const pd::Params<double>& p = f.emitted_d;
        const std::array<double, MECHGEN_PRISMATIC_DELTA_N_PARAMS> param = {p.s_B,    p.s_P,    p.l,      p.PQ,
                                                                           p.m_cart, p.m_link, p.m_plat, p.g};
        Values values{};
        if (prepare(param.data(), values.data()) != MECHGEN_OK) values.fill(std::nan(""));
        return values;
      },
      [kernel](const Values& values, const auto& in, auto& out) {
        return kernel(values.data(), in.data(), out.data()) == MECHGEN_OK;
      });
}

const bool registered = [] {
  add_prepared<InverseKinematics, pd::InverseKinematicsPrepared<double>>(
      [](const auto& p, auto& v) { return pd::prepare_inverse_kinematics(p, v); },
      [](const auto& v, const auto& in, auto& out) { return pd::inverse_kinematics(v, in, out); });
  add_prepared<ForwardKinematics, pd::ForwardKinematicsPrepared<double>>(
      [](const auto& p, auto& v) { return pd::prepare_forward_kinematics(p, v); },
      [](const auto& v, const auto& in, auto& out) { return pd::forward_kinematics(v, in, out); });
  add_prepared<InverseDynamicsTask, pd::InverseDynamicsTaskPrepared<double>>(
      [](const auto& p, auto& v) { return pd::prepare_inverse_dynamics_task(p, v); },
      [](const auto& v, const auto& in, auto& out) { return pd::inverse_dynamics_task(v, in, out); });
  add_prepared_c_abi<InverseKinematics, MECHGEN_PRISMATIC_DELTA_INVERSE_KINEMATICS_N_PREPARED>(
      mechgen_prismatic_delta_inverse_kinematics_prepare_d, mechgen_prismatic_delta_inverse_kinematics_prepared_d);
  add_prepared_c_abi<ForwardKinematics, MECHGEN_PRISMATIC_DELTA_FORWARD_KINEMATICS_N_PREPARED>(
      mechgen_prismatic_delta_forward_kinematics_prepare_d, mechgen_prismatic_delta_forward_kinematics_prepared_d);
  add_prepared_c_abi<InverseDynamicsTask, MECHGEN_PRISMATIC_DELTA_INVERSE_DYNAMICS_TASK_N_PREPARED>(
      mechgen_prismatic_delta_inverse_dynamics_task_prepare_d,
      mechgen_prismatic_delta_inverse_dynamics_task_prepared_d);
  return true;
}();

}  // namespace
}  // namespace bench::prismatic_delta

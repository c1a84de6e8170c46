// Benchmarks of the Gough–Stewart platform: the emitted inverse kinematics (double and float,
// each leg length +√ of its squared-length closure) side by side with the textbook hand-written
// closed form of bench/handwritten (the norm of each leg vector, R multiplied out once) and the
// reference (Eigen's rotation and norms, tests/reference), over the fixture's poses.
#include "fixture.hpp"
#include "support/harness.hpp"
#include "support/names.hpp"
#include "support/registry.hpp"

#include <array>
#include <cstddef>
#include <type_traits>

namespace bench::gough_stewart {
namespace {

MECHGEN_BENCH_KERNEL(InverseKinematics, gs, inverse_kinematics, states);

using R = Registry<Fixture>;

constexpr std::array<std::size_t, 6> POSE = {IDX(gs::inverse_kinematics_input_names, "x"),
                                             IDX(gs::inverse_kinematics_input_names, "y"),
                                             IDX(gs::inverse_kinematics_input_names, "z"),
                                             IDX(gs::inverse_kinematics_input_names, "yaw"),
                                             IDX(gs::inverse_kinematics_input_names, "pitch"),
                                             IDX(gs::inverse_kinematics_input_names, "roll")};
constexpr std::array<std::size_t, 6> LEGS = {IDX(gs::inverse_kinematics_output_names, "L1"),
                                             IDX(gs::inverse_kinematics_output_names, "L2"),
                                             IDX(gs::inverse_kinematics_output_names, "L3"),
                                             IDX(gs::inverse_kinematics_output_names, "L4"),
                                             IDX(gs::inverse_kinematics_output_names, "L5"),
                                             IDX(gs::inverse_kinematics_output_names, "L6")};

void register_inverse_kinematics() {
  R::add_emitted<InverseKinematics>();
  R::add_handwritten<InverseKinematics>("norm of each leg vector, R multiplied out once", [](const auto& k, const auto& in, auto& out) {
    using T = typename std::decay_t<decltype(out)>::value_type;
    T pose[6], L[6];
    for (int j = 0; j < 6; ++j) pose[j] = in[POSE[j]];
    hw::leg_lengths(k, pose, L);
    for (int j = 0; j < 6; ++j) out[LEGS[j]] = L[j];
    return true;
  });
  R::add_reference<InverseKinematics>("Eigen rotation, norms of the leg vectors", [](const ref::Params& q, const auto& in, auto& out) {
    ref::Vec6 pose;
    for (int j = 0; j < 6; ++j) pose[j] = in[POSE[j]];
    const ref::Vec6 L = ref::leg_lengths(q, pose);
    for (int j = 0; j < 6; ++j) out[LEGS[j]] = L[j];
    return true;
  });
}

const bool registered = [] {
  register_inverse_kinematics();
  return true;
}();

}  // namespace
}  // namespace bench::gough_stewart

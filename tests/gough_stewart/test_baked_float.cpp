// The Gough–Stewart kernels baked (`mechgen generate --bake`, generated at build time) and run in
// float, against the kernels with run-time parameters in double, on 200 random consistent
// states. Baking substitutes the model's exact values before optimising; a sum of radicals that
// cancels but that GiNaC does not see as zero ((3 + √3)√6 + (√3 − 3)√6 − 6√2) once became the
// divisor of a scale pulled out of a sum, the constant −3.8e78: finite in double, −inf in float,
// and every float dynamics kernel returned non_finite (generator/compile/dag.cpp).
#include <gough_stewart/gough_stewart.hpp>
#include <baked/gough_stewart/gough_stewart.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace {

namespace gs = mechgen::gough_stewart;
namespace baked = mechgen::gough_stewart_baked;
using mechgen::Status;

constexpr int kStates = 200;
// float against double: 2⁻²⁴ ≈ 6e-8 per operation, accumulated over a few thousand of them
constexpr double kTolerance = 1e-4;

using State = std::map<std::string, double>;

template <std::size_t N>
std::array<double, N> gather(const State& s, const char* const (&names)[N]) {
  std::array<double, N> a{};
  for (std::size_t k = 0; k < N; ++k) a[k] = s.at(names[k]);
  return a;
}

template <std::size_t N>
void scatter(State& s, const char* const (&names)[N], const std::array<double, N>& a) {
  for (std::size_t k = 0; k < N; ++k) s[names[k]] = a[k];
}

/// Consistent states from random task motions near home: legs, rates, accelerations by the
/// double kernels with run-time parameters, and the actuator forces of that motion.
std::vector<State> random_states() {
  const gs::Params<double> p;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> centre(-0.1, 0.1), angle(-0.3, 0.3), rate(-1, 1), acc(-10, 10);
  std::vector<State> states;
  while (states.size() < kStates) {
    State s;
    const char* const pose[] = {"x", "y", "z", "yaw", "pitch", "roll"};
    for (const char* name : pose) {
      const std::string n(name);
      const bool angular = n == "yaw" || n == "pitch" || n == "roll";
      s[n] = (n == "z" ? 0.8 : 0.0) + (angular ? angle(rng) : centre(rng));
      s[n + "_d"] = rate(rng);
      s[n + "_dd"] = acc(rng);
    }
    std::array<double, 6> legs{}, legs_d{}, legs_dd{};
    std::array<double, 12> forces{};
    if (gs::inverse_kinematics(p, gather(s, gs::inverse_kinematics_input_names), legs) != Status::ok) continue;
    scatter(s, gs::inverse_kinematics_output_names, legs);
    if (gs::inverse_velocity(p, gather(s, gs::inverse_velocity_input_names), legs_d) != Status::ok) continue;
    scatter(s, gs::inverse_velocity_output_names, legs_d);
    if (gs::inverse_acceleration(p, gather(s, gs::inverse_acceleration_input_names), legs_dd) != Status::ok) continue;
    scatter(s, gs::inverse_acceleration_output_names, legs_dd);
    if (gs::inverse_dynamics_task(p, gather(s, gs::inverse_dynamics_task_input_names), forces) != Status::ok) continue;
    scatter(s, gs::inverse_dynamics_task_output_names, forces);
    states.push_back(s);
  }
  return states;
}

const std::vector<State>& states() {
  static const std::vector<State> s = random_states();
  return s;
}

/// Every state through the baked float kernel and the double one: both ok, and the float
/// outputs within kTolerance of the double ones, relative to max(1, max |double output|).
template <std::size_t NI, std::size_t NO, class RunTime, class Baked>
void expect_baked_float_agrees(const char* const (&inputs)[NI], RunTime run_time, Baked baked_kernel) {
  const gs::Params<double> p;
  double worst = 0;
  for (const State& s : states()) {
    const std::array<double, NI> in = gather(s, inputs);
    std::array<float, NI> in_f{};
    for (std::size_t k = 0; k < NI; ++k) in_f[k] = static_cast<float>(in[k]);
    std::array<double, NO> want{};
    std::array<float, NO> got{};
    ASSERT_EQ(run_time(p, in, want), Status::ok);
    ASSERT_EQ(baked_kernel(in_f, got), Status::ok) << "the baked float kernel";
    double error = 0, scale = 1;
    for (std::size_t k = 0; k < NO; ++k) {
      error = std::max(error, std::fabs(static_cast<double>(got[k]) - want[k]));
      scale = std::max(scale, std::fabs(want[k]));
    }
    worst = std::max(worst, error / scale);
  }
  EXPECT_LE(worst, kTolerance);
  std::printf("worst relative difference %.3g\n", worst);
}

#define MECHGEN_EXPECT_BAKED(kernel)                                                                       \
  expect_baked_float_agrees<std::size(gs::kernel##_input_names), std::size(gs::kernel##_output_names)>( \
      gs::kernel##_input_names,                                                                          \
      [](const auto& p, const auto& in, auto& out) { return gs::kernel(p, in, out); },                   \
      [](const auto& in, auto& out) { return baked::kernel(in, out); })

TEST(GoughStewartBaked, InverseDynamicsInFloat) { MECHGEN_EXPECT_BAKED(inverse_dynamics); }
TEST(GoughStewartBaked, InverseDynamicsTaskInFloat) { MECHGEN_EXPECT_BAKED(inverse_dynamics_task); }
TEST(GoughStewartBaked, InverseDynamicsJointInFloat) { MECHGEN_EXPECT_BAKED(inverse_dynamics_joint); }
TEST(GoughStewartBaked, MassMatrixInFloat) { MECHGEN_EXPECT_BAKED(mass_matrix); }
TEST(GoughStewartBaked, ForwardDynamicsInFloat) { MECHGEN_EXPECT_BAKED(forward_dynamics); }
TEST(GoughStewartBaked, ForwardDynamicsJointInFloat) { MECHGEN_EXPECT_BAKED(forward_dynamics_joint); }
TEST(GoughStewartBaked, RodTensionInFloat) { MECHGEN_EXPECT_BAKED(rod_tension); }
TEST(GoughStewartBaked, PowerInFloat) { MECHGEN_EXPECT_BAKED(power); }

}  // namespace

// The rotary delta's benchmark fixture: the parameters of every variant, set from the emitted
// Params<double> defaults (the model file's values), and batch_size seeded random consistent
// states of the workspace (drawn in the task space, joints from the reference). Built once.
#pragma once

#include "rotary_delta_handwritten.hpp"
#include "rotary_delta_reference.hpp"
#include "support/harness.hpp"
#include "support/random.hpp"

#include <rotary_delta/rotary_delta.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace bench::rotary_delta {

namespace rd = ::mechgen::rotary_delta;
namespace ref = ::reference::rotary_delta;
namespace hw = ::handwritten::rotary_delta;

class Fixture {
 public:
  static constexpr const char* model = "rotary_delta";

  // The workspace drawn: platform centre in a cylinder of radius 0.25 m for z in [−0.95, −0.6] m;
  // task rates up to 1 m/s and accelerations up to 10 m/s² per axis (a pick-and-place cycle).
  static constexpr double radius = 0.25, z_low = -0.95, z_high = -0.6;  ///< [m]
  static constexpr double max_rate = 1.0, max_acceleration = 10.0;     ///< [m/s], [m/s²]

  static const Fixture& instance() {
    static const Fixture fixture;
    return fixture;
  }

  rd::Params<double> emitted_d;
  rd::Params<float> emitted_f;
  ref::Params reference;
  hw::Invariants<double> hand_d;
  hw::Invariants<float> hand_f;
  std::vector<ref::State> states;

  /// A named coordinate, rate or acceleration ("th2", "x_d", "z_dd") of a state.
  static double value(const ref::State& s, std::string_view name) {
    int order = 0;
    if (name.size() > 3 && name.substr(name.size() - 3) == "_dd") order = 2, name.remove_suffix(3);
    else if (name.size() > 2 && name.substr(name.size() - 2) == "_d") order = 1, name.remove_suffix(2);
    const ref::Vec3* th[3] = {&s.th, &s.thd, &s.thdd};
    const ref::Vec3* p[3] = {&s.p, &s.pd, &s.pdd};
    if (name == "th1" || name == "th2" || name == "th3") return static_cast<double>((*th[order])[name[2] - '1']);
    if (name == "x") return static_cast<double>((*p[order])[0]);
    if (name == "y") return static_cast<double>((*p[order])[1]);
    if (name == "z") return static_cast<double>((*p[order])[2]);
    throw std::invalid_argument("fixture: no value named " + std::string(name));
  }

  /// The input array of a kernel (its `<kernel>_input_names`) for a state.
  template <class T, std::size_t N>
  static std::array<T, N> inputs(const char* const (&names)[N], const ref::State& s) {
    std::array<T, N> in{};
    for (std::size_t j = 0; j < N; ++j) in[j] = static_cast<T>(value(s, names[j]));
    return in;
  }

 private:
  template <class T>
  static hw::Params<T> hand_params(const rd::Params<T>& p) {
    hw::Params<T> h;
    h.R_b = p.R_b, h.r_p = p.r_p, h.L_a = p.L_a, h.L_b = p.L_b;
    return h;
  }
  static ref::Params reference_params(const rd::Params<double>& p) {
    ref::Params r;
    r.R_b = p.R_b, r.r_p = p.r_p, r.L_a = p.L_a, r.L_b = p.L_b, r.m_a = p.m_a, r.d_a = p.d_a, r.I_a = p.I_a;
    r.m_f = p.m_f, r.m_p = p.m_p, r.g = p.g;
    return r;
  }

  Fixture()
      : reference(reference_params(emitted_d)),
        hand_d(hw::make_invariants(hand_params(emitted_d))),
        hand_f(hw::make_invariants(hand_params(emitted_f))) {
    Random random(seed);
    constexpr double pi = 3.14159265358979323846;
    while (states.size() < batch_size) {
      const double r = radius * std::sqrt(random.uniform(0, 1)), phi = random.uniform(0, 2 * pi);
      const ref::Vec3 p(r * std::cos(phi), r * std::sin(phi), random.uniform(z_low, z_high));
      ref::Vec3 pd, pdd;
      for (int k = 0; k < 3; ++k) pd[k] = random.uniform(-max_rate, max_rate);
      for (int k = 0; k < 3; ++k) pdd[k] = random.uniform(-max_acceleration, max_acceleration);
      ref::State s;
      if (ref::state_from_task(reference, p, pd, pdd, s)) states.push_back(s);
    }
  }
};

}  // namespace bench::rotary_delta

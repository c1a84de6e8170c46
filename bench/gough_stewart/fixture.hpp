// The Gough–Stewart platform's benchmark fixture: the parameters of every variant, set from the
// emitted Params<double> defaults (the model file's values), and batch_size seeded random poses
// around home with rates and accelerations (drawn in the task space). Built once.
#pragma once

#include "gough_stewart_handwritten.hpp"
#include "gough_stewart_reference.hpp"
#include "support/harness.hpp"
#include "support/random.hpp"

#include <gough_stewart/gough_stewart.hpp>

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace bench::gough_stewart {

namespace gs = ::mechgen::gough_stewart;
namespace ref = ::reference::gough_stewart;
namespace hw = ::handwritten::gough_stewart;

class Fixture {
 public:
  static constexpr const char* model = "gough_stewart";

  // The workspace drawn: the centre within ±0.1 m of home, the angles within ±0.3 rad; task
  // rates up to 1 m/s (rad/s), accelerations up to 10 m/s² (rad/s²).
  static constexpr double offset = 0.1, angle = 0.3, max_rate = 1.0, max_acceleration = 10.0;

  static const Fixture& instance() {
    static const Fixture fixture;
    return fixture;
  }

  gs::Params<double> emitted_d;
  gs::Params<float> emitted_f;
  ref::Params reference;
  hw::Invariants<double> hand_d;
  hw::Invariants<float> hand_f;
  std::vector<ref::Motion> states;

  /// A named task coordinate, rate or acceleration ("x", "yaw_d", "z_dd") of a state.
  static double value(const ref::Motion& m, std::string_view name) {
    int order = 0;
    if (name.size() > 3 && name.substr(name.size() - 3) == "_dd") order = 2, name.remove_suffix(3);
    else if (name.size() > 2 && name.substr(name.size() - 2) == "_d") order = 1, name.remove_suffix(2);
    const ref::Vec6* v[3] = {&m.pose, &m.rate, &m.acc};
    const char* const names[6] = {"x", "y", "z", "yaw", "pitch", "roll"};
    for (int k = 0; k < 6; ++k)
      if (name == names[k]) return (*v[order])[k];
    throw std::invalid_argument("fixture: no value named " + std::string(name));
  }

  /// The input array of a kernel (its `<kernel>_input_names`) for a state.
  template <class T, std::size_t N>
  static std::array<T, N> inputs(const char* const (&names)[N], const ref::Motion& m) {
    std::array<T, N> in{};
    for (std::size_t j = 0; j < N; ++j) in[j] = static_cast<T>(value(m, names[j]));
    return in;
  }

 private:
  template <class T>
  static hw::Params<T> hand_params(const gs::Params<T>& p) {
    hw::Params<T> h;
    h.R_b = p.R_b, h.r_p = p.r_p;
    return h;
  }
  static ref::Params reference_params(const gs::Params<double>& p) {
    ref::Params r;
    r.R_b = p.R_b, r.r_p = p.r_p, r.m_p = p.m_p, r.I_pxy = p.I_pxy, r.I_pz = p.I_pz, r.m_leg = p.m_leg, r.g = p.g;
    return r;
  }

  Fixture()
      : reference(reference_params(emitted_d)),
        hand_d(hw::make_invariants(hand_params(emitted_d))),
        hand_f(hw::make_invariants(hand_params(emitted_f))) {
    Random random(seed);
    while (states.size() < batch_size) {
      ref::Motion m;
      m.pose = ref::home();
      for (int k = 0; k < 3; ++k) m.pose[k] += random.uniform(-offset, offset);
      for (int k = 3; k < 6; ++k) m.pose[k] += random.uniform(-angle, angle);
      for (int k = 0; k < 6; ++k) m.rate[k] = random.uniform(-max_rate, max_rate);
      for (int k = 0; k < 6; ++k) m.acc[k] = random.uniform(-max_acceleration, max_acceleration);
      states.push_back(m);
    }
  }
};

}  // namespace bench::gough_stewart

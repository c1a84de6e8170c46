// The prismatic delta's benchmark fixture (Pinocchio's ModelFixture pattern: the fixed model
// apart from the drawn data): the parameters of every variant, all set from the emitted
// Params<double> defaults (the model file's values) so that every variant computes the same
// mechanism, and batch_size seeded random consistent states of the Kossel-sized workspace.
// Built once, on first use, and shared by every benchmark of the model.
#pragma once

#include "numeric_model.hpp"
#include "prismatic_delta_handwritten.hpp"
#include "prismatic_delta_reference.hpp"
#include "support/harness.hpp"
#include "support/random.hpp"

#include <generic/numeric_mechanism.hpp>
#include <prismatic_delta/prismatic_delta.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace bench::prismatic_delta {

namespace pd = ::mechgen::prismatic_delta;
namespace ref = ::reference::prismatic_delta;
namespace hw = ::handwritten::prismatic_delta;

using Generic = generic_numeric::Mechanism<NumericModel>;

class Fixture {
 public:
  static constexpr const char* model = "prismatic_delta";

  // The workspace drawn: platform centre in a cylinder of radius 80 mm (a Kossel's printable
  // disc) for z in [0, 250] mm; task rates up to 300 mm/s and accelerations up to 5 m/s² per axis.
  static constexpr double radius = 0.080;                   ///< [m]
  static constexpr double z_low = 0.0, z_high = 0.250;      ///< [m]
  static constexpr double max_rate = 0.3;                   ///< [m/s] per axis
  static constexpr double max_acceleration = 5.0;          ///< [m/s²] per axis
  static constexpr double warm_start_dt = 1e-3;            ///< [s] warm start = x − ẋ dt (1 kHz loop)
  static constexpr double closure_offset = 1e-3;           ///< [m] closure inputs off the manifold

  static const Fixture& instance() {
    static const Fixture fixture;
    return fixture;
  }

  pd::Params<double> emitted_d;
  pd::Params<float> emitted_f;
  ref::Params reference;
  hw::Invariants<double> hand_d;
  hw::Invariants<float> hand_f;
  Generic generic;

  std::vector<ref::State> states;     ///< consistent states (task motion drawn, joints by eqs. 6–8)
  std::vector<ref::State> perturbed;  ///< the same with every coordinate moved by ±closure_offset

  /// A named coordinate, rate or acceleration ("q2", "x_d", "z_dd") of a state.
  static double value(const ref::State& s, std::string_view name) {
    int order = 0;
    if (name.size() > 3 && name.substr(name.size() - 3) == "_dd") order = 2, name.remove_suffix(3);
    else if (name.size() > 2 && name.substr(name.size() - 2) == "_d") order = 1, name.remove_suffix(2);
    const ref::Vec3* q[3] = {&s.q, &s.qd, &s.qdd};
    const ref::Vec3* x[3] = {&s.x, &s.xd, &s.xdd};
    if (name == "q1" || name == "q2" || name == "q3") return (*q[order])[name[1] - '1'];
    if (name == "x") return (*x[order])[0];
    if (name == "y") return (*x[order])[1];
    if (name == "z") return (*x[order])[2];
    // the forward dynamics' inputs: the actuator forces of the state's own motion (eq. 14)
    if (name == "Q1" || name == "Q2" || name == "Q3") return ref::inverse_dynamics_eq14(instance().reference, s).Q[name[1] - '1'];
    throw std::invalid_argument("fixture: no value named " + std::string(name));
  }

  /// The input array of a kernel (its `<kernel>_input_names`) for state i.
  template <class T, std::size_t N>
  static std::array<T, N> inputs(const char* const (&names)[N], const ref::State& s) {
    std::array<T, N> in{};
    for (std::size_t j = 0; j < N; ++j) in[j] = static_cast<T>(value(s, names[j]));
    return in;
  }

  /// The previous pose of a 1 kHz loop, to first order: x − ẋ dt.
  template <class T>
  static std::array<T, 3> warm_start(const ref::State& s) {
    const ref::Vec3 w = s.x - warm_start_dt * s.xd;
    return {static_cast<T>(w[0]), static_cast<T>(w[1]), static_cast<T>(w[2])};
  }

 private:
  static hw::Params<double> hand_params(const pd::Params<double>& p) {
    hw::Params<double> h;
    h.s_B = p.s_B, h.s_P = p.s_P, h.l = p.l, h.m_cart = p.m_cart, h.m_link = p.m_link, h.m_plat = p.m_plat;
    h.g = p.g;
    return h;
  }
  static hw::Params<float> hand_params(const pd::Params<float>& p) {
    hw::Params<float> h;
    h.s_B = p.s_B, h.s_P = p.s_P, h.l = p.l, h.m_cart = p.m_cart, h.m_link = p.m_link, h.m_plat = p.m_plat;
    h.g = p.g;
    return h;
  }
  static ref::Params reference_params(const pd::Params<double>& p) {
    ref::Params r;
    r.s_B = p.s_B, r.s_P = p.s_P, r.l = p.l, r.PQ = p.PQ, r.m_cart = p.m_cart, r.m_link = p.m_link;
    r.m_plat = p.m_plat, r.g = p.g;
    return r;
  }

  Fixture()
      : reference(reference_params(emitted_d)),
        hand_d(hw::make_invariants(hand_params(emitted_d))),
        hand_f(hw::make_invariants(hand_params(emitted_f))),
        generic(NumericModel(emitted_d.s_B, emitted_d.s_P, emitted_d.l, emitted_d.m_cart, emitted_d.m_link,
                             emitted_d.m_plat, emitted_d.g),
                generic_numeric::Settings{}) {
    Random random(seed);
    constexpr double pi = 3.14159265358979323846;
    while (states.size() < batch_size) {
      const double r = radius * std::sqrt(random.uniform(0, 1)), phi = random.uniform(0, 2 * pi);
      const ref::Vec3 x(r * std::cos(phi), r * std::sin(phi), random.uniform(z_low, z_high));
      ref::Vec3 xd, xdd;
      for (int k = 0; k < 3; ++k) xd[k] = random.uniform(-max_rate, max_rate);
      for (int k = 0; k < 3; ++k) xdd[k] = random.uniform(-max_acceleration, max_acceleration);
      ref::State s;
      if (!ref::state_from_task(reference, x, xd, xdd, s)) continue;
      states.push_back(s);
      ref::State off = s;
      for (int k = 0; k < 3; ++k) off.q[k] += random.uniform(-closure_offset, closure_offset);
      for (int k = 0; k < 3; ++k) off.x[k] += random.uniform(-closure_offset, closure_offset);
      perturbed.push_back(off);
    }
  }
};

}  // namespace bench::prismatic_delta

// The CaPaMan's benchmark fixture (Pinocchio's ModelFixture pattern): the parameters of every
// variant, all set from the emitted Params<double> defaults (the model file's values, §4 of
// paper 002), and batch_size seeded random consistent states around the paper's example motion.
// Built once, on first use, and shared by every benchmark of the model.
#pragma once

#include "capaman_handwritten.hpp"
#include "capaman_reference.hpp"
#include "numeric_model.hpp"
#include "support/harness.hpp"
#include "support/random.hpp"

#include <generic/numeric_mechanism.hpp>
#include <capaman/capaman.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace bench::capaman {

namespace cm = ::mechgen::capaman;
namespace ref = ::reference::capaman;
namespace hw = ::handwritten::capaman;

using Generic = generic_numeric::Mechanism<NumericModel>;

class Fixture {
 public:
  static constexpr const char* model = "capaman";

  // The states drawn: crank angles in the paper's range (eq. 2 moves them from 60° to 120°), each
  // independently; rates up to 3 rad/s and accelerations up to 30 rad/s² (the example's cubic law
  // peaks near 3.1 rad/s and 25 rad/s²).
  static constexpr double alpha_low = 60.0 * 3.14159265358979323846 / 180;   ///< [rad]
  static constexpr double alpha_high = 120.0 * 3.14159265358979323846 / 180;  ///< [rad]
  static constexpr double max_rate = 3.0;                                     ///< [rad/s]
  static constexpr double max_acceleration = 30.0;                            ///< [rad/s²]
  static constexpr double warm_start_dt = 1e-3;   ///< [s] warm start = pose − (pose rate) dt
  static constexpr double closure_offset = 1e-3;  ///< [m, rad] closure inputs off the manifold

  static const Fixture& instance() {
    static const Fixture fixture;
    return fixture;
  }

  cm::Params<double> emitted_d;
  cm::Params<float> emitted_f;
  ref::Params reference;
  hw::Invariants<double> hand_d;
  hw::Invariants<float> hand_f;
  Generic generic;

  std::vector<ref::State> states;     ///< consistent states (joint motion drawn, the rest by the reference)
  std::vector<ref::State> perturbed;  ///< the same with every coordinate moved by ±closure_offset

  /// A named coordinate, rate or acceleration ("alpha2", "yaw_d", "s3_dd") of a state.
  static double value(const ref::State& s, std::string_view name) {
    int order = 0;
    if (name.size() > 3 && name.substr(name.size() - 3) == "_dd") order = 2, name.remove_suffix(3);
    else if (name.size() > 2 && name.substr(name.size() - 2) == "_d") order = 1, name.remove_suffix(2);
    const ref::Vec3* alpha[3] = {&s.alpha, &s.alpha_d, &s.alpha_dd};
    const ref::Vec3* H[3] = {&s.pose.H, &s.rates.v, &s.acc.a};
    const ref::Vec3* angles[3] = {&s.pose.angles, &s.rates.angles_d, &s.acc.angles_dd};
    const ref::Vec3* slides[3] = {&s.pose.s, &s.rates.s_d, &s.acc.s_dd};
    if (name.size() == 6 && name.substr(0, 5) == "alpha") return (*alpha[order])[name[5] - '1'];
    if (name == "x" || name == "y" || name == "z") return (*H[order])[name[0] - 'x'];
    if (name == "yaw") return (*angles[order])[0];
    if (name == "pitch") return (*angles[order])[1];
    if (name == "roll") return (*angles[order])[2];
    if (name == "s1" || name == "s2" || name == "s3") return (*slides[order])[name[1] - '1'];
    if (name == "Q1" || name == "Q2" || name == "Q3") {  // the forward dynamics' inputs: the state's own torques
      ref::Torques t;
      if (!ref::inverse_dynamics(instance().reference, s, t)) throw std::runtime_error("fixture: a singular state");
      return t.Q[name[1] - '1'];
    }
    throw std::invalid_argument("fixture: no value named " + std::string(name));
  }

  /// The input array of a kernel (its `<kernel>_input_names`) for a state.
  template <class T, std::size_t N>
  static std::array<T, N> inputs(const char* const (&names)[N], const ref::State& s) {
    std::array<T, N> in{};
    for (std::size_t j = 0; j < N; ++j) in[j] = static_cast<T>(value(s, names[j]));
    return in;
  }

  /// The previous pose of a 1 kHz loop, to first order: x y z yaw pitch roll s1 s2 s3 − (rates) dt.
  template <class T>
  static std::array<T, 9> warm_start(const ref::State& s) {
    const ref::Vec9 pose = ref::pose_vector(s.pose);
    ref::Vec9 rates;
    rates << s.rates.v, s.rates.angles_d, s.rates.s_d;
    std::array<T, 9> w{};
    for (int j = 0; j < 9; ++j) w[j] = static_cast<T>(pose[j] - warm_start_dt * rates[j]);
    return w;
  }

 private:
  template <class T>
  static hw::Params<T> hand_params(const cm::Params<T>& p) {
    hw::Params<T> h;
    h.b = p.b, h.h = p.h, h.r_p = p.r_p, h.r_b = p.r_b;
    return h;
  }
  static ref::Params reference_params(const cm::Params<double>& p) {
    ref::Params r;
    r.b = p.b, r.h = p.h, r.c = p.c, r.r_p = p.r_p, r.r_b = p.r_b, r.m = p.m, r.m_b = p.m_b, r.m_d = p.m_d;
    r.m_c = p.m_c, r.I_Gb = p.I_Gb, r.I_Gd = p.I_Gd, r.g = p.g;
    r.I_pxx = r.I_pyy = p.m * p.r_p * p.r_p / 4;  // the model file's disc
    r.I_pzz = p.m * p.r_p * p.r_p / 2;
    return r;
  }

  Fixture()
      : reference(reference_params(emitted_d)),
        hand_d(hw::make_invariants(hand_params(emitted_d))),
        hand_f(hw::make_invariants(hand_params(emitted_f))),
        generic(NumericModel(emitted_d.b, emitted_d.h, emitted_d.c, emitted_d.r_p, emitted_d.r_b, emitted_d.m,
                             emitted_d.m_b, emitted_d.m_d, emitted_d.m_c, emitted_d.I_Gb, emitted_d.I_Gd, emitted_d.g),
                generic_numeric::Settings{1e-6, 1e-4, 30, 1e-11}) {  // the model file's cap and tolerance
    Random random(seed + 2);
    int attempts = 0;
    while (states.size() < batch_size && ++attempts < 100 * static_cast<int>(batch_size)) {
      ref::Vec3 alpha, alpha_d, alpha_dd;
      for (int k = 0; k < 3; ++k) alpha[k] = random.uniform(alpha_low, alpha_high);
      for (int k = 0; k < 3; ++k) alpha_d[k] = random.uniform(-max_rate, max_rate);
      for (int k = 0; k < 3; ++k) alpha_dd[k] = random.uniform(-max_acceleration, max_acceleration);
      ref::State s;
      if (!ref::state_from_joint(reference, alpha, alpha_d, alpha_dd, s)) continue;
      states.push_back(s);
      ref::State off = s;
      for (int k = 0; k < 3; ++k) {
        off.alpha[k] += random.uniform(-closure_offset, closure_offset);
        off.pose.H[k] += random.uniform(-closure_offset, closure_offset);
        off.pose.angles[k] += random.uniform(-closure_offset, closure_offset);
        off.pose.s[k] += random.uniform(-closure_offset, closure_offset);
      }
      perturbed.push_back(off);
    }
  }
};

}  // namespace bench::capaman

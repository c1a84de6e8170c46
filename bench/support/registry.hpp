// What every model's benchmark file shares: kernel tags (inputs from the fixture, the emitted
// call), the per-kernel data built once (inputs in double and float, the emitted double kernel's
// outputs as the expected values), and the registration of each variant through the harness.
//
// A Fixture provides: `static constexpr const char* model`, `static const Fixture& instance()`,
// `states` (and `perturbed`, for the closure), `emitted_d`, `emitted_f` (the emitted Params),
// `static std::array<T, N> inputs<T>(names, state)`, `static std::array<T, W> warm_start<T>(state)`,
// and, for the variants it registers, `reference`, `generic`, `hand_d`, `hand_f`.
#pragma once

#include "harness.hpp"
#include "names.hpp"

#include <mechgen/status.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <type_traits>
#include <vector>

namespace bench {

// Agreement with the emitted double kernel required before a timing counts (norm-wise relative).
inline constexpr double tol_exact = 0.0;     ///< the emitted double kernel itself
inline constexpr double tol_double = 1e-9;   ///< other double code: rounding only
inline constexpr double tol_generic = 1e-6;  ///< finite differences (steps of generic_numeric::Settings)
inline constexpr double tol_float = 1e-3;    ///< float kernels on float-rounded inputs

/// A kernel's inputs plus a warm start (the previous pose) for the Newton overloads.
template <class T, std::size_t N, std::size_t W>
struct WarmInput {
  std::array<T, N> in;
  std::array<T, W> warm;
};

/// A kernel tag: `name`, the emitted header, the inputs of state i, the emitted call.
/// `source` is the fixture's vector of states the inputs come from (`states` or `perturbed`).
#define MECHGEN_BENCH_KERNEL(Tag, ns, kernel, source)                                              \
  struct Tag {                                                                                     \
    static constexpr const char* name = #kernel;                                                   \
    static constexpr const char* emitted_file = #kernel;                                           \
    static constexpr std::size_t outputs = ns::kernel##_output_count;                              \
    template <class T>                                                                             \
    using In = std::array<T, ns::kernel##_input_count>;                                            \
    template <class T, class F>                                                                    \
    static In<T> input(const F& f, std::size_t i) {                                                \
      return F::template inputs<T>(ns::kernel##_input_names, f.source[i]);                         \
    }                                                                                              \
    template <class T>                                                                             \
    static bool emitted(const ns::Params<T>& p, const In<T>& in, std::array<T, outputs>& out) {    \
      return ns::kernel(p, in, out) == ::mechgen::Status::ok;                                      \
    }                                                                                              \
  }

/// The same kernel started from the fixture's warm start (`<kernel>_warm`).
#define MECHGEN_BENCH_WARM_KERNEL(Tag, ns, kernel, warm_width)                                     \
  struct Tag {                                                                                     \
    static constexpr const char* name = #kernel "_warm";                                           \
    static constexpr const char* emitted_file = #kernel;                                           \
    static constexpr std::size_t outputs = ns::kernel##_output_count;                              \
    template <class T>                                                                             \
    using In = ::bench::WarmInput<T, ns::kernel##_input_count, warm_width>;                        \
    template <class T, class F>                                                                    \
    static In<T> input(const F& f, std::size_t i) {                                                \
      return {F::template inputs<T>(ns::kernel##_input_names, f.states[i]),                        \
              F::template warm_start<T>(f.states[i])};                                             \
    }                                                                                              \
    template <class T>                                                                             \
    static bool emitted(const ns::Params<T>& p, const In<T>& in, std::array<T, outputs>& out) {    \
      return ns::kernel(p, in.in, in.warm, out) == ::mechgen::Status::ok;                          \
    }                                                                                              \
  }

template <class Fixture>
class Registry {
 public:
  /// Inputs (double and float) and the emitted double kernel's outputs, built once per kernel.
  template <class K>
  struct Data {
    std::vector<typename K::template In<double>> in_d;
    std::vector<typename K::template In<float>> in_f;
    std::vector<std::array<double, K::outputs>> expected;

    static const Data& get() {
      static const Data data = [] {
        const Fixture& f = Fixture::instance();
        Data d;
        for (std::size_t i = 0; i < f.states.size(); ++i) {
          d.in_d.push_back(K::template input<double>(f, i));
          d.in_f.push_back(K::template input<float>(f, i));
          std::array<double, K::outputs> out;
          if (!K::emitted(f.emitted_d, d.in_d.back(), out)) out.fill(std::nan(""));  // every other variant errs
          d.expected.push_back(out);
        }
        return d;
      }();
      return data;
    }
  };

  /// Registers one variant: `get(fixture)` gives the context (copied, then kept opaque by the
  /// harness), `call(context, in, out) -> bool` the work of one call.
  template <class K, class T, class Get, class Call>
  static void add(const char* variant, const std::string& what, double tolerance, Get get, Call call) {
    add_benchmark(Fixture::model, K::name, variant, what, [=](benchmark::State& state) {
      const Fixture& f = Fixture::instance();
      const Data<K>& d = Data<K>::get();
      if constexpr (std::is_same_v<T, float>)
        time_batch<float>(state, get(f), d.in_f, d.expected, tolerance, call);
      else
        time_batch<double>(state, get(f), d.in_d, d.expected, tolerance, call);
    });
  }

  /// The emitted kernel in double and in float.
  template <class K>
  static void add_emitted() {
    const std::string what = std::string("generated/") + Fixture::model + "/" + K::emitted_file + ".hpp";
    add<K, double>("emitted_double", what, tol_exact, [](const Fixture& f) { return f.emitted_d; },
                   [](const auto& p, const auto& in, auto& out) { return K::emitted(p, in, out); });
    add<K, float>("emitted_float", what, tol_float, [](const Fixture& f) { return f.emitted_f; },
                  [](const auto& p, const auto& in, auto& out) { return K::emitted(p, in, out); });
  }

  template <class K, class Call>
  static void add_reference(const std::string& what, Call call) {
    add<K, double>("reference", what, tol_double, [](const Fixture& f) { return f.reference; }, call);
  }

  template <class K, class Call>
  static void add_generic(const std::string& what, Call call, double tolerance = tol_generic) {
    add<K, double>("generic_numeric", what, tolerance, [](const Fixture& f) { return f.generic; }, call);
  }

  /// The hand-written closed form in double and in float (one generic lambda for both).
  template <class K, class Call>
  static void add_handwritten(const std::string& what, Call call) {
    add<K, double>("handwritten_double", what, tol_double, [](const Fixture& f) { return f.hand_d; }, call);
    add<K, float>("handwritten_float", what, tol_float, [](const Fixture& f) { return f.hand_f; }, call);
  }
};

}  // namespace bench

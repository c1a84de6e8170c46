// check_: every kernel of every model compiled into mechgen (from generated/) agrees with
// its symbolic expressions evaluated by GiNaC, at seeded random consistent states, in double
// to 1e-10 relative; the float kernels stay within a bound measured here and asserted.
#include "../../generator/cli/cli.hpp"
#include "emit/emitter.hpp"
#include "evaluate/evaluate.hpp"
#include "load/loader.hpp"
#include "evaluate/sampling.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

// 1000 states in Release (the accuracy the README states); the sanitizer build, whose purpose here is
// memory and undefined-behaviour errors along every kernel, walks the GiNaC trees of fewer of them.
#ifndef MECHGEN_SYMBOLIC_STATES
#define MECHGEN_SYMBOLIC_STATES 1000
#endif
constexpr size_t symbolic_states = MECHGEN_SYMBOLIC_STATES;

namespace {

double relative_difference(const std::vector<double>& a, const std::vector<double>& b, double floor = 1e-300) {
  double scale = floor, worst = 0;
  for (double v : b) scale = std::max(scale, std::fabs(v));
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::fabs(a[i] - b[i]));
  return worst / scale;
}

/// The scale of the power P = Σ Q_i q̇_i that bounds its rounding: Σ |Q_i q̇_i|. P itself can
/// be any fraction of it (the terms cancel where the actuators brake one another), so that
/// the error relative to |P| measures the state, not the kernel. `dynamics` evaluates the
/// inverse dynamics symbolically.
double power_scale(const mechgen::Derivation& d, const mechgen::Kernel& power, const mechgen::SymbolicEvaluator& dynamics,
                   const std::vector<double>& parameters, const std::vector<double>& in) {
  std::vector<double> q;
  EXPECT_EQ(dynamics(parameters, in, q), mechgen::Status::ok);
  if (q.size() < d.q_ind.size()) return 1e-300;
  double sum = 0;
  for (size_t i = 0; i < d.q_ind.size(); ++i)
    for (size_t k = 0; k < power.inputs.size(); ++k)
      if (power.inputs[k].name == d.q_ind[i].get_name() + "_d") sum += std::fabs(q[i] * in[k]);
  return sum;
}

/// The inverse dynamics of a model with a power kernel, whose inputs must be the power's.
const mechgen::Kernel* dynamics_of_power(const mechgen::Derivation& d, const mechgen::Kernel& power) {
  const mechgen::Kernel* dynamics = mechgen::find_kernel(d, "inverse_dynamics");
  EXPECT_NE(dynamics, nullptr);
  if (dynamics == nullptr) return nullptr;
  EXPECT_EQ(dynamics->inputs.size(), power.inputs.size()) << "power and inverse_dynamics take one state";
  for (size_t k = 0; k < power.inputs.size() && k < dynamics->inputs.size(); ++k)
    EXPECT_EQ(dynamics->inputs[k].name, power.inputs[k].name);
  return dynamics;
}

/// One test per built-in model, so that ctest runs the models side by side.
class GeneratedVsSymbolic : public ::testing::TestWithParam<const mechgen_model_info*> {};

std::string model_name(const ::testing::TestParamInfo<const mechgen_model_info*>& info) { return info.param->name; }

/// The nodes of an expression tree, shared subtrees counted each time (as GiNaC evaluates them).
size_t tree_size(const GiNaC::ex& e) {
  size_t n = 1;
  for (size_t i = 0; i < e.nops(); ++i) n += tree_size(e.op(i));
  return n;
}

/// The size of every symbolic kernel of a derivation: what one state costs GiNaC to evaluate.
size_t symbolic_size(const mechgen::Derivation& d) {
  size_t n = 0;
  auto add = [&](const mechgen::Kernel& k) {
    for (const mechgen::Binding& b : k.bindings) n += tree_size(b.value);
    for (const mechgen::Variable& out : k.outputs) n += tree_size(out.value);
  };
  for (const mechgen::Kernel& k : d.kernels) {
    add(k);
    for (const mechgen::Kernel& step : k.step) add(step);
  }
  return n;
}

/// Symbolic nodes evaluated per model at most (states × size): the models up to the rotary delta's size (1.6e5 nodes) get
/// every state; a larger one (the Gough–Stewart platform: its forward dynamics alone is 386 000
/// operations before optimisation) proportionally fewer, at least 50, so that the test takes
/// seconds; its kernels are compared with its independent reference on 500 states each.
constexpr double symbolic_node_budget = 2.0e8;

TEST(GeneratedVsSymbolicModels, SomeModelsAreBuiltIn) { EXPECT_FALSE(mechgen::cli::builtin_models().empty()); }

TEST_P(GeneratedVsSymbolic, EveryKernelAgreesWithGinac) {
  {
    const mechgen_model_info* info = GetParam();
    const mechgen::Model model =
        mechgen::load_model(std::string(MECHGEN_SOURCE_DIR) + "/models/" + info->name + ".yaml");
    ASSERT_EQ(mechgen::content_hash(model.file_content), info->model_hash)
        << info->name << ": generated/ is stale; regenerate";
    const mechgen::Derivation d = mechgen::derive(model);
    const std::vector<double> parameters = mechgen::default_parameters(model);
    const std::vector<float> parameters_f(parameters.begin(), parameters.end());
    const std::vector<double> parameters_rounded(parameters_f.begin(), parameters_f.end());
    std::mt19937_64 rng(2026);
    const size_t size = symbolic_size(d);
    const size_t state_count = std::max<size_t>(
        50, std::min<size_t>(symbolic_states, static_cast<size_t>(symbolic_node_budget / static_cast<double>(size))));
    std::printf("%s: %zu symbolic nodes, %zu states\n", info->name, size, state_count);
    std::vector<mechgen::State> states;
    const mechgen::KernelEvaluator sampler = mechgen::symbolic_kernels(model, parameters);
    while (states.size() < state_count) {
      mechgen::State s;
      if (mechgen::sample_state(d, parameters, rng, s, mechgen::default_spread, sampler)) states.push_back(s);
    }
    for (int k = 0; k < info->n_kernels; ++k) {
      const mechgen_kernel_info& kernel = info->kernels[k];
      const mechgen::Kernel* symbolic = mechgen::find_kernel(d, kernel.name);
      ASSERT_NE(symbolic, nullptr) << kernel.name;
      const mechgen::SymbolicEvaluator evaluate(model, *symbolic);  // the trees walked once, not per state
      const bool is_power = std::string(kernel.name) == "power";
      const mechgen::Kernel* dynamics = is_power ? dynamics_of_power(d, *symbolic) : nullptr;
      ASSERT_TRUE(!is_power || dynamics != nullptr);
      std::unique_ptr<mechgen::SymbolicEvaluator> evaluate_dynamics;
      if (is_power) evaluate_dynamics = std::make_unique<mechgen::SymbolicEvaluator>(model, *dynamics);
      double worst = 0, worst_float = 0;
      std::mt19937_64 noise(7);
      std::uniform_real_distribution<double> offset(-1e-3, 1e-3);
      for (const mechgen::State& s : states) {
        std::vector<double> in = mechgen::kernel_inputs(d, *symbolic, s);
        // The closure vanishes on consistent states: off them, its relative error means something.
        if (std::string(kernel.name) == "closure")
          for (double& v : in) v += offset(noise);
        std::vector<double> want, got(static_cast<size_t>(kernel.n_out));
        ASSERT_EQ(evaluate(parameters, in, want), mechgen::Status::ok);
        ASSERT_EQ(kernel.run_d(parameters.data(), in.data(), got.data()), MECHGEN_OK) << kernel.name;
        worst = std::max(worst, relative_difference(got, want));
        // float: against the symbolic value at the same float-rounded inputs and parameters, so
        // that the difference is the float arithmetic's alone, not the rounding of the state
        // (which a cancelling output such as the power would magnify)
        std::vector<float> in_f(in.begin(), in.end()), got_f(got.size());
        ASSERT_EQ(kernel.run_f(parameters_f.data(), in_f.data(), got_f.data()), MECHGEN_OK) << kernel.name;
        std::vector<double> want_f;
        ASSERT_EQ(evaluate(parameters_rounded, std::vector<double>(in_f.begin(), in_f.end()), want_f),
                  mechgen::Status::ok);
        const double floor = is_power ? power_scale(d, *symbolic, *evaluate_dynamics, parameters_rounded,
                                                    std::vector<double>(in_f.begin(), in_f.end()))
                                      : 1e-300;
        worst_float = std::max(worst_float,
                               relative_difference(std::vector<double>(got_f.begin(), got_f.end()), want_f, floor));
      }
      EXPECT_LE(worst, 1e-10) << info->name << "::" << kernel.name;
      // float: 2^-24 ≈ 6e-8 per operation; the bound allows the conditioning of these
      // mechanisms near the sampled poses (measured: see the printed value).
      EXPECT_LE(worst_float, 1e-3) << info->name << "::" << kernel.name;
      std::printf("%s::%-24s double %.1e  float %.1e (norm-wise relative, %zu states)\n", info->name,
                  kernel.name, worst, worst_float, states.size());
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Models, GeneratedVsSymbolic, ::testing::ValuesIn(mechgen::cli::builtin_models()), model_name);

}  // namespace

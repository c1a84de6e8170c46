// check_: every kernel of every model compiled into mechgen (from generated/) agrees with
// its symbolic expressions evaluated by GiNaC, at seeded random consistent states, in double
// to 1e-10 relative; the float kernels stay within a bound measured here and asserted.
#include "../../generator/cli/cli.hpp"
#include "emitter.hpp"
#include "evaluate.hpp"
#include "loader.hpp"
#include "sampling.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

double relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double scale = 1e-300, worst = 0;
  for (double v : b) scale = std::max(scale, std::fabs(v));
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::fabs(a[i] - b[i]));
  return worst / scale;
}

TEST(GeneratedVsSymbolic, EveryBuiltInKernelAgreesWithGinac) {
  const auto models = mechgen::cli::builtin_models();
  ASSERT_FALSE(models.empty());
  for (const mechgen_model_info* info : models) {
    const mechgen::Model model =
        mechgen::load_model(std::string(MECHGEN_SOURCE_DIR) + "/models/" + info->name + ".yaml");
    ASSERT_EQ(mechgen::content_hash(model.file_content), info->model_hash)
        << info->name << ": generated/ is stale; regenerate";
    const mechgen::Derivation d = mechgen::derive(model);
    const std::vector<double> parameters = mechgen::default_parameters(model);
    std::vector<float> parameters_f(parameters.begin(), parameters.end());
    std::mt19937_64 rng(2026);
    std::vector<mechgen::State> states;
    while (states.size() < 1000) {
      mechgen::State s;
      if (mechgen::sample_state(d, parameters, rng, s)) states.push_back(s);
    }
    for (int k = 0; k < info->n_kernels; ++k) {
      const mechgen_kernel_info& kernel = info->kernels[k];
      const mechgen::Kernel* symbolic = mechgen::find_kernel(d, kernel.name);
      ASSERT_NE(symbolic, nullptr) << kernel.name;
      double worst = 0, worst_float = 0;
      std::mt19937_64 noise(7);
      std::uniform_real_distribution<double> offset(-1e-3, 1e-3);
      for (const mechgen::State& s : states) {
        std::vector<double> in = mechgen::kernel_inputs(d, *symbolic, s);
        // The closure vanishes on consistent states: off them, its relative error means something.
        if (std::string(kernel.name) == "closure")
          for (double& v : in) v += offset(noise);
        std::vector<double> want, got(static_cast<size_t>(kernel.n_out));
        ASSERT_EQ(mechgen::evaluate_symbolic(model, *symbolic, parameters, in, want), mechgen::Status::ok);
        ASSERT_EQ(kernel.run_d(parameters.data(), in.data(), got.data()), MECHGEN_OK) << kernel.name;
        worst = std::max(worst, relative_difference(got, want));
        std::vector<float> in_f(in.begin(), in.end()), got_f(got.size());
        ASSERT_EQ(kernel.run_f(parameters_f.data(), in_f.data(), got_f.data()), MECHGEN_OK) << kernel.name;
        worst_float = std::max(worst_float, relative_difference(std::vector<double>(got_f.begin(), got_f.end()), want));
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

}  // namespace

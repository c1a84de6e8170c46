// Issue 16: at zero trims the calibrated delta (models/prismatic_delta_calibrated.yaml) is the
// symmetric one (models/prismatic_delta.yaml): every kernel of the calibrated model against the
// symmetric model's kernel of that name, output by output where both have the output (the
// sensitivity kernels list different parameters), through their C ABI tables, on random
// consistent states (the symmetric model's forward kinematics, velocity and acceleration give
// the dependent coordinates and their rates).
#include <prismatic_delta/mechgen_prismatic_delta.h>
#include <prismatic_delta_calibrated/mechgen_prismatic_delta_calibrated.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace {

const mechgen_kernel_info* kernel(const mechgen_model_info& model, const std::string& name) {
  for (int k = 0; k < model.n_kernels; ++k)
    if (name == model.kernels[k].name) return &model.kernels[k];
  return nullptr;
}

std::vector<double> run(const mechgen_kernel_info& k, const double* param, const std::map<std::string, double>& state,
                        int& status) {
  std::vector<double> in(k.n_in), out(k.n_out);
  for (int i = 0; i < k.n_in; ++i) in[i] = state.at(k.input_names[i]);
  status = k.run_d(param, in.data(), out.data());
  return out;
}

/// The calibrated model's parameters: the symmetric model's defaults, every trim zero.
std::vector<double> calibrated_parameters(const mechgen_model_info& symmetric, const mechgen_model_info& calibrated) {
  std::vector<double> p(calibrated.n_params, 0.0);
  for (int i = 0; i < calibrated.n_params; ++i)
    for (int j = 0; j < symmetric.n_params; ++j)
      if (std::string(calibrated.param_names[i]) == symmetric.param_names[j]) p[i] = symmetric.param_defaults[j];
  return p;
}

TEST(PrismaticDeltaCalibrated, DefaultsAreTheSymmetricModelsWithZeroTrims) {
  const mechgen_model_info& s = mechgen_prismatic_delta_model;
  const mechgen_model_info& c = mechgen_prismatic_delta_calibrated_model;
  const std::vector<double> expected = calibrated_parameters(s, c);
  for (int i = 0; i < c.n_params; ++i) EXPECT_EQ(c.param_defaults[i], expected[i]) << c.param_names[i];
}

TEST(PrismaticDeltaCalibrated, EveryKernelEqualsTheSymmetricModelsAtZeroTrims) {
  const mechgen_model_info& s = mechgen_prismatic_delta_model;
  const mechgen_model_info& c = mechgen_prismatic_delta_calibrated_model;
  const std::vector<double> pc = calibrated_parameters(s, c);
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> around(-0.04, 0.04), unit(-1, 1);
  int compared_kernels = 0, compared_outputs = 0;
  double worst = 0;
  std::string worst_kernel;
  for (int k = 0; k < c.n_kernels; ++k) {
    const mechgen_kernel_info* kc = &c.kernels[k];
    const mechgen_kernel_info* found = kernel(s, kc->name);
    ASSERT_NE(found, nullptr) << kc->name;
    const mechgen_kernel_info& ks = *found;
    ASSERT_EQ(ks.n_in, kc->n_in) << ks.name;
    for (int i = 0; i < ks.n_in; ++i) ASSERT_STREQ(ks.input_names[i], kc->input_names[i]) << ks.name;
    // the calibrated output of each symmetric output, by name
    std::vector<int> same;
    for (int i = 0; i < ks.n_out; ++i)
      for (int j = 0; j < kc->n_out; ++j)
        if (std::string(ks.output_names[i]) == kc->output_names[j]) same.push_back(j);
    ASSERT_EQ(static_cast<int>(same.size()), ks.n_out) << ks.name;
    ++compared_kernels;
    compared_outputs += ks.n_out;
    for (int n = 0; n < 200; ++n) {
      std::map<std::string, double> state;
      const char* q[] = {"q1", "q2", "q3"};
      const char* x[] = {"x", "y", "z"};
      int status = 0;
      for (int i = 0; i < 3; ++i) state[q[i]] = 0.22523 + around(rng);
      std::vector<double> out = run(*kernel(s, "forward_kinematics"), s.param_defaults, state, status);
      ASSERT_EQ(status, 0);
      for (int i = 0; i < 3; ++i) state[x[i]] = out[i];
      for (int i = 0; i < 3; ++i) state[std::string(q[i]) + "_d"] = unit(rng);
      out = run(*kernel(s, "forward_velocity"), s.param_defaults, state, status);
      ASSERT_EQ(status, 0);
      for (int i = 0; i < 3; ++i) state[std::string(x[i]) + "_d"] = out[i];
      for (int i = 0; i < 3; ++i) state[std::string(q[i]) + "_dd"] = unit(rng);
      out = run(*kernel(s, "forward_acceleration"), s.param_defaults, state, status);
      ASSERT_EQ(status, 0);
      for (int i = 0; i < 3; ++i) state[std::string(x[i]) + "_dd"] = out[i];
      for (int i = 0; i < 3; ++i) state["Q" + std::to_string(i + 1)] = 10 * unit(rng);
      int status_s = 0, status_c = 0;
      const std::vector<double> a = run(ks, s.param_defaults, state, status_s);
      const std::vector<double> b = run(*kc, pc.data(), state, status_c);
      ASSERT_EQ(status_s, status_c) << ks.name;
      if (status_s != 0) continue;
      double norm = 0, diff = 0;
      for (int i = 0; i < ks.n_out; ++i) {
        norm = std::max(norm, std::abs(a[i]));
        diff = std::max(diff, std::abs(a[i] - b[static_cast<std::size_t>(same[static_cast<std::size_t>(i)])]));
      }
      // relative, with a floor: the closure's outputs are rounding noise about zero
      const double relative = diff / std::max(norm, 1e-3);
      if (relative > worst) worst = relative, worst_kernel = ks.name;
      ASSERT_LE(relative, 1e-12) << ks.name << " state " << n;
    }
  }
  EXPECT_EQ(compared_kernels, c.n_kernels);
  std::printf("largest relative difference over %d kernels (%d outputs) x 200 states: %.2g (%s)\n", compared_kernels,
              compared_outputs, worst, worst_kernel.c_str());
}

}  // namespace

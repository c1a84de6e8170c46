// The `sensitivities` key through load → derive on the slider (tests/models/slider.yaml, plus a
// sensitivities section). exam_: the <kernel>_sensitivity kernels' names and outputs, the
// located errors for a kernel the model lacks, a derivative whose name is taken and a parameter
// listed twice, an empty list. check_: the symbolic sensitivity kernels agree with the slider's
// derivatives worked out by hand (x = √(l² − q²), dx/dl = l/x, Q = −m ẍ q/x) at random states.
#include "derive/derivation.hpp"
#include "evaluate/evaluate.hpp"
#include "evaluate/sampling.hpp"
#include "load/loader.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

namespace {

std::string slider_text() {
  std::ifstream in(std::string(MECHGEN_SOURCE_DIR) + "/tests/models/slider.yaml");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string error_of(const std::string& text) {
  try {
    const mechgen::Model model = mechgen::parse_model(text, "s.yaml");
    mechgen::derive(model);
  } catch (const mechgen::ModelError& error) {
    return error.formatted();
  }
  return "";
}

const mechgen::Kernel& named(const mechgen::Derivation& d, const std::string& name) {
  for (const mechgen::Kernel& k : d.kernels)
    if (k.name == name) return k;
  throw std::logic_error("no kernel " + name);
}

std::vector<std::string> output_names(const mechgen::Kernel& k) {
  std::vector<std::string> names;
  for (const mechgen::Variable& v : k.outputs) names.push_back(v.name);
  return names;
}

TEST(SensitivityDerivation, KernelsAreNamedAndOrderedAsDocumented) {
  const mechgen::Model model =
      mechgen::parse_model(slider_text() + "sensitivities:\n  forward_kinematics: [l]\n  inverse_dynamics_joint: [m, l]\n", "s.yaml");
  const mechgen::Derivation d = mechgen::derive(model);
  const mechgen::Kernel& fk = named(d, "forward_kinematics_sensitivity");
  EXPECT_EQ(output_names(fk), (std::vector<std::string>{"x", "dx_dl"}));
  EXPECT_EQ(fk.outputs[1].unit, "m/m");
  EXPECT_TRUE(fk.newton.has_value()) << "the sensitivity of a Newton kernel is a Newton kernel";
  EXPECT_EQ(fk.sensitivity_parameters, std::vector<std::string>{"l"});
  const mechgen::Kernel& id = named(d, "inverse_dynamics_joint_sensitivity");
  EXPECT_EQ(output_names(id), (std::vector<std::string>{"Q1", "lambda1", "dQ1_dm", "dQ1_dl", "dlambda1_dm", "dlambda1_dl"}));
  // the base kernels stay what they were, and are what find_kernel finds
  EXPECT_EQ(mechgen::find_kernel(d, mechgen::KernelId::forward_kinematics)->name, "forward_kinematics");
  EXPECT_EQ(mechgen::find_kernel(d, "forward_kinematics_sensitivity"), &fk);
}

TEST(SensitivityDerivation, AgreesWithTheSlidersClosedForm) {
  // Γ = x² + q² − l² on the branch x > 0: x = √(l² − q²), dx/dl = l/x. The point mass m at P
  // moves along X only and gravity is along −Z: Q = m ẍ ∂x/∂q with ∂x/∂q = −q/x, so dQ/dm = Q/m.
  const mechgen::Model model =
      mechgen::parse_model(slider_text() + "sensitivities:\n  forward_kinematics: [l]\n  inverse_dynamics_joint: [m, l]\n", "s.yaml");
  const mechgen::Derivation d = mechgen::derive(model);
  const std::vector<double> parameters = mechgen::default_parameters(model);
  const double l = parameters[0], m = parameters[1];
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> position(0.1, 0.4), unit(-1, 1);
  for (int trial = 0; trial < 50; ++trial) {
    const double q = position(rng), q_d = unit(rng), q_dd = unit(rng);
    std::vector<double> out;
    ASSERT_EQ(mechgen::evaluate_symbolic(model, named(d, "forward_kinematics_sensitivity"), parameters, {q}, out),
              mechgen::Status::ok);
    const double x = std::sqrt(l * l - q * q);
    EXPECT_NEAR(out[0], x, 1e-12);
    EXPECT_NEAR(out[1], l / x, 1e-12);
    ASSERT_EQ(mechgen::evaluate_symbolic(model, named(d, "inverse_dynamics_joint_sensitivity"), parameters,
                                         {q, q_d, q_dd}, out),
              mechgen::Status::ok);
    // x ẋ = −q q̇, x ẍ + ẋ² = −q q̈ − q̇²; Q = m ẍ (−q/x)
    const double x_d = -q * q_d / x, x_dd = (-q * q_dd - q_d * q_d - x_d * x_d) / x;
    const double Q = m * x_dd * (-q / x);
    EXPECT_NEAR(out[0], Q, 1e-12 * (1 + std::fabs(Q)));
    EXPECT_NEAR(out[2], Q / m, 1e-12 * (1 + std::fabs(Q)));
    // dQ/dl at fixed q, q̇, q̈: x, ẋ, ẍ change with l (∂x/∂l = l/x), by central differences of Q(l)
    auto Q_of = [&](double length) {
      const double X = std::sqrt(length * length - q * q), X_d = -q * q_d / X;
      return m * ((-q * q_dd - q_d * q_d - X_d * X_d) / X) * (-q / X);
    };
    const double h = 1e-6;
    EXPECT_NEAR(out[3], (Q_of(l + h) - Q_of(l - h)) / (2 * h), 1e-6 * (1 + std::fabs(out[3])));
  }
}

TEST(SensitivityDerivation, ErrorsAreLocated) {
  const std::string slider = slider_text();
  const int line = static_cast<int>(std::count(slider.begin(), slider.end(), '\n')) + 2;
  // a model without bodies has no dynamics kernels
  std::string no_bodies = slider;
  no_bodies.replace(no_bodies.find("bodies:"), no_bodies.find("gravity:") - no_bodies.find("bodies:"), "");
  const int line_without = static_cast<int>(std::count(no_bodies.begin(), no_bodies.end(), '\n')) + 2;
  EXPECT_EQ(error_of(no_bodies + "sensitivities:\n  inverse_dynamics_joint: [m]\n"),
            "s.yaml:" + std::to_string(line_without) +
                ":3: error: sensitivities names a kernel this model does not have (see `mechgen check` for why): "
                "'inverse_dynamics_joint'");
  // d<x>_d<l> is taken by a parameter
  std::string clash = slider;
  clash.replace(clash.find("  - {name: g,"), 0, "  - {name: dx_dl, value: 1}\n");
  EXPECT_EQ(error_of(clash + "sensitivities:\n  forward_kinematics: [l]\n"),
            "s.yaml:" + std::to_string(line + 1) +
                ":3: error: the derivative dx_dl of forward_kinematics_sensitivity has the name of a parameter, a "
                "coordinate or another output: 'forward_kinematics'");
  EXPECT_EQ(error_of(slider + "sensitivities:\n  forward_kinematics: [l, l]\n"),
            "s.yaml:" + std::to_string(line) + ":27: error: sensitivities of forward_kinematics list a parameter twice: 'l'");
  EXPECT_EQ(error_of(slider + "sensitivities:\n  forward_kinematics: []\n"),
            "s.yaml:" + std::to_string(line) +
                ":23: error: the sensitivities of forward_kinematics are a non-empty list of parameters: [p1, p2, ...]");
}

}  // namespace

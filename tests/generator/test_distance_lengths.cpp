// `distance: [A, B], length: EXPR` with every kind of length (docs/model-format.md,
// "Constraints"): a parameter, a definition, an actuated coordinate, a dependent coordinate.
// Each model is a point mass m at P = (x, 0, 0) on the X axis held by one rod from A; it
// derives, plans and compiles (every kernel, rod_tension included), and its rod tension at
// random task states is the one Newton's law along X gives: m ẍ = −T (x − A_x)/|P − A|, so
// T = −m ẍ |P − A| / x with A on the Z axis (exam_ tier: a closed form by hand).
#include "compile/compile.hpp"
#include "derive/derivation.hpp"
#include "evaluate/evaluate.hpp"
#include "evaluate/sampling.hpp"
#include "load/loader.hpp"
#include "model/kernel_id.hpp"
#include "plan/plan.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using mechgen::KernelId;
using mechgen::Status;

/// The common part: a mass at P on the X axis, gravity along −Z (no work along X).
std::string model_text(const std::string& name, const std::string& parameters, const std::string& coordinates,
                       const std::string& rest) {
  return "name: " + name + "\nparameters:\n  - {name: m, value: 2, unit: kg}\n  - {name: g, value: 9.81}\n" +
         parameters + "coordinates:\n" + coordinates + rest +
         "bodies:\n  - {name: mass, point_mass: P, mass: m}\ngravity: [0, 0, -g]\n";
}

/// A = (0, 0, q) on a vertical rail, the rod's length `length` (a parameter or a definition).
std::string cart_model(const std::string& name, const std::string& length, const std::string& definitions) {
  return model_text(name, "  - {name: l, value: 0.5, unit: m}\n",
                    "  actuated:\n    - {name: q, unit: m, home: 0.3}\n  dependent:\n    - {name: x, unit: m, home: 0.4}\n",
                    definitions + "points:\n  A: [0, 0, q]\n  P: [x, 0, 0]\nconstraints:\n  - {distance: [A, P], length: " +
                        length + "}\ninverse_kinematics:\n  branch: {q: +}\n");
}

/// A fixed at height h, the rod's length the actuated coordinate q (a prismatic leg).
std::string actuated_length_model() {
  return model_text("leg", "  - {name: h, value: 0.3, unit: m}\n",
                    "  actuated:\n    - {name: q, unit: m, home: 0.5}\n  dependent:\n    - {name: x, unit: m, home: 0.4}\n",
                    "points:\n  A: [0, 0, h]\n  P: [x, 0, 0]\nconstraints:\n  - {distance: [A, P], length: q}\n"
                    "inverse_kinematics:\n  branch: {q: +}\n");
}

/// A = (0, 0, q) on a rail, the rod's length the dependent coordinate s, which a second
/// actuated coordinate ell sets through `equation: s - ell`.
std::string dependent_length_model() {
  return model_text("telescope", "",
                    "  actuated:\n    - {name: q, unit: m, home: 0.3}\n    - {name: ell, unit: m, home: 0.5}\n"
                    "  dependent:\n    - {name: x, unit: m, home: 0.4}\n    - {name: s, unit: m, home: 0.5}\n",
                    "points:\n  A: [0, 0, q]\n  P: [x, 0, 0]\nconstraints:\n  - {distance: [A, P], length: s}\n"
                    "  - {equation: s - ell}\ninverse_kinematics:\n  branch: {q: +}\n");
}

const mechgen::Kernel& kernel(const mechgen::Derivation& d, KernelId id) {
  for (const mechgen::Kernel& k : d.kernels)
    if (k.id == id) return k;
  throw std::logic_error("no kernel " + std::string(mechgen::kernel_name(id)));
}

/// Derives, plans and compiles `text`, then checks the rod tension at random task states against
/// T = −m ẍ |P − A| / x; `rod_length(x, task)` is |P − A| from the task inputs.
template <typename Length>
void expect_tension_from_newtons_law(const std::string& text, Length rod_length) {
  const mechgen::Model model = mechgen::parse_model(text, "lengths.yaml");
  const mechgen::Derivation d = mechgen::plan(mechgen::derive(model));
  ASSERT_NO_THROW(mechgen::compile(d, {})) << "every kernel lowers: the length is bound in each";
  const mechgen::Kernel& tension = kernel(d, KernelId::rod_tension);
  const mechgen::Kernel& dynamics = kernel(d, KernelId::inverse_dynamics_task);
  const std::vector<double> parameters = mechgen::default_parameters(model);
  const double m = 2;
  const size_t n = d.q_dep.size();  // task inputs: q_dep, q_dep_d, q_dep_dd
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pose(0.25, 0.45), rate(-1, 1);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> in(3 * n);
    for (size_t i = 0; i < n; ++i) in[i] = pose(rng), in[n + i] = rate(rng), in[2 * n + i] = rate(rng);
    if (n == 2) in[1] = in[0] + 0.2, in[3] = 0, in[5] = 0;  // s > x, and s constant (ell at rest)
    std::vector<double> out, forces;
    ASSERT_EQ(mechgen::evaluate_symbolic(model, tension, parameters, in, out), Status::ok);
    ASSERT_EQ(out.size(), 1u);
    const double x = in[0], x_dd = in[2 * n], L = rod_length(in);
    const double want = -m * x_dd * L / x;
    EXPECT_NEAR(out[0], want, 1e-12 * (1 + std::fabs(want))) << "trial " << trial;
    ASSERT_EQ(mechgen::evaluate_symbolic(model, dynamics, parameters, in, forces), Status::ok);
    ASSERT_TRUE(std::isfinite(forces[0]));
  }
}

TEST(DistanceLengths, AParameter) {
  // |P − A| = l
  expect_tension_from_newtons_law(cart_model("rod", "l", ""), [](const std::vector<double>&) { return 0.5; });
}

TEST(DistanceLengths, ADefinition) {
  // rod = l + l/5 = 0.6
  expect_tension_from_newtons_law(cart_model("rod", "rod", "definitions:\n  rod: l + l/5\n"),
                                  [](const std::vector<double>&) { return 0.6; });
}

TEST(DistanceLengths, AnActuatedCoordinate) {
  // |P − A| = q = √(x² + h²), which rod_tension takes from the inverse kinematics
  expect_tension_from_newtons_law(actuated_length_model(),
                                  [](const std::vector<double>& in) { return std::hypot(in[0], 0.3); });
}

TEST(DistanceLengths, ADependentCoordinate) {
  // |P − A| = s, a task input
  expect_tension_from_newtons_law(dependent_length_model(), [](const std::vector<double>& in) { return in[1]; });
}

TEST(DistanceLengths, AnActuatedLengthLeavesTheActuatorForceEqualToTheCompression) {
  // the leg is massless and its length is the actuator: Q = −T (the actuator pushes P outward)
  const mechgen::Model model = mechgen::parse_model(actuated_length_model(), "leg.yaml");
  const mechgen::Derivation d = mechgen::plan(mechgen::derive(model));
  const std::vector<double> parameters = mechgen::default_parameters(model);
  const std::vector<double> in{0.35, 0.7, -1.3};
  std::vector<double> tension, forces;
  ASSERT_EQ(mechgen::evaluate_symbolic(model, kernel(d, KernelId::rod_tension), parameters, in, tension), Status::ok);
  ASSERT_EQ(mechgen::evaluate_symbolic(model, kernel(d, KernelId::inverse_dynamics_task), parameters, in, forces),
            Status::ok);
  EXPECT_NEAR(forces[0], -tension[0], 1e-12);
  EXPECT_NEAR(tension[0], 2 * 1.3 * std::hypot(0.35, 0.3) / 0.35, 1e-12);
}

TEST(DistanceLengths, ADegenerateLengthIsALocatedErrorWithTheConstraintsText) {
  // |P − A| = q + x with A = (0, 0, q), P = (x, 0, 0): x² + q² = (q + x)² only where q x = 0, so
  // the inverse kinematics is q = 0 and the rates divide by zero; the derivation's error names
  // the constraint's line, column and text
  const std::string text = cart_model("rod", "q + x", "");
  const mechgen::Model model = mechgen::parse_model(text, "lengths.yaml");
  const size_t at = text.find("{distance");
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
  const int column = 1 + static_cast<int>(at - text.rfind('\n', at) - 1);
  try {
    mechgen::plan(mechgen::derive(model));
    FAIL() << "a rod of length q + x derived";
  } catch (const mechgen::ModelError& error) {
    const std::string message = error.formatted();
    EXPECT_EQ(message.rfind("lengths.yaml:" + std::to_string(line) + ":" + std::to_string(column) + ": error: ", 0), 0u)
        << message;
    EXPECT_NE(message.find(": '{distance: [A, P], length: q + x}'"), std::string::npos) << message;
  }
}

}  // namespace

// The stages on the slider (tests/models/slider.yaml): load → derive → plan → compile → emit.
// exam_: the closure is |P − A|² − l² = x² + q² − l², one equation, zero at the home pose
// (0.3² + 0.4² = 0.5²); its Jacobians are GiNaC's derivatives; the slider gets every kernel;
// the IK and FK return the home pose; compile() refuses an unplanned derivation.
// check_: the Jacobians kernel agrees with central differences of the closure kernel at seeded
// random points; every compiled program agrees with the symbolic evaluator at seeded random
// consistent states; emit() is deterministic and every file starts with a comment.
#include "compile/compile.hpp"
#include "derive/derivation.hpp"
#include "emit/emitter.hpp"
#include "evaluate/evaluate.hpp"
#include "model/kernel_id.hpp"
#include "load/loader.hpp"
#include "plan/plan.hpp"
#include "evaluate/sampling.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using GiNaC::ex;
using mechgen::KernelId;
using mechgen::Status;

const std::string slider_path = std::string(MECHGEN_SOURCE_DIR) + "/tests/models/slider.yaml";

/// The slider loaded once and derived and planned once (GiNaC work is the slow part).
struct Slider {
  mechgen::Model model = mechgen::load_model(slider_path);
  mechgen::Derivation derivation = mechgen::plan(mechgen::derive(model));
  std::vector<double> parameters = mechgen::default_parameters(model);
};

Slider& slider() {
  static Slider s;
  return s;
}

const mechgen::Kernel& kernel(const mechgen::Derivation& d, KernelId id) {
  for (const mechgen::Kernel& k : d.kernels)
    if (k.id == id) return k;
  throw std::logic_error("no kernel " + std::string(mechgen::kernel_name(id)));
}

ex symbol_of(const mechgen::Model& model, const std::string& name) {
  for (const mechgen::Parameter& p : model.parameters)
    if (p.name == name) return p.symbol;
  throw std::logic_error("no parameter " + name);
}

TEST(Derivation, SliderClosureIsTheRodLength) {
  const Slider& s = slider();
  const mechgen::Derivation& d = s.derivation;
  ASSERT_EQ(d.q_ind.size(), 1u);
  ASSERT_EQ(d.q_dep.size(), 1u);
  EXPECT_EQ(d.q_ind[0].get_name(), "q");
  EXPECT_EQ(d.q_dep[0].get_name(), "x");
  ASSERT_EQ(d.closure.size(), 1u) << "one distance constraint, one equation";
  EXPECT_EQ(d.closure.size(), s.model.closure_equations());
  const ex q = d.q_ind[0], x = d.q_dep[0], l = symbol_of(s.model, "l");
  // A = (0, 0, q), P = (x, 0, 0): |P − A|² − l² = x² + q² − l²
  EXPECT_TRUE((d.closure[0] - (x * x + q * q - l * l)).expand().is_zero()) << d.closure[0];
}

TEST(Derivation, SliderClosureVanishesAtHome) {
  const Slider& s = slider();
  const mechgen::Derivation& d = s.derivation;
  GiNaC::exmap home;
  for (const mechgen::Parameter& p : s.model.parameters) home[p.symbol] = p.value;
  for (const mechgen::Coordinate& c : s.model.actuated) home[c.symbol] = c.home;
  for (const mechgen::Coordinate& c : s.model.dependent) home[c.symbol] = c.home;
  for (const ex& g : d.closure) EXPECT_TRUE(g.subs(home).expand().is_zero()) << g << " at home";
  // The same through the closure kernel in double.
  std::vector<double> in, out;
  for (const mechgen::Coordinate& c : s.model.actuated) in.push_back(c.home.to_double());
  for (const mechgen::Coordinate& c : s.model.dependent) in.push_back(c.home.to_double());
  ASSERT_EQ(mechgen::evaluate_symbolic(s.model, kernel(d, KernelId::closure), s.parameters, in, out), Status::ok);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0], 0.0, 1e-15);
}

TEST(Derivation, JacobiansAreTheClosureDerivatives) {
  const mechgen::Derivation& d = slider().derivation;
  const size_t m = d.closure.size(), n = d.q_ind.size();
  ASSERT_EQ(d.gamma_ind.rows(), m);
  ASSERT_EQ(d.gamma_ind.cols(), n);
  ASSERT_EQ(d.gamma_dep.rows(), m);
  ASSERT_EQ(d.gamma_dep.cols(), d.q_dep.size());
  for (unsigned i = 0; i < m; ++i) {
    for (unsigned j = 0; j < n; ++j)
      EXPECT_TRUE((d.gamma_ind(i, j) - d.closure[i].diff(d.q_ind[j])).expand().is_zero());
    for (unsigned j = 0; j < d.q_dep.size(); ++j)
      EXPECT_TRUE((d.gamma_dep(i, j) - d.closure[i].diff(d.q_dep[j])).expand().is_zero());
  }
  // by hand: ∂Γ/∂q = 2q, ∂Γ/∂x = 2x
  EXPECT_TRUE((d.gamma_ind(0, 0) - 2 * d.q_ind[0]).expand().is_zero()) << d.gamma_ind(0, 0);
  EXPECT_TRUE((d.gamma_dep(0, 0) - 2 * d.q_dep[0]).expand().is_zero()) << d.gamma_dep(0, 0);
  // γ = Σ_jk ∂²Γ/∂q_j∂q_k q̇_j q̇_k = 2 q̇² + 2 ẋ²
  ASSERT_EQ(d.gamma2.size(), m);
  const ex want = 2 * GiNaC::pow(d.q_ind_d[0], 2) + 2 * GiNaC::pow(d.q_dep_d[0], 2);
  EXPECT_TRUE((d.gamma2[0] - want).expand().is_zero()) << d.gamma2[0];
  // the Jacobians kernel's outputs are the same expressions (scale 1: the slider names none)
  const mechgen::Kernel& k = kernel(d, KernelId::jacobians);
  ASSERT_EQ(k.outputs.size(), m * d.q_dep.size() + m * n);
  EXPECT_TRUE((k.outputs[0].value - d.gamma_dep(0, 0)).expand().is_zero());
  EXPECT_TRUE((k.outputs[1].value - d.gamma_ind(0, 0)).expand().is_zero());
}

TEST(Derivation, JacobiansMatchCentralDifferences) {
  const Slider& s = slider();
  const mechgen::Derivation& d = s.derivation;
  const mechgen::Kernel& closure = kernel(d, KernelId::closure);
  const mechgen::Kernel& jacobians = kernel(d, KernelId::jacobians);
  const size_t m = d.closure.size(), n = d.q_ind.size(), nd = d.q_dep.size();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> coordinate(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> q(n + nd);
    for (double& v : q) v = coordinate(rng);
    std::vector<double> J;
    ASSERT_EQ(mechgen::evaluate_symbolic(s.model, jacobians, s.parameters, q, J), Status::ok);
    ASSERT_EQ(J.size(), m * nd + m * n);
    const double h = 1e-5;
    for (size_t j = 0; j < n + nd; ++j) {
      std::vector<double> plus = q, minus = q, g_plus, g_minus;
      plus[j] += h, minus[j] -= h;
      ASSERT_EQ(mechgen::evaluate_symbolic(s.model, closure, s.parameters, plus, g_plus), Status::ok);
      ASSERT_EQ(mechgen::evaluate_symbolic(s.model, closure, s.parameters, minus, g_minus), Status::ok);
      for (size_t i = 0; i < m; ++i) {
        const double difference = (g_plus[i] - g_minus[i]) / (2 * h);
        // column j of [Γ_ind Γ_dep]: Γ_dep (m×nd) comes first in the kernel, then Γ_ind (m×n)
        const double analytic = j < n ? J[m * nd + i * n + j] : J[i * nd + (j - n)];
        EXPECT_NEAR(analytic, difference, 1e-8 * (1 + std::fabs(analytic))) << "trial " << trial << " Γ" << i << " q" << j;
      }
    }
  }
}

TEST(Derivation, SliderGetsEveryKernel) {
  // one actuated and one dependent coordinate (square), an explicit IK (Γ is quadratic in q),
  // a body (dynamics) and a distance constraint (rod tension): every kernel, in build order
  const std::vector<KernelId> want{
      KernelId::closure,           KernelId::jacobians,           KernelId::singularity,
      KernelId::inverse_kinematics, KernelId::forward_kinematics, KernelId::inverse_velocity,
      KernelId::forward_velocity,  KernelId::inverse_acceleration, KernelId::forward_acceleration,
      KernelId::inverse_dynamics,  KernelId::inverse_dynamics_task, KernelId::inverse_dynamics_joint,
      KernelId::mass_matrix,       KernelId::forward_dynamics,    KernelId::forward_dynamics_joint,
      KernelId::static_forces,     KernelId::energy,              KernelId::power,
      KernelId::rod_tension};
  const mechgen::Derivation& d = slider().derivation;
  std::vector<KernelId> got;
  for (const mechgen::Kernel& k : d.kernels) got.push_back(k.id);
  EXPECT_EQ(got, want);
  EXPECT_EQ(got, mechgen::all_kernel_ids()) << "the slider has every kernel, in the emitted order";
  for (const mechgen::Kernel& k : d.kernels) EXPECT_EQ(k.name, mechgen::kernel_name(k.id));
  EXPECT_TRUE(d.has_dynamics);
  EXPECT_FALSE(d.inverse_kinematics.empty()) << d.inverse_kinematics_note;
}

TEST(Derivation, InverseAndForwardKinematicsReturnHome) {
  const Slider& s = slider();
  const mechgen::Derivation& d = s.derivation;
  std::vector<double> out;
  // x = 0.4, branch +: q = +√(l² − x²) = 0.3
  ASSERT_EQ(mechgen::evaluate_symbolic(s.model, kernel(d, KernelId::inverse_kinematics), s.parameters, {0.4}, out),
            Status::ok);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0], 0.3, 1e-15);
  // q = 0.3: x = 0.4 (Newton from home); q = 0.4: x = 0.3
  ASSERT_EQ(mechgen::evaluate_symbolic(s.model, kernel(d, KernelId::forward_kinematics), s.parameters, {0.3}, out),
            Status::ok);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0], 0.4, 1e-15);
  ASSERT_EQ(mechgen::evaluate_symbolic(s.model, kernel(d, KernelId::forward_kinematics), s.parameters, {0.4}, out),
            Status::ok);
  EXPECT_NEAR(out[0], 0.3, 1e-14);
}

TEST(Derivation, CompileNeedsAPlannedDerivation) {
  const Slider& s = slider();
  const mechgen::Derivation unplanned = mechgen::derive(s.model);
  EXPECT_FALSE(unplanned.planned);
  EXPECT_THROW(mechgen::compile(unplanned, {}), std::logic_error);
  EXPECT_TRUE(s.derivation.planned);
  EXPECT_NO_THROW(mechgen::compile(s.derivation, {}));
}

/// Runs a kernel's compiled programs in double as the emitted code does: the body; or the
/// guess, Newton steps while |Δu| > tolerance (none for a closed form), then the body.
Status run_programs(const mechgen::CompiledKernel& c, const mechgen::Kernel& k, const std::vector<double>& leaves,
                    std::vector<double>& outputs) {
  auto finite = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
  };
  if (!c.newton) {
    outputs = c.body.evaluate(leaves);
    return finite(outputs) ? Status::ok : Status::non_finite;
  }
  std::vector<double> u = c.guess.evaluate(leaves);
  bool converged = k.newton->guess_is_exact;
  for (int it = 0; it < k.newton->max_iterations && !converged; ++it) {
    std::vector<double> at = leaves;
    at.insert(at.end(), u.begin(), u.end());
    const std::vector<double> delta = c.step.evaluate(at);
    double largest = 0;
    for (size_t i = 0; i < u.size(); ++i) u[i] -= delta[i], largest = std::max(largest, std::fabs(delta[i]));
    if (!std::isfinite(largest)) return Status::non_finite;
    converged = largest <= k.newton->tolerance;
  }
  if (!converged) return Status::not_converged;
  std::vector<double> at = leaves;
  at.insert(at.end(), u.begin(), u.end());
  outputs = c.body.evaluate(at);
  return finite(outputs) ? Status::ok : Status::non_finite;
}

void expect_programs_agree(const Slider& s, const mechgen::CompiledModel& compiled, bool baked, unsigned seed) {
  const mechgen::Derivation& d = s.derivation;
  ASSERT_EQ(compiled.kernels.size(), d.kernels.size());
  std::mt19937_64 rng(seed);
  int states = 0;
  for (int attempt = 0; attempt < 100 && states < 40; ++attempt) {
    mechgen::State state;
    if (!mechgen::sample_state(d, s.parameters, rng, state)) continue;
    ++states;
    for (size_t i = 0; i < d.kernels.size(); ++i) {
      const mechgen::Kernel& symbolic = d.kernels[i];
      const mechgen::CompiledModelKernel& ck = compiled.kernels[i];
      ASSERT_EQ(ck.kernel.id, symbolic.id);
      const std::vector<double> in = mechgen::kernel_inputs(d, symbolic, state);
      std::vector<double> want, got;
      ASSERT_EQ(mechgen::evaluate_symbolic(s.model, symbolic, s.parameters, in, want), Status::ok) << symbolic.name;
      // leaves: the parameters (unless baked), then the kernel's inputs
      std::vector<double> leaves = baked ? std::vector<double>{} : s.parameters;
      leaves.insert(leaves.end(), in.begin(), in.end());
      ASSERT_EQ(run_programs(ck.programs, ck.kernel, leaves, got), Status::ok) << symbolic.name;
      ASSERT_EQ(got.size(), want.size()) << symbolic.name;
      double scale = 1;  // relative to the largest output, absolute below 1 (Γ is ~0 here)
      for (double v : want) scale = std::max(scale, std::fabs(v));
      for (size_t j = 0; j < want.size(); ++j)
        EXPECT_NEAR(got[j], want[j], 1e-12 * scale)
            << symbolic.name << "." << symbolic.outputs[j].name << " (baked " << baked << ") state " << states;
    }
  }
  EXPECT_GE(states, 30) << "the slider assembles near home";
}

TEST(Derivation, CompiledProgramsAgreeWithSymbolicEvaluation) {
  const Slider& s = slider();
  expect_programs_agree(s, mechgen::compile(s.derivation, {}), false, 17);
}

TEST(Derivation, BakedProgramsAgreeWithSymbolicEvaluation) {
  const Slider& s = slider();
  mechgen::CompileOptions options;
  options.bake_parameters = true;
  expect_programs_agree(s, mechgen::compile(s.derivation, options), true, 18);
}

TEST(Derivation, EmitIsDeterministicAndEveryFileStartsWithAComment) {
  const Slider& s = slider();
  const std::vector<mechgen::GeneratedFile> first = mechgen::emit(mechgen::compile(s.derivation, {}), {});
  // a second run from scratch: a new model, derivation, plan and compilation
  const mechgen::Model model = mechgen::load_model(slider_path);
  const std::vector<mechgen::GeneratedFile> second =
      mechgen::emit(mechgen::compile(mechgen::plan(mechgen::derive(model)), {}), {});
  ASSERT_FALSE(first.empty());
  ASSERT_EQ(first.size(), second.size());
  std::set<std::string> names;
  for (size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(first[i].name, second[i].name);
    EXPECT_TRUE(first[i].content == second[i].content) << first[i].name << " differs between two runs";
    EXPECT_TRUE(names.insert(first[i].name).second) << "listed twice: " << first[i].name;
    const std::string& c = first[i].content;
    EXPECT_TRUE(c.compare(0, 3, "// ") == 0 || c.compare(0, 3, "/* ") == 0)
        << first[i].name << " starts with: " << c.substr(0, 40);
  }
  // the file set the emitter's header promises: params.hpp, a header per kernel, slider.hpp, the C ABI
  EXPECT_TRUE(names.count("params.hpp"));
  EXPECT_TRUE(names.count("slider.hpp"));
  EXPECT_TRUE(names.count("mechgen_slider.h"));
  EXPECT_TRUE(names.count("mechgen_slider.cpp"));
  for (const mechgen::Kernel& k : s.derivation.kernels) EXPECT_TRUE(names.count(k.name + ".hpp")) << k.name;
}

}  // namespace

TEST(Derivation, WhyThereIsNoInverseKinematicsIsSaidOnce) {
  // CaPaMan has 9 closure equations and 3 actuated coordinates: both inverse strategies refuse
  // it for the same reason, which the note (printed by `mechgen check`) gives once.
  const mechgen::Model model = mechgen::load_model(std::string(MECHGEN_SOURCE_DIR) + "/models/capaman.yaml");
  const mechgen::Derivation d = mechgen::derive(model);
  ASSERT_TRUE(d.inverse_kinematics.empty());
  const std::string reason = "as many closure equations as actuated coordinates are needed";
  const size_t first = d.inverse_kinematics_note.find(reason);
  ASSERT_NE(first, std::string::npos) << d.inverse_kinematics_note;
  EXPECT_EQ(d.inverse_kinematics_note.find(reason, first + 1), std::string::npos) << d.inverse_kinematics_note;
}

// The closed-form inverse kinematics for closure equations A cos θ + B sin θ + C = 0
// (derive/strategies/trigonometric_inverse.cpp) on a crank and rod: a crank of length a turns
// about the Y axis through the origin, its end E = (a cos θ, 0, a sin θ) holds a rod of length l
// whose far end P = (x, 0, h) slides along a horizontal line. Γ = |P − E|² − l² =
// x² + h² + a² − l² − 2 a x cos θ − 2 a h sin θ.
// exam_: both branches solve Γ = 0 and are the two roots a bisection of Γ(θ) finds; an
// unreachable x is outside_workspace; closures of another form are refused, with the reason;
// a closure the quadratic strategy solves is still solved by it (it comes first).
#include "derive/derivation.hpp"
#include "derive/strategies/strategies.hpp"
#include "evaluate/evaluate.hpp"
#include "evaluate/sampling.hpp"
#include "load/loader.hpp"
#include "model/kernel_id.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace {

using mechgen::KernelId;
using mechgen::Status;

const double a = 0.1, l = 0.3, h = 0.05;

std::string crank_model(const std::string& elbow, const std::string& branch) {
  return "name: crank\n"
         "parameters:\n"
         "  - {name: a, value: 0.1, unit: m}\n"
         "  - {name: l, value: 0.3, unit: m}\n"
         "  - {name: h, value: 0.05, unit: m}\n"
         "coordinates:\n"
         "  actuated:\n"
         "    - {name: th, unit: rad, home: 0.5}\n"
         "  dependent:\n"
         "    - {name: x, unit: m, home: 0.38775120096504817}\n"
         "points:\n"
         "  E: " + elbow + "\n"
         "  P: [x, 0, h]\n"
         "constraints:\n"
         "  - {distance: [E, P], length: l}\n" +
         (branch.empty() ? "" : "inverse_kinematics:\n  branch: {th: " + branch + "}\n");
}

const std::string crank_elbow = "[a*cos(th), 0, a*sin(th)]";

struct Derived {
  mechgen::Model model;
  mechgen::Derivation derivation;
  explicit Derived(const std::string& text)
      : model(mechgen::parse_model(text, "crank.yaml")), derivation(mechgen::derive(model)) {}
};

double closure(double theta, double x) {
  return std::pow(x - a * std::cos(theta), 2) + std::pow(h - a * std::sin(theta), 2) - l * l;
}

/// The roots of Γ(θ) on (−π, π] by sign changes on a fine grid and bisection (independent of
/// the strategy's formula).
std::vector<double> bisected_roots(double x) {
  std::vector<double> roots;
  const int n = 3600;
  for (int i = 0; i < n; ++i) {
    double lo = -M_PI + 2 * M_PI * i / n, hi = -M_PI + 2 * M_PI * (i + 1) / n;
    if ((closure(lo, x) > 0) == (closure(hi, x) > 0)) continue;
    for (int k = 0; k < 200; ++k) {
      const double mid = (lo + hi) / 2;
      ((closure(lo, x) > 0) == (closure(mid, x) > 0) ? lo : hi) = mid;
    }
    roots.push_back((lo + hi) / 2);
  }
  return roots;
}

/// θ reduced to (−π, π].
double wrapped(double theta) { return std::remainder(theta, 2 * M_PI); }

double ik(const Derived& m, double x, Status* status = nullptr) {
  const mechgen::Kernel* k = mechgen::find_kernel(m.derivation, KernelId::inverse_kinematics);
  EXPECT_NE(k, nullptr) << m.derivation.inverse_kinematics_note;
  if (k == nullptr) return NAN;
  std::vector<double> out;
  const Status s = mechgen::evaluate_symbolic(m.model, *k, mechgen::default_parameters(m.model), {x}, out);
  if (status != nullptr) *status = s;
  return s == Status::ok ? out.at(0) : NAN;
}

TEST(TrigonometricInverse, BothBranchesAreTheRootsOfTheClosure) {
  const Derived plus(crank_model(crank_elbow, "+")), minus(crank_model(crank_elbow, "-"));
  EXPECT_NE(plus.derivation.inverse_kinematics_equation.find("atan2(B, A)"), std::string::npos);
  for (const double x : {0.22, 0.3, 0.38775120096504817, 0.39}) {
    const std::vector<double> roots = bisected_roots(x);
    ASSERT_EQ(roots.size(), 2u) << "x = " << x;
    const double p = wrapped(ik(plus, x)), m = wrapped(ik(minus, x));
    EXPECT_NEAR(closure(p, x), 0, 1e-15) << "x = " << x;
    EXPECT_NEAR(closure(m, x), 0, 1e-15) << "x = " << x;
    const bool in_order = std::fabs(p - roots[0]) < 1e-12;
    EXPECT_NEAR(p, roots[in_order ? 0 : 1], 1e-12) << "x = " << x;
    EXPECT_NEAR(m, roots[in_order ? 1 : 0], 1e-12) << "x = " << x;
  }
  // the home pose (θ = 0.5) is on one of the branches
  const double x_home = 0.38775120096504817;
  EXPECT_TRUE(std::fabs(wrapped(ik(plus, x_home)) - 0.5) < 1e-12 || std::fabs(wrapped(ik(minus, x_home)) - 0.5) < 1e-12);
}

TEST(TrigonometricInverse, AnUnreachablePoseIsOutsideTheWorkspace) {
  const Derived plus(crank_model(crank_elbow, "+"));
  // |P| > a + l: the rod cannot reach (A² + B² < C²)
  for (const double x : {0.41, 0.5, -0.41}) {
    Status status = Status::ok;
    ik(plus, x, &status);
    EXPECT_EQ(status, Status::outside_workspace) << "x = " << x;
  }
}

TEST(TrigonometricInverse, OtherFormsAreRefusedWithTheReason) {
  struct Case {
    std::string elbow, reason;
  };
  const std::vector<Case> cases = {
      {"[a*cos(th), 0, 2*a*sin(th)]", "not k (cos² + sin²)"},   // an ellipse, not a circle
      {"[a*cos(2*th), 0, a*sin(th)]", "other than through cos th and sin th"},
      {"[a*cos(th)^2, 0, a*sin(th)]", "degree above 2"},
      {"[a*cos(th) + th/100, 0, a*sin(th)]", "other than through cos th and sin th"},
  };
  for (const Case& c : cases) {
    const Derived m(crank_model(c.elbow, "+"));
    EXPECT_TRUE(m.derivation.inverse_kinematics.empty()) << c.elbow;
    EXPECT_EQ(mechgen::find_kernel(m.derivation, KernelId::inverse_kinematics), nullptr) << c.elbow;
    EXPECT_NE(m.derivation.inverse_kinematics_note.find(c.reason), std::string::npos)
        << c.elbow << ": " << m.derivation.inverse_kinematics_note;
    EXPECT_TRUE(mechgen::try_trigonometric_inverse(m.derivation).actuated.empty()) << c.elbow;
  }
  // the right form without a branch: refused, asking for it
  const Derived no_branch(crank_model(crank_elbow, ""));
  EXPECT_TRUE(no_branch.derivation.inverse_kinematics.empty());
  EXPECT_NE(no_branch.derivation.inverse_kinematics_note.find("name its branch"), std::string::npos)
      << no_branch.derivation.inverse_kinematics_note;
}

TEST(TrigonometricInverse, AQuadraticClosureIsLeftToTheQuadraticStrategy) {
  // a slider (E on the Z axis at height th): quadratic in th, and not trigonometric
  const Derived m(crank_model("[0, 0, th]", "+"));
  ASSERT_FALSE(m.derivation.inverse_kinematics.empty()) << m.derivation.inverse_kinematics_note;
  EXPECT_NE(m.derivation.inverse_kinematics_equation.find("quadratic"), std::string::npos);
  EXPECT_TRUE(mechgen::try_trigonometric_inverse(m.derivation).actuated.empty());
}

}  // namespace

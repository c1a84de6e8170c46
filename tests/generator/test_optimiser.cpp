// check_: the optimised program of random expressions evaluates to what GiNaC evaluates, and
// the rewrites that make it cheap (shared signs, content pushed into powers, one reciprocal
// per divisor) happen.
#include "compile/dag.hpp"
#include "compile/optimiser.hpp"
#include "compile/sharing.hpp"
#include "emit/program_printer.hpp"
#include "../support/program_fixture.hpp"

#include <gtest/gtest.h>

#include <mechgen/scalar.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

namespace {

using GiNaC::ex;
using GiNaC::symbol;

using Fixture = mechgen::testing::ProgramFixture;

ex random_expression(std::mt19937& rng, const std::vector<symbol>& s, int depth) {
  std::uniform_int_distribution<int> pick(0, depth <= 0 ? 1 : 7);
  std::uniform_int_distribution<int> which(0, static_cast<int>(s.size()) - 1);
  std::uniform_int_distribution<int> small(-3, 3);
  switch (pick(rng)) {
    case 0: return s[which(rng)];
    case 1: return GiNaC::numeric(small(rng) == 0 ? 2 : small(rng), 2) * s[which(rng)];
    case 2: return random_expression(rng, s, depth - 1) + random_expression(rng, s, depth - 1);
    case 3: return random_expression(rng, s, depth - 1) - random_expression(rng, s, depth - 1);
    case 4: return random_expression(rng, s, depth - 1) * random_expression(rng, s, depth - 1);
    case 5: return GiNaC::pow(random_expression(rng, s, depth - 1), 2 + which(rng) % 3) / 4;
    case 6: return GiNaC::sqrt(GiNaC::pow(random_expression(rng, s, depth - 1), 2) + 1) / 3;
    default: return random_expression(rng, s, depth - 1) / (GiNaC::pow(random_expression(rng, s, depth - 1), 2) + 2);
  }
}

TEST(Optimiser, RandomExpressionsEvaluateLikeGinac) {
  Fixture f;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> value(-1.5, 1.5);
  const std::vector<symbol> symbols{f.a, f.b, f.x, f.y};
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<ex> outputs;
    for (int k = 0; k < 3; ++k) outputs.push_back(random_expression(rng, symbols, 4));
    const mechgen::Program p = f.program(outputs);
    const std::vector<double> at{value(rng), value(rng), value(rng), value(rng)};
    const std::vector<double> got = p.evaluate(at);
    GiNaC::exmap values{{f.a, at[0]}, {f.b, at[1]}, {f.x, at[2]}, {f.y, at[3]}};
    for (size_t k = 0; k < outputs.size(); ++k) {
      const double want = GiNaC::ex_to<GiNaC::numeric>(GiNaC::evalf(outputs[k].subs(values))).to_double();
      EXPECT_NEAR(got[k], want, 1e-12 * (1 + std::fabs(want))) << "trial " << trial << ": " << outputs[k];
    }
  }
}

TEST(Optimiser, OppositeDifferencesShareOneNode) {
  Fixture f;
  const mechgen::Program p = f.program({f.x - f.y, f.y - f.x});
  EXPECT_EQ(p.count().add, 2) << "x − y once, and its negation";
  // a(x − y) + b(y − x) = (a − b)(x − y): two differences and one product
  const mechgen::Program q = f.program({(f.x - f.y) * f.a + (f.y - f.x) * f.b});
  EXPECT_EQ(q.count().add, 2);
  EXPECT_EQ(q.count().mul, 1);
}

TEST(Optimiser, ContentGoesBackIntoPowers) {
  Fixture f;
  // GiNaC writes (x + a/2)² as ¼(2x + a)²: printed as is, that is two extra multiplications.
  const ex e = GiNaC::pow(f.x + f.a / 2, 2);
  const mechgen::Program p = f.program({e});
  EXPECT_EQ(p.count().mul, 2) << "a/2 and the square";
  EXPECT_EQ(p.count().add, 1);
}

TEST(Optimiser, OneReciprocalPerDivisor) {
  Fixture f;
  const ex d = f.x * f.x + f.y;
  const mechgen::Program p = f.program({f.a / d, f.b / d, (f.a + f.b) / d});
  EXPECT_EQ(p.count().div, 1);
  const mechgen::Program single = f.program({f.a / d});
  EXPECT_EQ(single.count().div, 1);
  EXPECT_EQ(single.count().mul, 1);
}

TEST(Optimiser, ScalesThatCancelAsRadicalsLeaveNoTerm) {
  // (3 + √3)√6 + (√3 − 3)√6 − 6√2 is 0, which GiNaC does not see (√3·√6 is not 3√2 to it).
  // Kept, such a scale became a divisor: a baked six-leg platform's inverse dynamics had the
  // constant −3.8e78, −inf in float. x times it must vanish from the sum.
  Fixture f;
  const ex c1 = (3 + GiNaC::sqrt(ex(3))) * GiNaC::sqrt(ex(6)), c2 = (GiNaC::sqrt(ex(3)) - 3) * GiNaC::sqrt(ex(6));
  const ex c3 = -6 * GiNaC::sqrt(ex(2));
  ASSERT_FALSE((c1 + c2 + c3).is_zero()) << "GiNaC simplifies this now: the test needs another zero";
  const mechgen::Program p = f.program({c1 * f.x + c2 * f.x + c3 * f.x + f.y, f.a * f.y + (c1 + c2 + c3) * f.x * f.y});
  EXPECT_EQ(p.outputs.front(), 3) << "the input node of y (slot 3)";
  EXPECT_EQ(p.count().total(), 1) << "a·y alone";
  const std::vector<double> at{0.5, -1.0, 0.25, 2.0};
  EXPECT_EQ(p.evaluate(at).front(), 2.0);
  EXPECT_EQ(p.evaluate(at).back(), 1.0);
}

/// The divisor of the program's first division (a/d, or a·(1/d)); −1 when it has none.
int first_divisor(const mechgen::Program& p) {
  for (const mechgen::Node& n : p.nodes)
    if (n.op == mechgen::Node::Op::div || n.op == mechgen::Node::Op::recip) return n.args.back();
  return -1;
}

TEST(Optimiser, DivisorsThatCannotBeZeroAreKnown) {
  // ≥ a positive constant in IEEE arithmetic (or NaN): a positive constant plus non-negative
  // terms, a root of that; a sum of squares alone underflows to 0, a subtraction may cancel
  Fixture f;
  auto bounded = [&](const ex& d) {
    const mechgen::Program p = f.program({f.a / d});
    const int divisor = first_divisor(p);
    return divisor >= 0 && p.bounded_away_from_zero()[divisor] != 0;
  };
  EXPECT_TRUE(bounded(1 + f.x * f.x + f.y * f.y));
  EXPECT_TRUE(bounded(ex(3) / 2 + GiNaC::pow(f.x * f.b, 2) + GiNaC::pow(f.x - f.y, 2)));
  EXPECT_TRUE(bounded(GiNaC::sqrt(2 + f.x * f.x) + f.y * f.y));
  EXPECT_FALSE(bounded(f.x * f.x + f.y * f.y)) << "no positive term: it underflows to 0";
  EXPECT_FALSE(bounded(1 + f.x * f.x - f.y * f.y)) << "a subtraction";
  EXPECT_FALSE(bounded(1 + f.x * f.y)) << "x·y may be negative";
  EXPECT_FALSE(bounded(f.x * f.x - 1)) << "a negative constant";
  EXPECT_FALSE(bounded(1 + f.x)) << "x may be −1";
}

TEST(Optimiser, NoZeroCheckOfADivisorThatCannotBeZero) {
  // the kernel would test 1 + x² == 0, which never holds: the printer leaves the test out
  Fixture f;
  auto printed = [&](const ex& e) {
    const mechgen::Program p = f.program({e});
    mechgen::Printer out;
    mechgen::ProgramPrinter printer(out, p);
    printer.declare_arrays({"in"}, true);
    printer.print("out");
    return out.text();
  };
  const std::string bounded = printed(f.a / (1 + f.x * f.x)), unbounded = printed(f.a / (f.y + f.x * f.x));
  EXPECT_EQ(bounded.find("== T(0)"), std::string::npos) << bounded;
  EXPECT_NE(unbounded.find("== T(0)"), std::string::npos) << unbounded;
}

TEST(Optimiser, IndependentSquareRootsArePrintedInPairs) {
  Fixture f;
  auto printed = [&](const std::vector<ex>& outputs) {
    const mechgen::Program p = f.program(outputs);
    mechgen::Printer out;
    mechgen::ProgramPrinter printer(out, p);
    printer.declare_arrays({"in"}, true);
    printer.print("out");
    return out.text();
  };
  auto count = [](const std::string& text, const std::string& what) {
    int n = 0;
    for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  };
  // three legs: one pair and one root
  const std::string legs = printed({GiNaC::sqrt(f.a - f.x * f.x), GiNaC::sqrt(f.a - f.y * f.y), GiNaC::sqrt(f.b - f.x * f.y)});
  EXPECT_EQ(count(legs, "::mechgen::sqrt_pair("), 1) << legs;
  EXPECT_EQ(count(legs, " = sqrt("), 1) << legs;
  // a root of a root cannot wait for it
  const std::string nested = printed({GiNaC::sqrt(1 + GiNaC::sqrt(f.x * f.x + f.a))});
  EXPECT_EQ(count(nested, "sqrt_pair"), 0) << nested;
  EXPECT_EQ(count(nested, " = sqrt("), 2) << nested;
}

TEST(Optimiser, TheKernelsRootsAreTheIeeeRootsBitForBit) {
  // mechgen::sqrt and mechgen::sqrt_pair (runtime/mechgen/scalar.hpp) against <cmath>'s
  const double tiny = std::numeric_limits<double>::denorm_min(), inf = HUGE_VAL, nan = std::nan("");
  for (double a : {2.0, 0.0, -0.0, -1.0, tiny, inf, nan, 1e300, 0.09}) {
    const double root = mechgen::sqrt(a), expected = std::sqrt(a);
    const float root_f = mechgen::sqrt(static_cast<float>(a)), expected_f = std::sqrt(static_cast<float>(a));
    EXPECT_EQ(std::memcmp(&root, &expected, sizeof root), 0) << a;
    EXPECT_EQ(std::memcmp(&root_f, &expected_f, sizeof root_f), 0) << a;
    for (double b : {3.0, -4.0, tiny, nan, 0.0}) {
      const mechgen::root_pair<double> r = mechgen::sqrt_pair(a, b);
      const double ra = std::sqrt(a), rb = std::sqrt(b);
      EXPECT_EQ(std::memcmp(&r.first, &ra, sizeof ra), 0) << a;
      EXPECT_EQ(std::memcmp(&r.second, &rb, sizeof rb), 0) << b;
      const mechgen::root_pair<float> g = mechgen::sqrt_pair(static_cast<float>(a), static_cast<float>(b));
      const float ga = std::sqrt(static_cast<float>(a)), gb = std::sqrt(static_cast<float>(b));
      EXPECT_EQ(std::memcmp(&g.first, &ga, sizeof ga), 0) << a;
      EXPECT_EQ(std::memcmp(&g.second, &gb, sizeof gb), 0) << b;
    }
  }
}

TEST(Optimiser, ParameterOnlyPartsOfSumsAreShared) {
  Fixture f;
  // x + (a − b)/2 and y − (a − b)/2 share a − b and (a − b)/2.
  const mechgen::Program p = f.program({GiNaC::pow(f.x + f.a / 2 - f.b / 2, 2), f.y - f.a / 2 + f.b / 2});
  EXPECT_EQ(p.count().add, 3) << "a − b, x + h, y − h";
  EXPECT_EQ(p.count().mul, 2) << "h = ½(a − b), the square";
}

TEST(Optimiser, IntegerPowersAreProductsAndHalvesAreRoots) {
  Fixture f;
  const mechgen::Program p = f.program({GiNaC::pow(f.x, 4), GiNaC::sqrt(f.y), GiNaC::pow(f.y, GiNaC::numeric(-1, 2))});
  EXPECT_EQ(p.count().mul, 2) << "x² and (x²)²";
  EXPECT_EQ(p.count().sqrt, 1);
  EXPECT_EQ(p.count().div, 1);
  EXPECT_EQ(p.count().other, 0) << "no pow() call";
}

TEST(Optimiser, ATermAddedAndSubtractedCancels) {
  // s = x + 3y, then s − 3y: the sum holds 3y as a node and the difference subtracts y scaled
  // by 3; it is x, with neither x + 3y nor a subtraction computed (capaman's forward
  // kinematics had t166 = t45 + t165; t167 = t166 - t165).
  Fixture f;
  const symbol s("s");
  const mechgen::Program p = f.program_with(s, f.x + 3 * f.y, {s - 3 * f.y});
  EXPECT_EQ(p.count().total(), 0);
  EXPECT_EQ(p.outputs.front(), 2) << "the input node of x (slot 2)";
  const std::vector<double> at{0.5, -1.0, 0.25, 2.0};
  EXPECT_EQ(p.evaluate(at).front(), 0.25);
  // inside a product: b·(s − 3y) + a is b·x + a
  const mechgen::Program q = f.program_with(s, f.x + 3 * f.y, {f.b * (s - 3 * f.y) + f.a});
  EXPECT_EQ(q.count().add, 1);
  EXPECT_EQ(q.count().mul, 1);
  // a term that only partly cancels leaves the sum as it was: s − y is one subtraction
  const mechgen::Program r = f.program_with(s, f.x + 3 * f.y, {s - f.y});
  EXPECT_EQ(r.count().add, 2) << "x + 3y, then − y";
}

TEST(Dag, IdenticalOperationsAreOneNodeWithTypedData) {
  Fixture f;
  mechgen::Dag dag(f.leaves);
  EXPECT_EQ(dag.node(2).input_slot(), 2);
  EXPECT_EQ(mechgen::data_text(dag.node(0), f.leaves), "p.a") << "an input hashes its spelling";
  const int half = dag.constant(GiNaC::numeric(1, 2));
  EXPECT_EQ(dag.constant(GiNaC::numeric(2, 4)), half);
  EXPECT_EQ(dag.node(half).constant().text, "1/2");
  EXPECT_EQ(dag.make_product({2, 3}), dag.make_product({3, 2})) << "x·y and y·x";
  mechgen::Node sine;
  sine.op = mechgen::Node::Op::function;
  sine.data = mechgen::FunctionRef{mechgen::find_function("sin")};
  sine.args = {2};
  const int id = dag.intern(sine);
  EXPECT_EQ(dag.intern(sine), id);
  EXPECT_EQ(dag.node(id).function().c_name, "sin");
  EXPECT_THROW((void)dag.node(id).solve(), std::bad_variant_access);
}

TEST(Sharing, PairsCommonToSeveralSumsAreComputedOnce) {
  Fixture f;
  mechgen::Dag dag(f.leaves);
  // x + y + a and x + y − b (distinct nodes of three arguments) share x + y
  const mechgen::Ref s = dag.make_sum({{2, 1}, {3, 1}, {0, 1}}), t = dag.make_sum({{2, 1}, {3, 1}, {1, -1}});
  dag.program().outputs = {dag.materialise(s), dag.materialise(t)};
  EXPECT_EQ(dag.program().count().add, 4);
  mechgen::share_pairs(dag, mechgen::Node::Op::add);
  EXPECT_EQ(dag.program().count().add, 3);
  const std::vector<double> v = dag.program().evaluate({0.5, -1.0, 0.25, 2.0});
  EXPECT_DOUBLE_EQ(v[0], 2.75);
  EXPECT_DOUBLE_EQ(v[1], 3.25);
}

}  // namespace

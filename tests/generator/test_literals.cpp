// exam_: make_literal gives the double and the float nearest to an exact value (checked here
// by exact rational reasoning: the result's rounding interval contains the value), its texts
// read back exactly, spell_constant's two spellings.
// check_: shortest_double round-trips and is the shortest %.*g, on seeded random doubles.
#include "emit/literals.hpp"

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

namespace {

using GiNaC::ex;
using GiNaC::numeric;

/// The exact rational value of a finite double (or float widened to double), built from its
/// bit pattern rather than frexp, independently of the code under test.
numeric exact(double d) {
  std::uint64_t bits;
  std::memcpy(&bits, &d, sizeof bits);
  const bool negative = bits >> 63;
  const int biased = static_cast<int>((bits >> 52) & 0x7ff);
  std::uint64_t mantissa = bits & ((std::uint64_t{1} << 52) - 1);
  int exponent;
  if (biased == 0) {
    exponent = -1074;  // subnormal (or zero)
  } else {
    mantissa |= std::uint64_t{1} << 52;
    exponent = biased - 1075;
  }
  const numeric m(std::to_string(mantissa).c_str());
  const numeric value = m * GiNaC::pow(numeric(2), numeric(exponent));
  return negative ? -value : value;
}

/// Whether `candidate` is a nearest double to `value`: no neighbour is strictly closer
/// (`value` given as an exact number or a 60-digit approximation).
bool nearest_double(double candidate, const numeric& value) {
  const numeric here = GiNaC::abs(exact(candidate) - value);
  for (double n : {std::nextafter(candidate, -INFINITY), std::nextafter(candidate, INFINITY)})
    if (std::isfinite(n) && GiNaC::abs(exact(n) - value) < here) return false;
  return true;
}

bool nearest_float(float candidate, const numeric& value) {
  const numeric here = GiNaC::abs(exact(candidate) - value);
  for (float n : {std::nextafter(candidate, -INFINITY), std::nextafter(candidate, INFINITY)})
    if (std::isfinite(n) && GiNaC::abs(exact(n) - value) < here) return false;
  return true;
}

numeric approximate(const ex& e) {
  const long saved = GiNaC::Digits;
  GiNaC::Digits = 80;
  const numeric v = GiNaC::ex_to<numeric>(GiNaC::evalf(e));
  GiNaC::Digits = saved;
  return v;
}

double read_double(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  EXPECT_EQ(*end, '\0') << "trailing characters in " << text;
  return v;
}

float read_float(const std::string& text) {
  EXPECT_FALSE(text.empty());
  EXPECT_EQ(text.back(), 'f') << text;
  const std::string digits = text.substr(0, text.size() - 1);
  char* end = nullptr;
  const float v = std::strtof(digits.c_str(), &end);
  EXPECT_EQ(*end, '\0') << "trailing characters in " << text;
  return v;
}

/// A C++ floating literal needs a '.' or an exponent (otherwise 2 / 3 is integer division).
bool is_floating_literal(const std::string& text) {
  return text.find_first_of(".eE") != std::string::npos;
}

/// The number of significant digits of a %g-style decimal ("-1.25e-07" → 3).
int significant_digits(const std::string& text) {
  std::string mantissa = text.substr(0, text.find_first_of("eE"));
  std::string digits;
  for (char c : mantissa)
    if (c >= '0' && c <= '9') digits += c;
  const size_t first = digits.find_first_not_of('0');
  if (first == std::string::npos) return 1;  // zero
  digits = digits.substr(first);
  const size_t last = digits.find_last_not_of('0');
  return static_cast<int>(last + 1);
}

/// Every property make_literal promises, for a value whose nearest double and float are known.
void expect_literal(const ex& value, double want_double, float want_float, bool want_exact) {
  const mechgen::Literal l = mechgen::make_literal(value);
  EXPECT_EQ(l.as_double, want_double) << value << ": got " << l.double_text;
  EXPECT_EQ(l.as_float, want_float) << value << ": got " << l.float_text;
  EXPECT_EQ(l.exact_in_both, want_exact) << value;
  EXPECT_EQ(read_double(l.double_text), l.as_double) << l.double_text;
  EXPECT_EQ(read_float(l.float_text), l.as_float) << l.float_text;
  EXPECT_TRUE(is_floating_literal(l.double_text)) << l.double_text;
  EXPECT_TRUE(is_floating_literal(l.float_text)) << l.float_text;
}

TEST(Literal, OneThirdIsTheCorrectlyRoundedQuotient) {
  // IEEE division is correctly rounded: 1.0 / 3.0 is the nearest double to 1/3.
  const ex third = numeric(1, 3);
  expect_literal(third, 1.0 / 3.0, 1.0f / 3.0f, false);
  expect_literal(-third, -1.0 / 3.0, -1.0f / 3.0f, false);
  EXPECT_TRUE(nearest_double(1.0 / 3.0, numeric(1, 3)));
}

TEST(Literal, DecimalsAreWhatTheCompilerReadsForThem) {
  // The compiler rounds a decimal literal to nearest: 0.1 and 0.1f are the nearest to 1/10.
  expect_literal(numeric(1, 10), 0.1, 0.1f, false);
  expect_literal(numeric(-7, 1000), -0.007, -0.007f, false);
  // 1e-300 is far below the float range: its nearest float is +0 (half the smallest
  // subnormal float, 2^-150, is ~7e-46).
  expect_literal(GiNaC::pow(numeric(10), -300), 1e-300, 0.0f, false);
  expect_literal(GiNaC::pow(numeric(10), 30), 1e30, 1e30f, false);
}

TEST(Literal, SqrtThreeOverSixIsNearestInBothPrecisions) {
  const ex value = GiNaC::sqrt(ex(3)) / 6;
  const mechgen::Literal l = mechgen::make_literal(value);
  // Exact criterion: with v = √3/6, v² = 1/12. A double d is nearest iff the midpoints to its
  // neighbours, squared, bracket 1/12 (all positive numbers, so squaring keeps the order).
  auto brackets = [](const numeric& lo_mid, const numeric& hi_mid) {
    const numeric target(1, 12);
    return lo_mid * lo_mid < target && target < hi_mid * hi_mid;
  };
  const double d = l.as_double;
  EXPECT_TRUE(brackets((exact(d) + exact(std::nextafter(d, 0.0))) / 2, (exact(d) + exact(std::nextafter(d, 1.0))) / 2))
      << l.double_text;
  const float f = l.as_float;
  EXPECT_TRUE(brackets((exact(f) + exact(std::nextafter(f, 0.0f))) / 2, (exact(f) + exact(std::nextafter(f, 1.0f))) / 2))
      << l.float_text;
  // And the long double computation agrees (sqrtl is correctly rounded to 64 bits).
  EXPECT_EQ(d, static_cast<double>(std::sqrt(3.0L) / 6.0L));
  EXPECT_FALSE(l.exact_in_both);
  EXPECT_EQ(read_double(l.double_text), d);
  EXPECT_EQ(read_float(l.float_text), f);
}

TEST(Literal, PiIsTheWellKnownNearestDouble) {
  // π = 0x1.921fb54442d18469898c...p+1: the nearest double is 0x1.921fb54442d18p+1 and the
  // nearest float 0x1.921fb6p+1 (the float bits 0x40490fdb).
  expect_literal(GiNaC::Pi, 0x1.921fb54442d18p+1, 0x1.921fb6p+1f, false);
}

TEST(Literal, ValuesExactInFloatAreExactInBoth) {
  expect_literal(numeric(2), 2.0, 2.0f, true);
  expect_literal(numeric(-3), -3.0, -3.0f, true);
  expect_literal(numeric(0), 0.0, 0.0f, true);
  expect_literal(numeric(3, 4), 0.75, 0.75f, true);
  expect_literal(numeric(1, 1024), 0x1p-10, 0x1p-10f, true);
  // 1 + 2⁻²³: the float just above 1.
  expect_literal(1 + GiNaC::pow(numeric(2), -23), 1 + 0x1p-23, 1 + 0x1p-23f, true);
  // 2⁻¹⁴⁹: the smallest subnormal float.
  expect_literal(GiNaC::pow(numeric(2), -149), 0x1p-149, 0x1p-149f, true);
}

TEST(Literal, ExactInDoubleOnly) {
  // 2²⁴ + 1 is a double but halfway between the floats 2²⁴ and 2²⁴ + 2: ties go to the even
  // mantissa, 2²⁴.
  expect_literal(numeric(16777217), 16777217.0, 16777216.0f, false);
  // 1 + 2⁻⁵²: a double, not a float (nearest float 1).
  expect_literal(1 + GiNaC::pow(numeric(2), -52), 1 + 0x1p-52, 1.0f, false);
}

TEST(Literal, TiesGoToEven) {
  // 1 + 2⁻⁵³ is halfway between 1 and 1 + 2⁻⁵²: the even mantissa is 1.
  expect_literal(1 + GiNaC::pow(numeric(2), -53), 1.0, 1.0f, false);
  // 1 + 3·2⁻⁵³ is halfway between 1 + 2⁻⁵² (odd) and 1 + 2⁻⁵¹ (even).
  expect_literal(1 + 3 * GiNaC::pow(numeric(2), -53), 1 + 0x1p-51, 1.0f, false);
  // Just above a tie, the upper neighbour.
  expect_literal(1 + GiNaC::pow(numeric(2), -53) + GiNaC::pow(numeric(2), -120), 1 + 0x1p-52, 1.0f, false);
}

TEST(Literal, FloatIsNotRoundedTwice) {
  // v = 1 + 2⁻²⁴ + 2⁻⁶⁰: its nearest double is 1 + 2⁻²⁴, a float tie that (double → float)
  // would round down to 1. The nearest float to v itself is 1 + 2⁻²³.
  const ex v = 1 + GiNaC::pow(numeric(2), -24) + GiNaC::pow(numeric(2), -60);
  expect_literal(v, 1 + 0x1p-24, 1 + 0x1p-23f, false);
  EXPECT_EQ(static_cast<float>(1 + 0x1p-24), 1.0f) << "the premise: rounding twice gives 1";
}

TEST(Literal, RandomRationalsAreNearest) {
  std::mt19937_64 rng(20240611);
  std::uniform_int_distribution<long> numerator(-1000000000L, 1000000000L);
  std::uniform_int_distribution<long> denominator(1, 999999937L);
  for (int trial = 0; trial < 300; ++trial) {
    const numeric v(numerator(rng), denominator(rng));
    const mechgen::Literal l = mechgen::make_literal(v);
    EXPECT_TRUE(nearest_double(l.as_double, v)) << v << " → " << l.double_text;
    EXPECT_TRUE(nearest_float(l.as_float, v)) << v << " → " << l.float_text;
    EXPECT_EQ(read_double(l.double_text), l.as_double);
    EXPECT_EQ(read_float(l.float_text), l.as_float);
    // exact_in_both iff both roundings are exact
    EXPECT_EQ(l.exact_in_both, exact(l.as_double) == v && exact(l.as_float) == v) << v;
  }
  for (int trial = 0; trial < 100; ++trial) {  // square roots: irrational, given to 80 digits
    const long n = std::abs(numerator(rng)) + 2;
    const ex e = GiNaC::sqrt(ex(numeric(n))) / 7;
    if (GiNaC::is_a<numeric>(e)) continue;  // a perfect square
    const mechgen::Literal l = mechgen::make_literal(e);
    EXPECT_TRUE(nearest_double(l.as_double, approximate(e))) << e << " → " << l.double_text;
    EXPECT_TRUE(nearest_float(l.as_float, approximate(e))) << e << " → " << l.float_text;
    EXPECT_FALSE(l.exact_in_both);
  }
}

TEST(Literal, NonRealOrSymbolicValuesAreRejected) {
  EXPECT_THROW(mechgen::make_literal(GiNaC::sqrt(ex(-1))), std::runtime_error);
  EXPECT_THROW(mechgen::make_literal(GiNaC::symbol("x")), std::runtime_error);
}

// Found by this file: beyond the float range make_literal once cast out of range (undefined
// behaviour) and printed "inff", which is no C++ literal.
// Beyond the float range the nearest float is FLT_MAX up to the midpoint between FLT_MAX and
// 2^128 (= FLT_MAX + 2^103), infinity from there on (IEEE 754 round to nearest); infinity is
// spelled HUGE_VALF, a float constant expression of <cmath> (a float kernel that meets such a
// constant returns non_finite). Beyond the double range make_literal throws.
TEST(Literal, FloatOutOfRangeIsTheNearestFloatAndCompiles) {
  const numeric flt_max = numeric(2).power(128) - numeric(2).power(104);  // (2 − 2⁻²³)·2¹²⁷
  const numeric midpoint = flt_max + numeric(2).power(103);
  const mechgen::Literal below = mechgen::make_literal(midpoint - 1);
  EXPECT_EQ(below.as_float, FLT_MAX);
  EXPECT_EQ(read_float(below.float_text), FLT_MAX) << below.float_text;
  for (const numeric& beyond : {midpoint, numeric("1e39"), numeric("1e300")}) {
    const mechgen::Literal l = mechgen::make_literal(beyond);
    EXPECT_TRUE(std::isinf(l.as_float) && l.as_float > 0);
    EXPECT_EQ(l.float_text, "HUGE_VALF");
    EXPECT_FALSE(l.exact_in_both);
    EXPECT_EQ(mechgen::make_literal(-beyond).float_text, "-HUGE_VALF");
  }
  EXPECT_EQ(mechgen::make_literal(numeric("1e300")).as_double, 1e300);
  EXPECT_THROW(mechgen::make_literal(numeric(10).power(400)), std::runtime_error);
}

TEST(Literal, FloatTextIsShortest) {
  for (const ex& v : {ex(numeric(1, 3)), ex(numeric(1, 10)), GiNaC::sqrt(ex(3)) / 6, ex(GiNaC::Pi)}) {
    const mechgen::Literal l = mechgen::make_literal(v);
    const int digits = significant_digits(l.float_text.substr(0, l.float_text.size() - 1));
    for (int p = 1; p < digits; ++p) {
      char buffer[400];
      std::snprintf(buffer, sizeof buffer, "%.*g", p, static_cast<double>(l.as_float));
      EXPECT_NE(std::strtof(buffer, nullptr), l.as_float) << l.float_text << " is not the shortest: " << buffer;
    }
  }
  EXPECT_EQ(mechgen::make_literal(numeric(1, 3)).float_text, "0.33333334f");  // 8 digits, by hand
}

TEST(Literal, SpellConstant) {
  // exact values: the scalar type's conversion of the shortest integer or decimal
  EXPECT_EQ(mechgen::spell_constant(mechgen::make_literal(numeric(2))), "T(2)");
  EXPECT_EQ(mechgen::spell_constant(mechgen::make_literal(numeric(-3))), "T(-3)");
  EXPECT_EQ(mechgen::spell_constant(mechgen::make_literal(numeric(0))), "T(0)");
  EXPECT_EQ(mechgen::spell_constant(mechgen::make_literal(numeric(1, 2))), "T(0.5)");
  EXPECT_EQ(mechgen::spell_constant(mechgen::make_literal(numeric(-3, 4))), "T(-0.75)");
  // inexact values: both nearest values, each in its own precision
  EXPECT_EQ(mechgen::spell_constant(mechgen::make_literal(numeric(1, 10))), "::mechgen::constant<T>(0.1, 0.1f)");
  EXPECT_EQ(mechgen::spell_constant(mechgen::make_literal(numeric(16777217))),
            "::mechgen::constant<T>(16777217.0, 16777216.0f)");
  const mechgen::Literal l = mechgen::make_literal(GiNaC::sqrt(ex(3)) / 6);
  const std::string s = mechgen::spell_constant(l);
  const std::string prefix = "::mechgen::constant<T>(";
  ASSERT_EQ(s.compare(0, prefix.size(), prefix), 0) << s;
  ASSERT_EQ(s.back(), ')');
  const std::string args = s.substr(prefix.size(), s.size() - prefix.size() - 1);
  const size_t comma = args.find(", ");
  ASSERT_NE(comma, std::string::npos) << s;
  EXPECT_EQ(read_double(args.substr(0, comma)), l.as_double);
  EXPECT_EQ(read_float(args.substr(comma + 2)), l.as_float);
}

/// Every property shortest_double promises, for one value.
void expect_shortest(double value) {
  const std::string text = mechgen::shortest_double(value);
  char* end = nullptr;
  const double back = std::strtod(text.c_str(), &end);
  ASSERT_EQ(*end, '\0') << text;
  EXPECT_EQ(back, value) << text;
  EXPECT_EQ(std::signbit(back), std::signbit(value)) << text;
  EXPECT_TRUE(is_floating_literal(text)) << text;
  const int digits = significant_digits(text);
  for (int p = 1; p < digits; ++p) {
    char buffer[400];
    std::snprintf(buffer, sizeof buffer, "%.*g", p, value);
    EXPECT_NE(std::strtod(buffer, nullptr), value) << text << " is not the shortest: " << buffer;
  }
}

TEST(Literal, ShortestDoubleExamples) {
  EXPECT_EQ(mechgen::shortest_double(0.1), "0.1");
  EXPECT_EQ(mechgen::shortest_double(0.5), "0.5");
  EXPECT_EQ(mechgen::shortest_double(2.0), "2.0");
  EXPECT_EQ(mechgen::shortest_double(-3.0), "-3.0");
  EXPECT_EQ(mechgen::shortest_double(0.0), "0.0");
  EXPECT_EQ(mechgen::shortest_double(-0.0), "-0.0");
  EXPECT_EQ(mechgen::shortest_double(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(mechgen::shortest_double(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(mechgen::shortest_double(std::numeric_limits<double>::denorm_min()), "5e-324");
  EXPECT_EQ(mechgen::shortest_double(DBL_MAX), "1.7976931348623157e+308");
  for (double v : {1e-300, 1e300, 100.0, 123456789.0, DBL_MIN, -DBL_MIN, 0x1p-1070, 9007199254740993.0})
    expect_shortest(v);
}

TEST(Literal, ShortestDoubleRoundTripsOnRandomDoubles) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> unit(-10, 10);
  int checked = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    double value;
    if (trial % 2 == 0) {  // any bit pattern: every exponent, subnormals included
      const std::uint64_t bits = rng();
      std::memcpy(&value, &bits, sizeof value);
      if (!std::isfinite(value)) continue;
    } else {  // the values kernels meet
      value = unit(rng);
    }
    expect_shortest(value);
    ++checked;
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_GT(checked, 19000);
}

}  // namespace

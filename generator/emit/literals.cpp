#include "emit/literals.hpp"

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace mechgen {

using GiNaC::ex_to;
using GiNaC::numeric;

std::string shortest_double(double value) {
  char buffer[64];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof buffer, "%.*g", precision, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  std::string text = buffer;
  // A C++ floating literal needs a '.' or an exponent.
  if (text.find_first_of(".en") == std::string::npos) text += ".0";
  return text;
}

namespace {

std::string shortest_float(float value) {
  char buffer[64];
  for (int precision = 1; precision <= 9; ++precision) {
    std::snprintf(buffer, sizeof buffer, "%.*g", precision, static_cast<double>(value));
    if (std::strtof(buffer, nullptr) == value) break;
  }
  std::string text = buffer;
  if (text.find_first_of(".en") == std::string::npos) text += ".0";
  return text + "f";
}

numeric exact_of(double d) {
  // Every finite double is a dyadic rational; rebuild it exactly from its mantissa.
  int exponent = 0;
  const double mantissa = std::frexp(d, &exponent);
  const long long integer = static_cast<long long>(std::ldexp(mantissa, 53));
  return numeric(integer) * GiNaC::pow(numeric(2), numeric(exponent - 53));
}

/// The float nearest to `exact` (whose nearest double is d), as IEEE rounding to nearest
/// gives it: beyond FLT_MAX, FLT_MAX up to the midpoint to 2^128 and infinity from there.
float nearest_float(double d, const numeric& exact) {
  if (std::fabs(d) > static_cast<double>(FLT_MAX)) {
    const numeric midpoint = exact_of(static_cast<double>(FLT_MAX)) + numeric(2).power(103);
    const float magnitude = GiNaC::abs(exact) >= midpoint ? HUGE_VALF : FLT_MAX;
    return d < 0 ? -magnitude : magnitude;
  }
  float f = static_cast<float>(d);
  for (float candidate : {std::nextafter(f, -INFINITY), std::nextafter(f, INFINITY)})
    if (std::isfinite(candidate) && GiNaC::abs(exact_of(candidate) - exact) < GiNaC::abs(exact_of(f) - exact))
      f = candidate;
  return f;
}

}  // namespace

Literal make_literal(const GiNaC::ex& exact_value) {
  const long saved = GiNaC::Digits;
  GiNaC::Digits = 60;
  const GiNaC::ex approximation = GiNaC::evalf(exact_value);
  GiNaC::Digits = saved;
  if (!GiNaC::is_a<numeric>(approximation) || !ex_to<numeric>(approximation).is_real())
    throw std::runtime_error("a constant is not a real number");
  const numeric v = ex_to<numeric>(approximation);
  const numeric exact = GiNaC::is_a<numeric>(exact_value) ? ex_to<numeric>(exact_value) : v;
  Literal literal;
  // The nearest double: CLN's conversion, checked against its neighbours.
  double d = v.to_double();
  if (!std::isfinite(d)) throw std::runtime_error("a constant is outside the range of double");
  for (double candidate : {std::nextafter(d, -INFINITY), std::nextafter(d, INFINITY)})
    if (std::isfinite(candidate) && GiNaC::abs(exact_of(candidate) - exact) < GiNaC::abs(exact_of(d) - exact))
      d = candidate;
  const float f = nearest_float(d, exact);
  literal.as_double = d;
  literal.as_float = f;
  literal.double_text = shortest_double(d);
  // a float kernel that meets this constant computes with infinity, and so returns non_finite
  literal.float_text = std::isinf(f) ? (f < 0 ? "-HUGE_VALF" : "HUGE_VALF") : shortest_float(f);
  literal.exact_in_both = GiNaC::is_a<numeric>(exact_value) && std::isfinite(f) && (exact_of(d) - exact).is_zero() &&
                          (exact_of(static_cast<double>(f)) - exact).is_zero();
  return literal;
}

std::string spell_constant(const Literal& literal) {
  if (literal.exact_in_both) {
    const double d = literal.as_double;
    if (d == std::floor(d) && std::fabs(d) < 1e6) {
      char buffer[32];
      std::snprintf(buffer, sizeof buffer, "T(%.0f)", d);
      return buffer;
    }
    return "T(" + literal.double_text + ")";
  }
  return "::mechgen::constant<T>(" + literal.double_text + ", " + literal.float_text + ")";
}

}  // namespace mechgen

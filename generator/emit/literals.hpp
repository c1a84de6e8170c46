// Lossless constants (CasADi's rule): every constant is printed as the double and the float
// nearest to its exact value, from GiNaC's exact number, never by rounding twice.
#pragma once

#include <ginac/ginac.h>

#include <string>

namespace mechgen {

struct Literal {
  double as_double = 0;
  float as_float = 0;
  std::string double_text;  ///< round-trips: strtod(double_text) == as_double
  std::string float_text;   ///< round-trips, with an f suffix; HUGE_VALF beyond the float range
  bool exact_in_both = false;  ///< the value is exactly representable in float and double
};

/// The nearest double and float to an exact, symbol-free value (e.g. sqrt(3)/6). Throws
/// std::runtime_error when the value is not real or beyond the range of double.
Literal make_literal(const GiNaC::ex& exact_value);

/// How a kernel spells the constant in a template on T: "T(2)" when exact, otherwise
/// "::mechgen::constant<T>(0.28867513459481287, 0.288675129f)".
std::string spell_constant(const Literal& literal);

/// The shortest decimal that reads back as exactly `value` (as strtod does).
std::string shortest_double(double value);

}  // namespace mechgen

// Numeric literals of a model file: the hand-written decimal scanner (scan_decimal, trimmed)
// and parse_exact_number, which turns a literal into an exact rational within a double's range.
#include "load/internal.hpp"
#include "load/loader.hpp"

namespace mechgen {

using GiNaC::numeric;

namespace load_detail {

namespace {

/// The exact bounds of a finite double: the largest, and the smallest subnormal.
const numeric& largest_double() {
  static const numeric value = (numeric(2).power(53) - 1) * numeric(2).power(971);
  return value;
}
const numeric& smallest_double() {
  static const numeric value = numeric(2).power(-1074);
  return value;
}

}  // namespace

std::string scan_decimal(std::string_view text, Decimal& d) {
  size_t i = 0;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) d.negative = text[i++] == '-';
  size_t integer = 0, fraction = 0;
  std::string all;
  while (i < text.size() && is_digit(text[i])) all += text[i++], ++integer;
  if (i < text.size() && text[i] == '.') {
    ++i;
    while (i < text.size() && is_digit(text[i])) all += text[i++], ++fraction;
  }
  if (integer + fraction == 0) return "not a number";
  if (all.size() > limits::literal_digits)
    return "a number has at most " + std::to_string(limits::literal_digits) + " digits";
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    bool negative = false;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) negative = text[i++] == '-';
    if (i == text.size() || !is_digit(text[i])) return "not a number";
    long e = 0;
    while (i < text.size() && is_digit(text[i])) {
      e = e * 10 + (text[i++] - '0');
      if (e > limits::literal_exponent)
        return "a number's exponent is at most " + std::to_string(limits::literal_exponent) +
               " in magnitude";
    }
    d.exponent = negative ? -e : e;
  }
  if (i != text.size()) return "not a number";
  const size_t first = all.find_first_not_of('0');
  d.digits = first == std::string::npos ? "" : all.substr(first);
  d.fraction_digits = static_cast<long>(fraction);
  return "";
}

std::string trimmed(const std::string& text) {
  size_t a = 0, b = text.size();
  while (a < b && is_space(text[a])) ++a;
  while (b > a && is_space(text[b - 1])) --b;
  return text.substr(a, b - a);
}

}  // namespace load_detail

using load_detail::Decimal;
using load_detail::scan_decimal;
using load_detail::trimmed;

bool parse_exact_number(const std::string& raw, numeric& value, std::string* why) {
  auto reject = [&](const std::string& reason) {
    if (why) *why = reason;
    return false;
  };
  const std::string text = trimmed(raw);
  numeric result;
  const size_t slash = text.find('/');
  if (slash != std::string::npos) {  // n/d, both integers
    Decimal n, d;
    const std::string a = trimmed(text.substr(0, slash)), b = trimmed(text.substr(slash + 1));
    const std::string reason_a = scan_decimal(a, n), reason_b = scan_decimal(b, d);
    if (!reason_a.empty()) return reject(reason_a);
    if (!reason_b.empty()) return reject(reason_b);
    if (n.fraction_digits || n.exponent || d.fraction_digits || d.exponent || d.negative ||
        a.find_first_of(".eE") != std::string::npos || b.find_first_of(".eE+") != std::string::npos)
      return reject("a fraction is integer/integer");
    if (d.digits.empty()) return reject("division by zero");
    result = numeric(("0" + n.digits).c_str()) / numeric(d.digits.c_str());
    if (n.negative) result = -result;
  } else {
    Decimal d;
    const std::string reason = scan_decimal(text, d);
    if (!reason.empty()) return reject(reason);
    result = numeric(("0" + d.digits).c_str());
    const long scale = d.exponent - d.fraction_digits;  // bounded: |scale| ≤ 400 + 40
    if (scale) result = result * GiNaC::pow(numeric(10), numeric(scale));
    if (d.negative) result = -result;
  }
  if (!result.is_zero()) {
    const numeric magnitude = GiNaC::abs(result);
    if (magnitude > load_detail::largest_double()) return reject("a number must be a finite double (at most 1.8e308)");
    if (magnitude < load_detail::smallest_double()) return reject("a number must not underflow a double (at least 4.9e-324, or 0)");
  }
  value = result;
  return true;
}

}  // namespace mechgen

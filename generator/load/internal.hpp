// The load stage's private declarations, shared by its files (not included outside load/):
// character classes, the hand-written decimal scanner, and the name test the expression
// reader shares with names.cpp. The public interface is loader.hpp.
#pragma once

#include <string>
#include <string_view>

namespace mechgen::load_detail {

inline bool is_digit(char c) { return c >= '0' && c <= '9'; }
inline bool is_letter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
inline bool is_word(char c) { return is_letter(c) || is_digit(c) || c == '_'; }
inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

/// A C identifier: a letter, then letters, digits and _ (no leading _: those are reserved).
inline bool is_identifier(std::string_view name) {
  if (name.empty() || !is_letter(name[0])) return false;
  for (char c : name)
    if (!is_word(c)) return false;
  return true;
}

/// A decimal literal's parts, scanned by hand (no regex: linear, no recursion).
struct Decimal {
  bool negative = false;
  std::string digits;  ///< integer and fraction digits, leading zeros removed
  long fraction_digits = 0;
  long exponent = 0;
};

/// Scans [+-]digits[.digits][(e|E)[+-]digits] filling `d`; "" or the reason it is not one
/// (numbers.cpp).
std::string scan_decimal(std::string_view text, Decimal& d);

/// `text` without leading and trailing blanks (numbers.cpp).
std::string trimmed(const std::string& text);

/// Whether `name` begins with "mechgen" in any case (names.cpp).
bool begins_with_mechgen(const std::string& name);

}  // namespace mechgen::load_detail

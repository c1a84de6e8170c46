#include "emit/source_text.hpp"

#include <cstdio>

namespace mechgen {

std::string comment_text(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) out += ' ';
    else if (c == '\\') out += "\u29f5";  // REVERSE SOLIDUS OPERATOR: looks the same, splices nothing
    else if (c == '/' && !out.empty() && out.back() == '*') out += " /";
    else if (c == '*' && !out.empty() && out.back() == '/') out += " *";  // no "/*": -Wcomment in /* */
    else if (c == '?' && !out.empty() && out.back() == '?') out += " ?";
    else out += c;
  }
  return out;
}

std::string string_literal_text(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\\' || c == '"') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u == 0x7f) {
      char octal[5];
      std::snprintf(octal, sizeof octal, "\\%03o", u);
      out += octal;
    } else if (c == '?' && !out.empty() && out.back() == '?') {
      out += "\\?";
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace mechgen

#include "load/loader.hpp"

#include "model/functions.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace mechgen {

using GiNaC::ex;
using GiNaC::numeric;

ModelError::ModelError(SourceLocation where, const std::string& message,
                       const std::string& offending_text)
    : std::runtime_error(message), where_(std::move(where)), offending_text_(offending_text) {}

std::string to_string(const SourceLocation& where) {
  return where.file + ":" + std::to_string(where.line) + ":" + std::to_string(where.column);
}

std::string ModelError::formatted() const {
  std::ostringstream out;
  out << to_string(where_) << ": error: " << what();
  // a hostile file's offending text may be 50 000 characters, or hold control bytes
  if (!offending_text_.empty()) {
    std::string shown;
    for (char c : offending_text_.substr(0, 80))
      shown += (c == '\n' || c == '\r' || c == '\t') ? ' ' : (static_cast<unsigned char>(c) < 32 || c == 127) ? '?' : c;
    out << ": '" << shown << (offending_text_.size() > 80 ? "..." : "") << "'";
  }
  return out.str();
}

const Frame* Model::find_frame(const std::string& name) const {
  for (const Frame& f : frames)
    if (f.name == name) return &f;
  return nullptr;
}

size_t Model::closure_equations() const {
  size_t n = 0;
  for (const Constraint& c : constraints) n += c.kind == Constraint::Kind::coincident ? 3 : 1;
  return n;
}

std::vector<std::string> Model::groups() const {
  std::vector<std::string> result;
  for (const Body& b : bodies)
    if (!b.group.empty() && std::find(result.begin(), result.end(), b.group) == result.end())
      result.push_back(b.group);
  return result;
}

const Point* Model::find_point(const std::string& name) const {
  for (const Point& p : points)
    if (p.name == name) return &p;
  return nullptr;
}

namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_letter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool is_word(char c) { return is_letter(c) || is_digit(c) || c == '_'; }
bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

/// A C identifier: a letter, then letters, digits and _ (no leading _: those are reserved).
bool is_identifier(std::string_view name) {
  if (name.empty() || !is_letter(name[0])) return false;
  for (char c : name)
    if (!is_word(c)) return false;
  return true;
}

/// The exact bounds of a finite double: the largest, and the smallest subnormal.
const numeric& largest_double() {
  static const numeric value = (numeric(2).power(53) - 1) * numeric(2).power(971);
  return value;
}
const numeric& smallest_double() {
  static const numeric value = numeric(2).power(-1074);
  return value;
}

/// A decimal literal's parts, scanned by hand (no regex: linear, no recursion).
struct Decimal {
  bool negative = false;
  std::string digits;  ///< integer and fraction digits, leading zeros removed
  long fraction_digits = 0;
  long exponent = 0;
};

/// Scans [+-]digits[.digits][(e|E)[+-]digits] filling `d`; "" or the reason it is not one.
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

}  // namespace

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
    if (magnitude > largest_double()) return reject("a number must be a finite double (at most 1.8e308)");
    if (magnitude < smallest_double()) return reject("a number must not underflow a double (at least 4.9e-324, or 0)");
  }
  value = result;
  return true;
}

std::optional<ExpressionTextError> check_expression_text(
    std::string_view text, const std::function<bool(std::string_view)>& is_known,
    std::vector<NumberToken>* numbers) {
  auto error = [&](size_t offset, std::string message, size_t length = 1) {
    length = std::min(length, text.size() > offset ? text.size() - offset : 0);
    return ExpressionTextError{offset, std::move(message), std::string(text.substr(offset, length))};
  };
  if (text.size() > limits::expression_chars)
    return error(0, "an expression has at most " + std::to_string(limits::expression_chars) + " characters", 40);
  struct Frame {
    size_t open;          ///< offset of '('
    const FunctionInfo* function;  ///< nullptr for a plain group
    size_t name_offset, name_length;
    int commas;
    bool empty;           ///< nothing yet after '(' or the last ','
    bool exponent;        ///< the group (or call) is an exponent
  };
  const auto unexpected = [](char c) {
    if (c > ' ' && c < 127) return std::string("unexpected character '") + c + "'";
    static const char hex[] = "0123456789abcdef";
    const unsigned byte = static_cast<unsigned char>(c);
    return std::string("unexpected byte 0x") + hex[byte >> 4] + hex[byte & 15] +
           " (an expression is ASCII: names, numbers, + - * / ^ ( ) ,)";
  };
  std::vector<Frame> frames;
  bool operand_expected = true;
  bool exponent_pending = false;  ///< the next operand is an exponent
  bool last_was_exponent = false; ///< the operand just read was an exponent
  int signs = 0;
  auto in_exponent = [&] {
    for (const Frame& f : frames)
      if (f.exponent) return true;
    return false;
  };
  size_t i = 0;
  while (true) {
    while (i < text.size() && is_space(text[i])) ++i;
    if (i == text.size()) break;
    const char c = text[i];
    if (operand_expected) {
      if (c == '+' || c == '-') {
        // GiNaC reads q^-2 + x as q^(-(2 + x)): a signed exponent needs its parentheses
        if (exponent_pending) return error(i, "a signed exponent needs parentheses: x^(-2)");
        if (++signs > limits::sign_run)
          return error(i, "more than " + std::to_string(limits::sign_run) + " signs in a row");
        ++i;
        continue;
      }
      if (!frames.empty() && (is_word(c) || c == '.' || c == '(')) frames.back().empty = false;
      if (is_digit(c) || c == '.') {
        const size_t start = i;
        while (i < text.size() && (is_digit(text[i]) || text[i] == '.')) ++i;
        if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
          size_t j = i + 1;
          if (j < text.size() && (text[j] == '+' || text[j] == '-')) ++j;
          if (j < text.size() && is_digit(text[j])) {
            i = j;
            while (i < text.size() && is_digit(text[i])) ++i;
          }
        }
        const std::string_view token = text.substr(start, i - start);
        Decimal d;
        const std::string reason = scan_decimal(token, d);
        if (!reason.empty()) return error(start, reason == "not a number" ? "malformed number" : reason, token.size());
        if (exponent_pending) {
          // |value| ≤ power_exponent: few digits before the point, and a small decimal exponent
          const double v = std::strtod(std::string(token).c_str(), nullptr);
          if (!(std::fabs(v) <= static_cast<double>(limits::power_exponent)))
            return error(start, "a constant exponent is at most " + std::to_string(limits::power_exponent) +
                                    " in magnitude", token.size());
        }
        if (numbers) numbers->push_back({start, token.size()});
        last_was_exponent = exponent_pending;
        exponent_pending = false;
        operand_expected = false;
        signs = 0;
        continue;
      }
      if (is_letter(c) || c == '_') {
        const size_t start = i;
        while (i < text.size() && is_word(text[i])) ++i;
        const std::string_view name = text.substr(start, i - start);
        if (name.size() > limits::name_chars)
          return error(start, "a name has at most " + std::to_string(limits::name_chars) + " characters", 40);
        size_t j = i;
        while (j < text.size() && is_space(text[j])) ++j;
        if (j < text.size() && text[j] == '(') {
          const FunctionInfo* f = find_function(name);
          if (name == "pow") return error(start, "write a power as x^y, not pow(x, y)", name.size());
          if (!f || is_known(name))
            return error(start, "unknown function '" + std::string(name) + "' (supported: " +
                                    supported_function_list() + ")", name.size());
          if (static_cast<int>(frames.size()) >= limits::nesting)
            return error(j, "parentheses nest at most " + std::to_string(limits::nesting) + " deep");
          frames.push_back({j, f, start, name.size(), 0, true, exponent_pending || in_exponent()});
          exponent_pending = false;
          signs = 0;
          i = j + 1;
          continue;
        }
        if (name != "pi" && !is_known(name)) {
          if (find_function(name))
            return error(start, "a function needs its arguments: " + std::string(name) + "(...)", name.size());
          return error(start, "unknown symbol '" + std::string(name) + "'", name.size());
        }
        last_was_exponent = exponent_pending;
        exponent_pending = false;
        operand_expected = false;
        signs = 0;
        continue;
      }
      if (c == '(') {
        if (static_cast<int>(frames.size()) >= limits::nesting)
          return error(i, "parentheses nest at most " + std::to_string(limits::nesting) + " deep");
        frames.push_back({i, nullptr, i, 0, 0, true, exponent_pending || in_exponent()});
        exponent_pending = false;
        signs = 0;
        ++i;
        continue;
      }
      if (c == ')' && !frames.empty() && frames.back().function && frames.back().empty &&
          frames.back().commas == 0) {
        const Frame& f = frames.back();
        return error(f.name_offset, std::string(f.function->name) + "() needs " +
                                        std::to_string(f.function->arity) + " argument" +
                                        (f.function->arity == 1 ? "" : "s"), f.name_length);
      }
      if (c == ')' || c == ',' || c == '*' || c == '/' || c == '^')
        return error(i, std::string("an operand is missing before '") + c + "'");
      return error(i, unexpected(c));
    }
    // after an operand: an operator, ',' or ')'
    if (c == '+' || c == '-' || c == '*' || c == '/') {
      operand_expected = true;
      last_was_exponent = false;
      ++i;
      continue;
    }
    if (c == '^') {
      if (last_was_exponent) return error(i, "a power of a power needs parentheses: (a^b)^c or a^(b^c)");
      if (in_exponent()) return error(i, "a power inside an exponent (a tower such as 10^(10^10))");
      operand_expected = true;
      exponent_pending = true;
      ++i;
      continue;
    }
    if (c == ',') {
      if (frames.empty() || !frames.back().function) return error(i, "unexpected ','");
      ++frames.back().commas;
      frames.back().empty = true;
      operand_expected = true;
      last_was_exponent = false;
      ++i;
      continue;
    }
    if (c == ')') {
      if (frames.empty()) return error(i, "unbalanced ')'");
      const Frame f = frames.back();
      frames.pop_back();
      if (f.function && f.commas + 1 != f.function->arity)
        return error(f.name_offset, std::string(f.function->name) + "() takes " +
                                        std::to_string(f.function->arity) + " argument" +
                                        (f.function->arity == 1 ? "" : "s") + ", not " +
                                        std::to_string(f.commas + 1), f.name_length);
      last_was_exponent = f.exponent && !in_exponent();
      ++i;
      continue;
    }
    if (is_word(c) || c == '.' || c == '(') return error(i, "an operator is missing before this");
    return error(i, unexpected(c));
  }
  if (!frames.empty()) return error(frames.back().open, "unbalanced '('");
  if (operand_expected) {
    if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) return error(0, "an empty expression");
    return error(text.size() ? text.size() - 1 : 0, "the expression ends where an operand is expected");
  }
  return std::nullopt;
}

namespace {

/// The generated code's own names in a kernel's scope, which a parameter, coordinate or
/// definition must not take. This list must match generator/emit/ (emit_cpp.cpp, program_printer.cpp: the locals and
/// arrays of the kernels it prints) and generator/derive/kernels.cpp (the names of derived inputs);
/// the numbered ones (t0, k0, system0, solution0, pivot0_ok, lambda1, Q1, Gamma1, fk_c1, ...)
/// are matched by `generated_numbered_name`.
const std::set<std::string>& generated_names() {
  static const std::set<std::string> names = {
      "T", "N", "p", "in", "out", "u", "delta", "estimate", "solved", "guessed", "status", "result",
      "param", "values", "warm_start", "load", "store", "params_or_defaults", "from_array", "Params",
      "Status", "detail", "std", "pi", "constant", "finite"};
  return names;
}

/// t<N>, k<N>, system<N>, solution<N>, pivot<N>_ok, lambda<N>..., Q<N>..., Gamma<N>, fk_...,
/// delta_..., det_...: the generator's numbered temporaries and derived names.
bool generated_numbered_name(const std::string& name) {
  auto digits_from = [&](size_t from) {
    if (from >= name.size() || !is_digit(name[from])) return std::string::npos;
    while (from < name.size() && is_digit(name[from])) ++from;
    return from;
  };
  for (const char* prefix : {"t", "k", "system", "solution", "Gamma"}) {
    const size_t n = std::char_traits<char>::length(prefix);
    if (name.compare(0, n, prefix) == 0 && digits_from(n) == name.size()) return true;
  }
  for (const char* prefix : {"lambda", "Q"}) {  // lambda1, lambda1_group, Q1_group
    const size_t n = std::char_traits<char>::length(prefix);
    if (name.compare(0, n, prefix) == 0 && digits_from(n) != std::string::npos) return true;
  }
  if (name.compare(0, 5, "pivot") == 0) {
    const size_t end = digits_from(5);
    if (end != std::string::npos && name.compare(end, std::string::npos, "_ok") == 0) return true;
  }
  for (const char* prefix : {"fk_", "delta_", "det_"})
    if (name.compare(0, std::char_traits<char>::length(prefix), prefix) == 0) return true;
  return false;
}

/// C++17 keywords and alternative tokens, C99/C11 keywords and the macros of their standard
/// headers that are plain words (bool, true, complex, I, ...), and C++20's new keywords.
const std::set<std::string>& keywords() {
  static const std::set<std::string> names = {
      // C++17
      "alignas", "alignof", "and", "and_eq", "asm", "auto", "bitand", "bitor", "bool", "break",
      "case", "catch", "char", "char16_t", "char32_t", "class", "compl", "const", "constexpr",
      "const_cast", "continue", "decltype", "default", "delete", "do", "double", "dynamic_cast",
      "else", "enum", "explicit", "export", "extern", "false", "float", "for", "friend", "goto",
      "if", "inline", "int", "long", "mutable", "namespace", "new", "noexcept", "not", "not_eq",
      "nullptr", "operator", "or", "or_eq", "private", "protected", "public", "register",
      "reinterpret_cast", "return", "short", "signed", "sizeof", "static", "static_assert",
      "static_cast", "struct", "switch", "template", "this", "thread_local", "throw", "true", "try",
      "typedef", "typeid", "typename", "union", "unsigned", "using", "virtual", "void", "volatile",
      "wchar_t", "while", "xor", "xor_eq", "final", "override",
      // C++20
      "char8_t", "concept", "consteval", "constinit", "co_await", "co_return", "co_yield",
      "requires", "import", "module",
      // C99/C11 (the _Keywords are caught by the leading-underscore rule) and header macros
      "restrict", "complex", "imaginary", "I", "noreturn", "fortran", "asm",
      // macros of <math.h>, <stdio.h>, <errno.h>, <assert.h>, <stddef.h>, ... without an _
      "NAN", "INFINITY", "EOF", "NULL", "EDOM", "ERANGE", "EILSEQ", "BUFSIZ", "errno", "assert",
      "offsetof", "setjmp", "longjmp", "va_arg", "va_start", "va_end", "va_copy", "va_list",
      "stdin", "stdout", "stderr", "isnan", "isinf", "isfinite", "isnormal", "signbit",
      "fpclassify", "isgreater", "isgreaterequal", "isless", "islessequal", "islessgreater",
      "isunordered", "math_errhandling", "unix", "linux", "i386",
      // <cmath> names a kernel calls (the table's C spellings, e.g. fabs, are added below)
      "fabs", "pow", "hypot", "fma", "fmin", "fmax", "floor", "ceil"};
  return names;
}

bool all_upper_with_underscore(const std::string& name) {
  bool underscore = false;
  for (char c : name) {
    if (c >= 'a' && c <= 'z') return false;
    underscore = underscore || c == '_';
  }
  return underscore;
}

bool begins_with_mechgen(const std::string& name) {
  static const std::string word = "mechgen";
  if (name.size() < word.size()) return false;
  for (size_t i = 0; i < word.size(); ++i)
    if ((name[i] | 0x20) != word[i]) return false;
  return true;
}

}  // namespace

std::string reserved_name_reason(const std::string& name) {
  if (name.empty()) return "a name must not be empty";
  if (name.size() > limits::name_chars)
    return "a name has at most " + std::to_string(limits::name_chars) + " characters";
  if (name[0] == '_' || name.find("__") != std::string::npos)
    return "names beginning with _ or containing __ are reserved to C and C++";
  if (!is_identifier(name)) return "a name must be a C identifier (a letter, then letters, digits, _)";
  if (keywords().count(name)) return "this name is a C or C++ keyword or a standard macro";
  if (all_upper_with_underscore(name))
    return "upper-case names with an _ are reserved to the standard macros (M_PI, DBL_MAX, ...)";
  if (begins_with_mechgen(name)) return "names beginning with mechgen are reserved to the generator";
  if (find_function(name)) return "this name is a function of expressions";
  for (const FunctionInfo& f : supported_functions())
    if (f.c_name == name) return "this name is a function of the generated code";
  if (generated_names().count(name) || generated_numbered_name(name))
    return "this name is reserved in generated code";
  return "";
}

std::string model_name_reason(const std::string& name) {
  if (name.empty()) return "a model name must not be empty";
  if (name.size() > limits::name_chars)
    return "a model name has at most " + std::to_string(limits::name_chars) + " characters";
  if (!(name[0] >= 'a' && name[0] <= 'z')) return "a model name is lower-case letters, digits and _";
  for (char c : name)
    if (!((c >= 'a' && c <= 'z') || is_digit(c) || c == '_'))
      return "a model name is lower-case letters, digits and _";
  static const std::set<std::string> taken = {
      // the kernels (header names in the model's folder), the folder's other files
      "closure", "jacobians", "singularity", "inverse_kinematics", "forward_kinematics",
      "inverse_velocity", "forward_velocity", "inverse_acceleration", "forward_acceleration",
      "inverse_dynamics", "inverse_dynamics_task", "inverse_dynamics_joint", "static_forces",
      "energy", "power", "rod_tension", "params", "detail", "std", "status", "runtime", "c_api"};
  if (taken.count(name)) return "this name is taken by a kernel or by the generated code";
  if (name.find("__") != std::string::npos || name.back() == '_')
    return "a model name must not contain __ or end with _";
  return reserved_name_reason(name);
  return "";
}

namespace {

/// Turns YAML nodes into model pieces, remembering the file for every location.
class Reader {
 public:
  Reader(std::string path, std::string text) : path_(std::move(path)), text_(std::move(text)) {}

  Model read();

 private:
  SourceLocation at(const YAML::Node& node) const {
    const YAML::Mark mark = node.Mark();
    return {path_, mark.line + 1, mark.column + 1};
  }
  /// Where the text of a scalar starts: after the quote of a quoted scalar.
  SourceLocation text_at(const YAML::Node& node) const {
    SourceLocation where = at(node);
    if (node.IsScalar() && node.Tag() == "!") ++where.column;
    return where;
  }
  [[noreturn]] void fail(const YAML::Node& node, const std::string& message,
                         const std::string& text = "") const {
    throw ModelError(at(node), message, text);
  }
  std::string scalar(const YAML::Node& node, const std::string& what) const {
    if (!node.IsDefined() || node.IsNull()) fail(node, "missing " + what);
    if (!node.IsScalar()) fail(node, what + " must be a single value");
    return node.Scalar();
  }
  const YAML::Node required(const YAML::Node& map, const std::string& key,
                            const std::string& context) const {
    const YAML::Node node = map[key];
    if (!node.IsDefined() || node.IsNull()) fail(map, context + " has no '" + key + "'");
    return node;
  }
  void check_keys(const YAML::Node& map, const std::set<std::string>& allowed,
                  const std::string& context) const;
  void check_structure(const YAML::Node& root) const;
  void check_count(const YAML::Node& collection, size_t limit, const std::string& what) const;
  std::string plain_name(const YAML::Node& node, const std::string& what) const;
  void declare(const YAML::Node& node, const std::string& name, const ex& value);
  ex expression(const YAML::Node& node, const std::string& what) const { return measured(node, what).value; }

  /// An expression rebuilt from GiNaC's parse of its text with every literal and definition
  /// still a placeholder symbol: the tree size it has with the definitions substituted
  /// (counted without expanding) and whether it is free of parameters and coordinates.
  struct Built {
    ex value;
    size_t size = 1;
    bool constant = false;
    long degree = 0;  ///< total polynomial degree in the symbols, a function call counting its argument's
  };
  Built rebuild(const ex& e, const GiNaC::exmap& literals, int depth) const;
  Built finish(const ex& value, size_t size, bool constant, long degree) const;
  /// An expression of the model file, checked (check_expression_text, then rebuild()).
  Built measured(const YAML::Node& node, const std::string& what) const;

  void read_parameters(const YAML::Node& list, Model& model);
  void read_coordinates(const YAML::Node& list, std::vector<Coordinate>& out);
  void read_definitions(const YAML::Node& map);
  std::vector<ex> vector3(const YAML::Node& value, const std::string& what,
                          const std::string& offending = "") const;
  GiNaC::matrix matrix3(const YAML::Node& value, const std::string& what) const;
  GiNaC::matrix rotation(const YAML::Node& value, const std::string& what) const;
  void read_frames(const YAML::Node& map, Model& model);
  void read_points(const YAML::Node& map, Model& model);
  void read_constraints(const YAML::Node& list, Model& model);
  void read_bodies(const YAML::Node& list, Model& model);
  void read_references(const YAML::Node& map, Model& model);
  void check_closure_depends(const Model& model) const;

  std::string path_, text_;
  mutable GiNaC::symtab symbols_;  ///< names → parameter/coordinate symbols and definition placeholders
  std::set<std::string> names_;
  std::map<std::string, SourceLocation> declared_at_;
  /// definition placeholders → their values; literal placeholders, reused by every expression
  std::map<ex, Built, GiNaC::ex_is_less> definitions_;
  mutable std::vector<GiNaC::symbol> literal_symbols_;  ///< mechgen_n<k>, also in symbols_
  std::string link_model_ = "lumped";  ///< the default for links without their own model
};

void Reader::check_keys(const YAML::Node& map, const std::set<std::string>& allowed,
                        const std::string& context) const {
  if (!map.IsMap()) fail(map, context + " must be a mapping");
  for (const auto& entry : map) {
    const std::string key = entry.first.Scalar();
    if (!allowed.count(key)) fail(entry.first, "unknown key in " + context, key);
  }
}

void Reader::check_count(const YAML::Node& collection, size_t limit, const std::string& what) const {
  if (collection.size() > limit)
    fail(collection, "too many " + what + " (" + std::to_string(collection.size()) + "; at most " +
                         std::to_string(limit) + ")");
}

/// Every mapping's keys are plain scalars, none twice; the whole document has at most
/// limits::yaml_nodes nodes (an alias counts as often as it is used). No recursion.
void Reader::check_structure(const YAML::Node& root) const {
  std::vector<YAML::Node> stack{root};
  size_t count = 0;
  while (!stack.empty()) {
    const YAML::Node node = stack.back();
    stack.pop_back();
    if (++count > limits::yaml_nodes)
      fail(node, "a model file has at most " + std::to_string(limits::yaml_nodes) +
                     " YAML nodes (an alias counts each time it is used)");
    if (node.IsSequence()) {
      for (const YAML::Node& item : node) stack.push_back(item);
    } else if (node.IsMap()) {
      std::set<std::string> keys;
      for (const auto& entry : node) {
        if (!entry.first.IsScalar() || entry.first.Scalar().empty())
          fail(entry.first, "a key must be a non-empty plain name");
        if (!keys.insert(entry.first.Scalar()).second)
          fail(entry.first, "duplicate key", entry.first.Scalar());
        stack.push_back(entry.second);
      }
    }
  }
}

/// The name of a frame, point, body, group or Jacobian: a C identifier of bounded length.
std::string Reader::plain_name(const YAML::Node& node, const std::string& what) const {
  const std::string name = scalar(node, what);
  if (name.size() > limits::name_chars)
    fail(node, "a name has at most " + std::to_string(limits::name_chars) + " characters", name);
  if (!is_identifier(name)) fail(node, "a name must be a C identifier (a letter, then letters, digits, _)", name);
  return name;
}

void Reader::declare(const YAML::Node& node, const std::string& name, const ex& value) {
  const std::string reason = reserved_name_reason(name);
  if (!reason.empty()) fail(node, reason, name);
  if (!names_.insert(name).second) fail(node, "duplicate name", name);
  symbols_[name] = value;
  declared_at_[name] = at(node);
}

namespace {

/// A limit of an expression's value, found while rebuilding it.
struct ValueError {
  std::string message;
};

size_t bits(const numeric& integer) { return static_cast<size_t>(GiNaC::abs(integer).int_length()); }

}  // namespace

Reader::Built Reader::finish(const ex& value, size_t size, bool constant, long degree) const {
  if (degree > limits::expression_degree)
    throw ValueError{"an expression has a polynomial degree of at most " + std::to_string(limits::expression_degree) +
                     " with its definitions substituted (this one: " + std::to_string(degree) + ")"};
  if (size > limits::expression_nodes)
    throw ValueError{"an expression has at most " + std::to_string(limits::expression_nodes) +
                     " nodes with its definitions substituted (this one: more)"};
  if (GiNaC::is_a<GiNaC::power>(value) && GiNaC::is_a<numeric>(value.op(1))) {
    const numeric x = GiNaC::ex_to<numeric>(value.op(1));
    if (x.is_rational() && (GiNaC::abs(x.numer()) > limits::power_exponent || x.denom() > limits::power_exponent))
      throw ValueError{"a constant exponent is at most " + std::to_string(limits::power_exponent) +
                       " in magnitude, over a denominator of at most " + std::to_string(limits::power_exponent)};
  }
  if (constant) {
    if (GiNaC::is_a<numeric>(value)) {
      const numeric n = GiNaC::ex_to<numeric>(value);
      if (!n.is_real()) throw ValueError{"a constant is not a real number"};
      if (n.is_rational()) {
        if (bits(n.numer()) > limits::number_bits || bits(n.denom()) > limits::number_bits)
          throw ValueError{"a constant is too large or too small for a double"};
      } else if (!std::isfinite(n.to_double())) {
        throw ValueError{"a constant is too large for a double"};
      }
    } else {
      const ex approx = GiNaC::evalf(value);
      if (!GiNaC::is_a<numeric>(approx) || !GiNaC::ex_to<numeric>(approx).is_real())
        throw ValueError{"a constant is not a real number"};
      if (!std::isfinite(GiNaC::ex_to<numeric>(approx).to_double()))
        throw ValueError{"a constant is too large for a double"};
    }
  }
  return {value, size, constant, degree};
}

Reader::Built Reader::rebuild(const ex& e, const GiNaC::exmap& literals, int depth) const {
  if (depth > 4 * limits::nesting + 64) throw ValueError{"an expression nests too deeply"};
  if (GiNaC::is_a<GiNaC::symbol>(e)) {
    if (const auto it = literals.find(e); it != literals.end()) return finish(it->second, 1, true, 0);
    if (const auto it = definitions_.find(e); it != definitions_.end()) return it->second;
    return {e, 1, false, 1};
  }
  if (e.nops() == 0) return finish(e, 1, true, 0);  // a number the parser made (-1), pi
  if (GiNaC::is_a<GiNaC::power>(e)) {
    const Built base = rebuild(e.op(0), literals, depth + 1);
    const Built exponent = rebuild(e.op(1), literals, depth + 1);
    if (GiNaC::is_a<numeric>(exponent.value)) {
      const numeric x = GiNaC::ex_to<numeric>(exponent.value);
      const bool small = x.is_rational()
                             ? GiNaC::abs(x.numer()) <= limits::power_exponent && x.denom() <= limits::power_exponent
                             : x.is_real() && GiNaC::abs(x) <= limits::power_exponent;
      if (!small)
        throw ValueError{"a constant exponent is at most " + std::to_string(limits::power_exponent) +
                         " in magnitude, over a denominator of at most " + std::to_string(limits::power_exponent)};
    }
    long degree = base.degree + exponent.degree;  // x^y
    if (GiNaC::is_a<numeric>(exponent.value)) {
      const double x = std::fabs(GiNaC::ex_to<numeric>(exponent.value).to_double());  // ≤ 64
      degree = base.degree * static_cast<long>(std::ceil(x));
    }
    return finish(GiNaC::pow(base.value, exponent.value), 1 + base.size + exponent.size,
                  base.constant && exponent.constant, degree);
  }
  struct Children : GiNaC::map_function {
    const Reader& reader;
    const GiNaC::exmap& literals;
    int depth;
    bool product;
    size_t size = 1;
    bool constant = true;
    long degree = 0;
    Children(const Reader& r, const GiNaC::exmap& l, int d, bool p) : reader(r), literals(l), depth(d), product(p) {}
    ex operator()(const ex& child) override {
      const Built b = reader.rebuild(child, literals, depth + 1);
      size = std::min(size + b.size, limits::expression_nodes + 1);
      constant = constant && b.constant;
      degree = std::min(product ? degree + b.degree : std::max(degree, b.degree), 1L << 20);
      return b.value;
    }
  } children(*this, literals, depth, GiNaC::is_a<GiNaC::mul>(e));
  const ex value = e.map(children);
  return finish(value, children.size, children.constant, children.degree);
}

Reader::Built Reader::measured(const YAML::Node& node, const std::string& what) const {
  const std::string text = scalar(node, what);
  const SourceLocation start = text_at(node);
  std::vector<NumberToken> numbers;
  const auto known = [&](std::string_view name) {
    return !begins_with_mechgen(std::string(name)) && symbols_.count(std::string(name)) > 0;
  };
  if (const auto problem = check_expression_text(text, known, &numbers)) {
    SourceLocation where = start;
    where.column += static_cast<int>(problem->offset);
    throw ModelError(where, problem->message + " in " + what, text);
  }
  // GiNaC evaluates while it parses: it sees every literal and definition as a placeholder
  // symbol, so that rebuild() can check each power and constant before it is computed.
  std::string rewritten;
  GiNaC::exmap literals;
  size_t from = 0;
  for (size_t k = 0; k < numbers.size(); ++k) {
    while (literal_symbols_.size() <= k) {
      literal_symbols_.emplace_back("mechgen_n" + std::to_string(literal_symbols_.size()));
      symbols_[literal_symbols_.back().get_name()] = literal_symbols_.back();
    }
    rewritten += text.substr(from, numbers[k].offset - from) + literal_symbols_[k].get_name();
    from = numbers[k].offset + numbers[k].length;
    literals[literal_symbols_[k]] = numeric(text.substr(numbers[k].offset, numbers[k].length).c_str());
  }
  rewritten += text.substr(from);
  try {
    GiNaC::parser parse(symbols_, /*strict=*/true);
    const ex parsed = parse(rewritten);
    return rebuild(parsed, literals, 0);
  } catch (const ValueError& error) {
    throw ModelError(start, error.message + " in " + what, text);
  } catch (const std::exception& error) {
    std::string detail = error.what();
    detail = detail.substr(0, detail.find('\n'));
    if (detail.find("division by zero") != std::string::npos)
      throw ModelError(start, "division by zero in " + what, text);
    const auto colon = detail.find("column 0: ");
    if (colon != std::string::npos) detail = detail.substr(colon + 10);
    throw ModelError(start, "cannot parse " + what + " (" + detail + ")", text);
  }
}

void Reader::read_parameters(const YAML::Node& list, Model& model) {
  if (!list.IsSequence()) fail(list, "'parameters' must be a list");
  check_count(list, limits::parameters, "parameters");
  for (const YAML::Node& item : list) {
    check_keys(item, {"name", "value", "unit", "doc"}, "a parameter");
    Parameter parameter;
    parameter.name = scalar(required(item, "name", "a parameter"), "parameter name");
    parameter.where = at(item["name"]);
    if (!item["value"].IsDefined() || item["value"].IsNull())
      fail(item, "parameter has no default value", parameter.name);
    parameter.value_text = scalar(item["value"], "parameter value");
    std::string why;
    if (!parse_exact_number(parameter.value_text, parameter.value, &why))
      fail(item["value"], why == "not a number" ? "a parameter's value must be a number" : why,
           parameter.value_text);
    if (item["unit"]) parameter.unit = scalar(item["unit"], "unit");
    if (item["doc"]) parameter.doc = scalar(item["doc"], "doc");
    parameter.symbol = GiNaC::symbol(parameter.name);
    declare(item["name"], parameter.name, parameter.symbol);
    model.parameters.push_back(parameter);
  }
}

void Reader::read_coordinates(const YAML::Node& list, std::vector<Coordinate>& out) {
  if (!list.IsSequence()) fail(list, "a coordinate list must be a list");
  for (const YAML::Node& item : list) {
    check_keys(item, {"name", "home", "unit", "doc"}, "a coordinate");
    Coordinate coordinate;
    coordinate.name = scalar(required(item, "name", "a coordinate"), "coordinate name");
    coordinate.where = at(item["name"]);
    if (!item["home"].IsDefined() || item["home"].IsNull())
      fail(item, "coordinate has no home value", coordinate.name);
    const std::string home = scalar(item["home"], "home value");
    std::string why;
    if (!parse_exact_number(home, coordinate.home, &why))
      fail(item["home"], why == "not a number" ? "a home value must be a number" : why, home);
    if (item["unit"]) coordinate.unit = scalar(item["unit"], "unit");
    if (item["doc"]) coordinate.doc = scalar(item["doc"], "doc");
    coordinate.symbol = GiNaC::symbol(coordinate.name);
    declare(item["name"], coordinate.name, coordinate.symbol);
    out.push_back(coordinate);
  }
}

void Reader::read_definitions(const YAML::Node& map) {
  if (!map.IsMap()) fail(map, "'definitions' must be a mapping of name: expression");
  check_count(map, limits::definitions, "definitions");
  for (const auto& entry : map) {
    const std::string name = entry.first.Scalar();
    if (!reserved_name_reason(name).empty()) declare(entry.first, name, 0);  // fails
    const Built value = measured(entry.second, "definition of " + name);
    // later expressions see a placeholder, which rebuild() replaces with the value (and its size)
    const GiNaC::symbol placeholder("mechgen_definition_" + name);
    declare(entry.first, name, placeholder);
    definitions_[placeholder] = value;
  }
}

std::vector<ex> Reader::vector3(const YAML::Node& value, const std::string& what,
                                const std::string& offending) const {
  if (!value.IsSequence() || value.size() != 3)
    fail(value, "a point needs exactly 3 coordinates [x, y, z], got " +
                    std::to_string(value.IsSequence() ? value.size() : 1),
         offending.empty() ? what : offending);
  return {expression(value[0], "x of " + what), expression(value[1], "y of " + what),
          expression(value[2], "z of " + what)};
}

GiNaC::matrix Reader::matrix3(const YAML::Node& value, const std::string& what) const {
  if (!value.IsSequence() || value.size() != 3)
    fail(value, what + " is a 3×3 matrix [[..], [..], [..]] or a diagonal [a, b, c]");
  GiNaC::matrix m(3, 3);
  if (value[0].IsScalar()) {
    for (unsigned i = 0; i < 3; ++i) m(i, i) = expression(value[i], what);
    return m;
  }
  for (unsigned i = 0; i < 3; ++i) {
    if (!value[i].IsSequence() || value[i].size() != 3) fail(value[i], what + ": a row needs 3 entries");
    for (unsigned j = 0; j < 3; ++j) m(i, j) = expression(value[i][j], what);
  }
  return m;
}

/// A rotation: {zyx: [yaw, pitch, roll]} (R = Rz Ry Rx), {axis: [a, b, c], angle: θ}
/// (Rodrigues, unit axis), or an explicit 3×3 matrix.
GiNaC::matrix Reader::rotation(const YAML::Node& value, const std::string& what) const {
  if (value.IsSequence()) return matrix3(value, what);
  check_keys(value, {"zyx", "axis", "angle"}, what);
  if (value["zyx"]) {
    const std::vector<ex> a = vector3(value["zyx"], what);
    auto Rz = [](const ex& t) {
      return GiNaC::matrix(3, 3, GiNaC::lst{cos(t), -sin(t), 0, sin(t), cos(t), 0, 0, 0, 1});
    };
    auto Ry = [](const ex& t) {
      return GiNaC::matrix(3, 3, GiNaC::lst{cos(t), 0, sin(t), 0, 1, 0, -sin(t), 0, cos(t)});
    };
    auto Rx = [](const ex& t) {
      return GiNaC::matrix(3, 3, GiNaC::lst{1, 0, 0, 0, cos(t), -sin(t), 0, sin(t), cos(t)});
    };
    return Rz(a[0]).mul(Ry(a[1])).mul(Rx(a[2]));
  }
  const std::vector<ex> k = vector3(required(value, "axis", what), what + " axis");
  const ex angle = expression(required(value, "angle", what), what + " angle");
  ex norm2 = GiNaC::normal(k[0] * k[0] + k[1] * k[1] + k[2] * k[2]);
  if (!(norm2 - 1).is_zero()) fail(value["axis"], "a rotation axis must be a unit vector");
  // R = I + sin θ K + (1 − cos θ) K², K the cross-product matrix of the axis
  GiNaC::matrix K(3, 3, GiNaC::lst{0, -k[2], k[1], k[2], 0, -k[0], -k[1], k[0], 0});
  GiNaC::matrix R = GiNaC::ex_to<GiNaC::matrix>(GiNaC::unit_matrix(3));
  R = R.add(K.mul_scalar(sin(angle))).add(K.mul(K).mul_scalar(1 - cos(angle)));
  for (unsigned i = 0; i < 3; ++i)
    for (unsigned j = 0; j < 3; ++j) R(i, j) = GiNaC::expand(R(i, j));
  return R;
}

void Reader::read_frames(const YAML::Node& map, Model& model) {
  if (!map.IsMap()) fail(map, "'frames' must be a mapping of name: {origin: .., rotation: ..}");
  check_count(map, limits::frames, "frames");
  for (const auto& entry : map) {
    Frame frame;
    frame.name = plain_name(entry.first, "frame name");
    frame.where = at(entry.first);
    check_keys(entry.second, {"origin", "rotation"}, "a frame");
    frame.origin = vector3(required(entry.second, "origin", "a frame"), "origin of frame " + frame.name);
    frame.rotation = rotation(required(entry.second, "rotation", "a frame"), "rotation of frame " + frame.name);
    if (names_.count(frame.name)) fail(entry.first, "duplicate name", frame.name);
    names_.insert(frame.name);
    model.frames.push_back(frame);
  }
}

void Reader::read_points(const YAML::Node& map, Model& model) {
  if (!map.IsMap()) fail(map, "'points' must be a mapping of name: [x, y, z]");
  check_count(map, limits::points, "points");
  for (const auto& entry : map) {
    Point point;
    point.name = plain_name(entry.first, "point name");
    point.where = at(entry.first);
    const YAML::Node& value = entry.second;
    if (value.IsMap()) {  // {frame: F, at: [a, b, c]}: origin + R (a, b, c)
      check_keys(value, {"frame", "at"}, "a point in a frame");
      const std::string frame_name = scalar(required(value, "frame", "a point in a frame"), "frame name");
      const Frame* frame = model.find_frame(frame_name);
      if (!frame) fail(value["frame"], "unknown frame", frame_name);
      const std::vector<ex> local = vector3(required(value, "at", "a point in a frame"), "point " + point.name);
      std::vector<ex> p(3);
      for (unsigned i = 0; i < 3; ++i) {
        p[i] = frame->origin[i];
        for (unsigned j = 0; j < 3; ++j) p[i] += frame->rotation(i, j) * local[j];
      }
      point.x = p[0], point.y = p[1], point.z = p[2];
    } else {
      const std::vector<ex> p = vector3(value, "point " + point.name, point.name);
      point.x = p[0], point.y = p[1], point.z = p[2];
    }
    if (model.find_point(point.name) || names_.count(point.name))
      fail(entry.first, "duplicate name", point.name);
    names_.insert(point.name);
    model.points.push_back(point);
  }
}

void Reader::read_constraints(const YAML::Node& list, Model& model) {
  if (!list.IsSequence()) fail(list, "'constraints' must be a list");
  check_count(list, limits::constraints, "constraints");
  for (const YAML::Node& item : list) {
    check_keys(item, {"distance", "length", "coincident", "equation", "doc"}, "a constraint");
    Constraint constraint;
    constraint.where = at(item);
    if (item["distance"]) {
      const YAML::Node pair = item["distance"];
      if (!pair.IsSequence() || pair.size() != 2)
        fail(pair, "a distance constraint names exactly two points: distance: [A, B]");
      for (int k = 0; k < 2; ++k) {
        const std::string name = scalar(pair[k], "point name");
        if (!model.find_point(name)) fail(pair[k], "unknown point", name);
        (k == 0 ? constraint.point_a : constraint.point_b) = name;
      }
      constraint.kind = Constraint::Kind::distance;
      constraint.length = expression(required(item, "length", "a distance constraint"), "length");
    } else if (item["coincident"]) {
      const YAML::Node pair = item["coincident"];
      if (!pair.IsSequence() || pair.size() != 2)
        fail(pair, "a coincidence names exactly two points: coincident: [A, B]");
      for (int k = 0; k < 2; ++k) {
        const std::string name = scalar(pair[k], "point name");
        if (!model.find_point(name)) fail(pair[k], "unknown point", name);
        (k == 0 ? constraint.point_a : constraint.point_b) = name;
      }
      constraint.kind = Constraint::Kind::coincident;
    } else if (item["equation"]) {
      constraint.kind = Constraint::Kind::equation;
      constraint.expression = expression(item["equation"], "constraint equation");
    } else {
      fail(item, "a constraint is 'distance: [A, B]' with 'length', 'coincident: [A, B]', or 'equation: expr'");
    }
    model.constraints.push_back(constraint);
  }
}

void Reader::read_bodies(const YAML::Node& list, Model& model) {
  if (!list.IsSequence()) fail(list, "'bodies' must be a list");
  check_count(list, limits::bodies, "bodies");
  for (const YAML::Node& item : list) {
    check_keys(item, {"name", "point_mass", "link", "model", "rigid", "centre", "inertia", "mass", "group", "doc"},
               "a body");
    Body body;
    body.where = at(item);
    body.name = plain_name(required(item, "name", "a body"), "body name");
    body.mass = expression(required(item, "mass", "a body"), "mass of " + body.name);
    auto point_name = [&](const YAML::Node& node) {
      const std::string name = scalar(node, "point name");
      if (!model.find_point(name)) fail(node, "unknown point", name);
      return name;
    };
    if (item["point_mass"]) {
      body.kind = Body::Kind::point_mass;
      body.point_a = point_name(item["point_mass"]);
    } else if (item["link"]) {
      const YAML::Node pair = item["link"];
      if (!pair.IsSequence() || pair.size() != 2)
        fail(pair, "a link joins exactly two points: link: [A, B]");
      body.point_a = point_name(pair[0]);
      body.point_b = point_name(pair[1]);
      const std::string kind = item["model"] ? scalar(item["model"], "link model") : link_model_;
      if (kind == "lumped") body.kind = Body::Kind::lumped_link;
      else if (kind == "uniform") body.kind = Body::Kind::uniform_link;
      else fail(item["model"], "a link's model is 'lumped' or 'uniform'", kind);
    } else if (item["rigid"]) {
      body.kind = Body::Kind::rigid;
      body.frame = scalar(item["rigid"], "frame name");
      if (!model.find_frame(body.frame)) fail(item["rigid"], "unknown frame", body.frame);
      if (item["centre"]) body.centre = vector3(item["centre"], "centre of " + body.name);
      body.inertia = matrix3(required(item, "inertia", "a rigid body"), "inertia of " + body.name);
    } else {
      fail(item, "a body is 'point_mass: P', 'link: [A, B]' or 'rigid: FRAME'", body.name);
    }
    if (item["group"]) body.group = plain_name(item["group"], "group");
    model.bodies.push_back(body);
  }
}

void Reader::read_references(const YAML::Node& map, Model& model) {
  check_keys(map, {"source", "kernels"}, "'references'");
  if (map["source"]) model.references.source = scalar(map["source"], "references source");
  if (const YAML::Node kernels = map["kernels"]) {
    if (!kernels.IsMap()) fail(kernels, "references kernels is a mapping: {kernel: citation, ...}");
    for (const auto& entry : kernels) {
      const std::string name = entry.first.Scalar();
      const std::optional<KernelId> id = kernel_id(name);
      if (!id) fail(entry.first, "references names an unknown kernel", name);
      model.references.kernels[*id] = scalar(entry.second, "citation of " + name);
    }
  }
}

/// The closure equations as derivation.cpp forms them must depend on every actuated and every
/// dependent coordinate (otherwise the kernels would divide by a Jacobian that is zero).
void Reader::check_closure_depends(const Model& model) const {
  std::vector<ex> closure;
  for (const Constraint& c : model.constraints) {
    if (c.kind == Constraint::Kind::equation) {
      closure.push_back(c.expression);
      continue;
    }
    const Point* a = model.find_point(c.point_a);
    const Point* b = model.find_point(c.point_b);
    const ex dx = b->x - a->x, dy = b->y - a->y, dz = b->z - a->z;
    if (c.kind == Constraint::Kind::distance) closure.push_back(dx * dx + dy * dy + dz * dz - c.length * c.length);
    else closure.insert(closure.end(), {dx, dy, dz});
  }
  for (const std::vector<Coordinate>* list : {&model.actuated, &model.dependent})
    for (const Coordinate& c : *list) {
      bool depends = false;
      for (const ex& e : closure) depends = depends || !e.diff(c.symbol).is_zero();
      if (!depends) throw ModelError(c.where, "the closure equations do not depend on this coordinate", c.name);
    }
}

Model Reader::read() {
  if (text_.size() > limits::file_bytes)
    throw ModelError({path_, 1, 1}, "a model file has at most " + std::to_string(limits::file_bytes) + " bytes", "");
  // One document. Not YAML::LoadAll: yaml-cpp 0.7's loop over documents never ends on some
  // malformed input (tests/models/hostile/fuzz_loadall_loop.yaml); a parser that looks at
  // most at a second document does.
  YAML::Node root;
  try {
    root = YAML::Load(text_);
    struct FirstMark : YAML::EventHandler {
      YAML::Mark mark;
      bool seen = false;
      void OnDocumentStart(const YAML::Mark& m) override { mark = m, seen = true; }
      void OnDocumentEnd() override {}
      void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
      void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
      void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
      void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
      void OnSequenceEnd() override {}
      void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
      void OnMapEnd() override {}
    };
    std::istringstream stream(text_);
    YAML::Parser parser(stream);
    FirstMark first, second;
    if (parser.HandleNextDocument(first) && parser.HandleNextDocument(second)) {
      SourceLocation where{path_, second.mark.line + 1, second.mark.column + 1};
      if (where.line < 1) where = {path_, 1, 1};
      throw ModelError(where, "a model file holds one YAML document, not more", "");
    }
  } catch (const YAML::Exception& error) {
    throw ModelError({path_, std::max(error.mark.line, 0) + 1, std::max(error.mark.column, 0) + 1},
                     "YAML syntax: " + error.msg, "");
  }
  if (!root.IsMap()) throw ModelError({path_, 1, 1}, "a model file is a YAML mapping", "");
  check_structure(root);
  check_keys(root,
             {"name", "description", "parameters", "coordinates", "definitions", "frames", "points",
              "constraints", "link_model", "bodies", "gravity", "jacobians", "inverse_kinematics",
              "forward_kinematics", "references"},
             "the model");
  symbols_["pi"] = GiNaC::Pi;

  Model model;
  model.file = path_;
  model.file_content = text_;
  model.name = scalar(required(root, "name", "the model"), "model name");
  if (const std::string reason = model_name_reason(model.name); !reason.empty())
    fail(root["name"], reason, model.name);
  if (root["description"]) model.description = scalar(root["description"], "description");
  if (root["references"]) read_references(root["references"], model);

  read_parameters(required(root, "parameters", "the model"), model);
  const YAML::Node coordinates = required(root, "coordinates", "the model");
  check_keys(coordinates, {"actuated", "dependent"}, "'coordinates'");
  const YAML::Node actuated = required(coordinates, "actuated", "'coordinates'");
  if (actuated.IsSequence()) check_count(actuated, limits::actuated, "actuated coordinates");
  read_coordinates(actuated, model.actuated);
  const YAML::Node dependent = required(coordinates, "dependent", "'coordinates'");
  if (dependent.IsSequence()) check_count(dependent, limits::dependent, "dependent coordinates");
  read_coordinates(dependent, model.dependent);
  if (root["definitions"]) read_definitions(root["definitions"]);
  // the kernels name a coordinate's rates <name>_d and <name>_dd
  for (const std::vector<Coordinate>* list : {&model.actuated, &model.dependent})
    for (const Coordinate& c : *list)
      for (const char* suffix : {"_d", "_dd"})
        if (const auto it = declared_at_.find(c.name + suffix); it != declared_at_.end())
          throw ModelError(it->second, "this name is the rate of coordinate '" + c.name + "' in the kernels",
                           it->first);
  if (root["frames"]) read_frames(root["frames"], model);
  read_points(required(root, "points", "the model"), model);
  const YAML::Node constraints = required(root, "constraints", "the model");
  read_constraints(constraints, model);
  if (model.closure_equations() != model.dependent.size())
    fail(constraints, "the number of closure equations (" + std::to_string(model.closure_equations()) +
                          ") must equal the number of dependent coordinates (" +
                          std::to_string(model.dependent.size()) + ")");
  check_closure_depends(model);
  if (root["link_model"]) {
    link_model_ = scalar(root["link_model"], "link_model");
    if (link_model_ != "lumped" && link_model_ != "uniform")
      fail(root["link_model"], "link_model is 'lumped' or 'uniform'", link_model_);
  }
  if (root["bodies"]) {
    read_bodies(root["bodies"], model);
    // a split of the actuator forces by groups must account for every body
    const bool grouped = !model.groups().empty();
    for (size_t i = 0; i < model.bodies.size(); ++i)
      if (grouped && model.bodies[i].group.empty())
        fail(root["bodies"][i], "every body needs a group once one body has one", model.bodies[i].name);
  }
  if (root["gravity"]) {
    const YAML::Node g = root["gravity"];
    if (!g.IsSequence() || g.size() != 3) fail(g, "gravity is a vector [gx, gy, gz]");
    model.gravity = std::vector<ex>{expression(g[0], "gravity x"), expression(g[1], "gravity y"),
                                    expression(g[2], "gravity z")};
  }
  if (const YAML::Node j = root["jacobians"]) {
    check_keys(j, {"dependent", "actuated"}, "'jacobians'");
    auto naming = [&](const YAML::Node& node, std::string& name, ex& scale) {
      check_keys(node, {"name", "scale"}, "a Jacobian naming");
      name = plain_name(required(node, "name", "a Jacobian naming"), "Jacobian name");
      if (node["scale"]) scale = expression(node["scale"], "Jacobian scale");
    };
    if (j["dependent"])
      naming(j["dependent"], model.jacobians.dependent_name, model.jacobians.dependent_scale);
    if (j["actuated"])
      naming(j["actuated"], model.jacobians.actuated_name, model.jacobians.actuated_scale);
  }
  if (const YAML::Node ik = root["inverse_kinematics"]) {
    check_keys(ik, {"branch"}, "'inverse_kinematics'");
    const YAML::Node branch = required(ik, "branch", "'inverse_kinematics'");
    if (!branch.IsMap()) fail(branch, "branch is a mapping: {q1: +, q2: -, ...}");
    for (const auto& entry : branch) {
      const std::string name = entry.first.Scalar();
      bool actuated = false;
      for (const Coordinate& c : model.actuated) actuated = actuated || c.name == name;
      if (!actuated) fail(entry.first, "branch names an unknown actuated coordinate", name);
      const std::string sign = scalar(entry.second, "branch sign");
      if (sign != "+" && sign != "-") fail(entry.second, "a branch is '+' or '-'", sign);
      model.inverse_kinematics_branch[name] = sign == "+" ? 1 : -1;
    }
  }
  if (const YAML::Node fk = root["forward_kinematics"]) {
    check_keys(fk, {"max_iterations", "tolerance", "tolerance_float", "initial_guess", "closed_form"},
               "'forward_kinematics'");
    auto number = [&](const YAML::Node& node, const std::string& what) {
      numeric value;
      const std::string text = scalar(node, what);
      if (!parse_exact_number(text, value) || !(value > 0) || value > 1)
        fail(node, what + " must be a positive number at most 1", text);
      return value.to_double();
    };
    ForwardKinematicsSettings& settings = model.forward_kinematics;
    if (const YAML::Node node = fk["max_iterations"]) {
      const std::string text = trimmed(scalar(node, "max_iterations"));
      long n = 0;
      bool integer = !text.empty() && text.size() <= 6;
      for (char c : text) integer = integer && is_digit(c);
      if (integer) n = std::stol(text);
      if (!integer || n < 1 || n > limits::max_iterations)
        fail(node, "max_iterations must be an integer from 1 to " + std::to_string(limits::max_iterations), text);
      settings.max_iterations = static_cast<int>(n);
    }
    if (fk["tolerance"]) settings.tolerance = number(fk["tolerance"], "tolerance");
    if (fk["tolerance_float"])
      settings.tolerance_float = number(fk["tolerance_float"], "tolerance_float");
    if (const YAML::Node closed = fk["closed_form"]) {
      check_keys(closed, {"free", "branch"}, "'closed_form'");
      settings.closed_form_free = scalar(required(closed, "free", "'closed_form'"), "free coordinate");
      bool dependent = false;
      for (const Coordinate& c : model.dependent) dependent = dependent || c.name == settings.closed_form_free;
      if (!dependent) fail(closed["free"], "closed_form names an unknown dependent coordinate", settings.closed_form_free);
      const std::string sign = scalar(required(closed, "branch", "'closed_form'"), "branch");
      if (sign != "+" && sign != "-") fail(closed["branch"], "a branch is '+' or '-'", sign);
      settings.closed_form_branch = sign == "+" ? 1 : -1;
      settings.closed_form_where = at(closed);
    }
    if (const YAML::Node guess = fk["initial_guess"]) {
      if (!guess.IsMap()) fail(guess, "initial_guess is a mapping: {x: expr, ...}");
      for (const auto& entry : guess) {
        const std::string name = entry.first.Scalar();
        bool dependent = false;
        for (const Coordinate& c : model.dependent) dependent = dependent || c.name == name;
        if (!dependent) fail(entry.first, "initial_guess names an unknown dependent coordinate", name);
        const ex value = expression(entry.second, "initial guess of " + name);
        for (const Coordinate& c : model.dependent)
          if (value.has(c.symbol))
            fail(entry.second, "an initial guess may use actuated coordinates and parameters only",
                 entry.second.Scalar());
        settings.initial_guess[name] = value;
      }
    }
  }
  return model;
}

}  // namespace

SourceLocation stage_location(const Model& model) {
  if (!model.constraints.empty()) return model.constraints.front().where;
  return {model.file, 1, 1};
}

Model parse_model(const std::string& text, const std::string& path) {
  return Reader(path, text).read();
}

Model load_model(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error(path + ": error: cannot open the model file");
  std::ostringstream content;
  content << file.rdbuf();
  return parse_model(content.str(), path);
}

}  // namespace mechgen

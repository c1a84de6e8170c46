// The lexical pre-check of an expression's text (check_expression_text): one left-to-right
// scan, no recursion, before GiNaC parses it. A scanner struct holds the state (the open
// parentheses and calls, what is expected next); one function per kind of token.
#include "load/internal.hpp"
#include "load/loader.hpp"
#include "model/functions.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace mechgen {

using namespace load_detail;

namespace {

using Result = std::optional<ExpressionTextError>;

std::string unexpected(char c) {
  if (c > ' ' && c < 127) return std::string("unexpected character '") + c + "'";
  static const char hex[] = "0123456789abcdef";
  const unsigned byte = static_cast<unsigned char>(c);
  return std::string("unexpected byte 0x") + hex[byte >> 4] + hex[byte & 15] +
         " (an expression is ASCII: names, numbers, + - * / ^ ( ) ,)";
}

/// The scan of one expression. Each token function advances `i` past what it read or
/// returns the problem.
class ExpressionScanner {
 public:
  ExpressionScanner(std::string_view text, const std::function<bool(std::string_view)>& is_known,
                    std::vector<NumberToken>* numbers)
      : text_(text), is_known_(is_known), numbers_(numbers) {}

  Result run() {
    if (text_.size() > limits::expression_chars)
      return error(0, "an expression has at most " + std::to_string(limits::expression_chars) + " characters", 40);
    while (true) {
      while (i_ < text_.size() && is_space(text_[i_])) ++i_;
      if (i_ == text_.size()) break;
      if (Result problem = operand_expected_ ? operand() : after_operand()) return problem;
    }
    return at_end();
  }

 private:
  struct Group {
    size_t open;                   ///< offset of '('
    const FunctionInfo* function;  ///< nullptr for a plain group
    size_t name_offset, name_length;
    int commas;
    bool empty;     ///< nothing yet after '(' or the last ','
    bool exponent;  ///< the group (or call) is an exponent
  };

  ExpressionTextError error(size_t offset, std::string message, size_t length = 1) const {
    length = std::min(length, text_.size() > offset ? text_.size() - offset : 0);
    return ExpressionTextError{offset, std::move(message), std::string(text_.substr(offset, length))};
  }

  bool in_exponent() const {
    for (const Group& g : groups_)
      if (g.exponent) return true;
    return false;
  }

  /// An operand was read: an operator, ',' or ')' comes next.
  void operand_read() {
    last_was_exponent_ = exponent_pending_;
    exponent_pending_ = false;
    operand_expected_ = false;
    signs_ = 0;
  }

  Result open(size_t at, const FunctionInfo* function, size_t name_offset, size_t name_length) {
    if (static_cast<int>(groups_.size()) >= limits::nesting)
      return error(at, "parentheses nest at most " + std::to_string(limits::nesting) + " deep");
    groups_.push_back({at, function, name_offset, name_length, 0, true, exponent_pending_ || in_exponent()});
    exponent_pending_ = false;
    signs_ = 0;
    i_ = at + 1;
    return std::nullopt;
  }

  /// Where an operand is expected: a sign, a number, a name or call, or '('.
  Result operand() {
    const char c = text_[i_];
    if (c == '+' || c == '-') {
      // GiNaC reads q^-2 + x as q^(-(2 + x)): a signed exponent needs its parentheses
      if (exponent_pending_) return error(i_, "a signed exponent needs parentheses: x^(-2)");
      if (++signs_ > limits::sign_run)
        return error(i_, "more than " + std::to_string(limits::sign_run) + " signs in a row");
      ++i_;
      return std::nullopt;
    }
    if (!groups_.empty() && (is_word(c) || c == '.' || c == '(')) groups_.back().empty = false;
    if (is_digit(c) || c == '.') return number();
    if (is_letter(c) || c == '_') return name();
    if (c == '(') return open(i_, nullptr, i_, 0);
    if (c == ')' && !groups_.empty() && groups_.back().function && groups_.back().empty &&
        groups_.back().commas == 0) {
      const Group& g = groups_.back();
      return error(g.name_offset, std::string(g.function->name) + "() needs " +
                                      std::to_string(g.function->arity) + " argument" +
                                      (g.function->arity == 1 ? "" : "s"), g.name_length);
    }
    if (c == ')' || c == ',' || c == '*' || c == '/' || c == '^')
      return error(i_, std::string("an operand is missing before '") + c + "'");
    return error(i_, unexpected(c));
  }

  Result number() {
    const size_t start = i_;
    while (i_ < text_.size() && (is_digit(text_[i_]) || text_[i_] == '.')) ++i_;
    if (i_ < text_.size() && (text_[i_] == 'e' || text_[i_] == 'E')) {
      size_t j = i_ + 1;
      if (j < text_.size() && (text_[j] == '+' || text_[j] == '-')) ++j;
      if (j < text_.size() && is_digit(text_[j])) {
        i_ = j;
        while (i_ < text_.size() && is_digit(text_[i_])) ++i_;
      }
    }
    const std::string_view token = text_.substr(start, i_ - start);
    Decimal d;
    const std::string reason = scan_decimal(token, d);
    if (!reason.empty()) return error(start, reason == "not a number" ? "malformed number" : reason, token.size());
    if (exponent_pending_) {
      // |value| ≤ power_exponent: few digits before the point, and a small decimal exponent
      const double v = std::strtod(std::string(token).c_str(), nullptr);
      if (!(std::fabs(v) <= static_cast<double>(limits::power_exponent)))
        return error(start, "a constant exponent is at most " + std::to_string(limits::power_exponent) +
                                " in magnitude", token.size());
    }
    if (numbers_) numbers_->push_back({start, token.size()});
    operand_read();
    return std::nullopt;
  }

  /// A symbol, `pi`, or a function call (the name and its '(').
  Result name() {
    const size_t start = i_;
    while (i_ < text_.size() && is_word(text_[i_])) ++i_;
    const std::string_view name = text_.substr(start, i_ - start);
    if (name.size() > limits::name_chars)
      return error(start, "a name has at most " + std::to_string(limits::name_chars) + " characters", 40);
    size_t j = i_;
    while (j < text_.size() && is_space(text_[j])) ++j;
    if (j < text_.size() && text_[j] == '(') {
      const FunctionInfo* f = find_function(name);
      if (name == "pow") return error(start, "write a power as x^y, not pow(x, y)", name.size());
      if (!f || is_known_(name))
        return error(start, "unknown function '" + std::string(name) + "' (supported: " +
                                supported_function_list() + ")", name.size());
      return open(j, f, start, name.size());
    }
    if (name != "pi" && !is_known_(name)) {
      if (find_function(name))
        return error(start, "a function needs its arguments: " + std::string(name) + "(...)", name.size());
      return error(start, "unknown symbol '" + std::string(name) + "'", name.size());
    }
    operand_read();
    return std::nullopt;
  }

  /// After an operand: an operator, ',' or ')'.
  Result after_operand() {
    const char c = text_[i_];
    if (c == '+' || c == '-' || c == '*' || c == '/') {
      operand_expected_ = true;
      last_was_exponent_ = false;
      ++i_;
      return std::nullopt;
    }
    if (c == '^') {
      if (last_was_exponent_) return error(i_, "a power of a power needs parentheses: (a^b)^c or a^(b^c)");
      if (in_exponent()) return error(i_, "a power inside an exponent (a tower such as 10^(10^10))");
      operand_expected_ = true;
      exponent_pending_ = true;
      ++i_;
      return std::nullopt;
    }
    if (c == ',') {
      if (groups_.empty() || !groups_.back().function) return error(i_, "unexpected ','");
      ++groups_.back().commas;
      groups_.back().empty = true;
      operand_expected_ = true;
      last_was_exponent_ = false;
      ++i_;
      return std::nullopt;
    }
    if (c == ')') return close();
    if (is_word(c) || c == '.' || c == '(') return error(i_, "an operator is missing before this");
    return error(i_, unexpected(c));
  }

  Result close() {
    if (groups_.empty()) return error(i_, "unbalanced ')'");
    const Group g = groups_.back();
    groups_.pop_back();
    if (g.function && g.commas + 1 != g.function->arity)
      return error(g.name_offset, std::string(g.function->name) + "() takes " +
                                      std::to_string(g.function->arity) + " argument" +
                                      (g.function->arity == 1 ? "" : "s") + ", not " +
                                      std::to_string(g.commas + 1), g.name_length);
    last_was_exponent_ = g.exponent && !in_exponent();
    ++i_;
    return std::nullopt;
  }

  Result at_end() const {
    if (!groups_.empty()) return error(groups_.back().open, "unbalanced '('");
    if (operand_expected_) {
      if (text_.find_first_not_of(" \t\r\n") == std::string_view::npos) return error(0, "an empty expression");
      return error(text_.size() ? text_.size() - 1 : 0, "the expression ends where an operand is expected");
    }
    return std::nullopt;
  }

  std::string_view text_;
  const std::function<bool(std::string_view)>& is_known_;
  std::vector<NumberToken>* numbers_;
  std::vector<Group> groups_;
  size_t i_ = 0;
  bool operand_expected_ = true;
  bool exponent_pending_ = false;   ///< the next operand is an exponent
  bool last_was_exponent_ = false;  ///< the operand just read was an exponent
  int signs_ = 0;
};

}  // namespace

std::optional<ExpressionTextError> check_expression_text(
    std::string_view text, const std::function<bool(std::string_view)>& is_known,
    std::vector<NumberToken>* numbers) {
  return ExpressionScanner(text, is_known, numbers).run();
}

}  // namespace mechgen

// exam_ and check_: model text on its way into generated files. comment_text keeps a comment
// one harmless line; string_literal_text reads back (by an independent decoder written here,
// following the C escape rules) as the original bytes, for a hostile set and for seeded random
// byte strings.
#include "emit/source_text.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace std::string_literals;

/// Hostile model texts: line breaks into code, comment terminators, splices, trigraphs, NUL.
const std::vector<std::string>& hostile() {
  static const std::vector<std::string> texts{
      "\n#define x 1",
      "\r\n#include <cstdlib>\n",
      "*/ int x; /*",
      "**/",
      "*\x01/",
      "\\",
      "a line splice \\",
      "\\\n",
      "\"",
      "\" ; system(\"rm\"); \"",
      "?" "?/",  // split: the test source must hold no trigraph itself
      "?" "?=define x",
      "???",
      "???" "?/",
      "?\n?",
      "tab\there, vt\v, ff\f, bell\a, del\x7f, esc\x1b",
      "embedded\0NUL"s,
      "\0"s,
      "\0001"s,  // NUL then a digit: an octal escape must not absorb it
      "\x01" "7",
      "/* nested",
      "//",
      "µ, ∂Γ/∂q, ²",
      "\xff\xfe invalid UTF-8 \x80",
      "",
  };
  return texts;
}

std::vector<std::string> random_strings(unsigned seed, int count) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> length(0, 40);
  std::uniform_int_distribution<int> byte(0, 255);
  // biased towards the characters that matter
  const std::string special = "\\\"?*/\n\r\t\0 01234567x"s;
  std::uniform_int_distribution<int> coin(0, 2);
  std::uniform_int_distribution<size_t> pick(0, special.size() - 1);
  std::vector<std::string> out;
  for (int i = 0; i < count; ++i) {
    std::string s;
    for (int n = length(rng); n > 0; --n)
      s += coin(rng) == 0 ? special[pick(rng)] : static_cast<char>(byte(rng));
    out.push_back(s);
  }
  return out;
}

/// Decodes the contents of a C string literal (between the quotes) as a compiler does;
/// throws on what a compiler would reject or read differently (an unescaped quote, a raw
/// newline, an unknown escape, a trigraph).
std::string unescape(const std::string& literal) {
  std::string out;
  for (size_t i = 0; i < literal.size(); ++i) {
    const char c = literal[i];
    if (c == '"') throw std::invalid_argument("unescaped quote");
    if (c == '\n' || c == '\r') throw std::invalid_argument("raw line break");
    if (c == '?' && i + 1 < literal.size() && literal[i + 1] == '?') throw std::invalid_argument("trigraph prefix ??");
    if (c != '\\') {
      out += c;
      continue;
    }
    if (++i == literal.size()) throw std::invalid_argument("backslash at the end");
    const char e = literal[i];
    switch (e) {
      case '\\': out += '\\'; break;
      case '"': out += '"'; break;
      case '\'': out += '\''; break;
      case '?': out += '?'; break;
      case 'a': out += '\a'; break;
      case 'b': out += '\b'; break;
      case 'f': out += '\f'; break;
      case 'n': out += '\n'; break;
      case 'r': out += '\r'; break;
      case 't': out += '\t'; break;
      case 'v': out += '\v'; break;
      default: {
        if (e < '0' || e > '7') throw std::invalid_argument(std::string("unknown escape \\") + e);
        int value = 0, digits = 0;
        while (digits < 3 && i < literal.size() && literal[i] >= '0' && literal[i] <= '7')
          value = value * 8 + (literal[i++] - '0'), ++digits;
        --i;
        if (value > 255) throw std::invalid_argument("octal escape out of range");
        out += static_cast<char>(value);
      }
    }
  }
  return out;
}

TEST(SourceText, DecoderSelfCheck) {
  EXPECT_EQ(unescape(R"(a\\b\"c\?d\101\0012)"), "a\\b\"c?dA\0012"s);
  EXPECT_THROW(unescape("\""), std::invalid_argument);
  EXPECT_THROW(unescape("?" "?/"), std::invalid_argument);
  EXPECT_THROW(unescape("\\"), std::invalid_argument);
}

/// What a comment's text must never contain: a line end or other control character, the end
/// of a block comment, a backslash (a // comment ending in one splices the next line), a
/// trigraph's "??".
void expect_safe_comment(const std::string& input) {
  const std::string c = mechgen::comment_text(input);
  for (unsigned char u : c) EXPECT_FALSE(u < 0x20 || u == 0x7f) << "control character " << int(u) << " in: " << c;
  EXPECT_EQ(c.find("*/"), std::string::npos) << c;
  EXPECT_EQ(c.find('\\'), std::string::npos) << c;
  EXPECT_EQ(c.find("??"), std::string::npos) << c;
}

TEST(SourceText, CommentTextOfHostileText) {
  for (const std::string& s : hostile()) expect_safe_comment(s);
  EXPECT_EQ(mechgen::comment_text("\n#define x 1"), " #define x 1");
  EXPECT_EQ(mechgen::comment_text("embedded\0NUL"s), "embedded NUL");
}

TEST(SourceText, CommentTextOfRandomBytes) {
  for (const std::string& s : random_strings(11, 5000)) {
    expect_safe_comment(s);
    if (::testing::Test::HasFailure()) break;
  }
}

// BUG (found by this test): comment_text leaves "/*" as it is, and the emitters put model text
// (the references' `source`) inside /* */ comments of the C ABI header; GCC and Clang warn
// "/*" within comment (-Wcomment, part of -Wall), an error under -Werror. A model file whose
// `references: {source: "a /* b"}` makes the emitted mechgen_<model>.h fail to build.
TEST(SourceText, CommentTextOpensNoNestedBlockComment) {
  for (const std::string& s : hostile()) EXPECT_EQ(mechgen::comment_text(s).find("/*"), std::string::npos) << s;
  for (const std::string& s : random_strings(12, 2000))
    EXPECT_EQ(mechgen::comment_text(s).find("/*"), std::string::npos) << mechgen::comment_text(s);
}

TEST(SourceText, CommentTextKeepsOrdinaryText) {
  for (const std::string& s : {"rod length"s, "mass at P [kg]"s, "Γ_depᵀ λ = E_dep, ½ m v²"s, "a/b * c"s, "what?"s})
    EXPECT_EQ(mechgen::comment_text(s), s);
}

TEST(SourceText, StringLiteralTextReadsBackHostileText) {
  for (const std::string& s : hostile()) {
    const std::string lit = mechgen::string_literal_text(s);
    EXPECT_EQ(lit.find('\n'), std::string::npos);
    EXPECT_EQ(lit.find('\0'), std::string::npos);
    std::string back;
    EXPECT_NO_THROW(back = unescape(lit)) << lit;
    EXPECT_EQ(back, s) << "literal: " << lit;
  }
  EXPECT_EQ(mechgen::string_literal_text("plain text"), "plain text");
}

TEST(SourceText, StringLiteralTextReadsBackRandomBytes) {
  for (const std::string& s : random_strings(13, 5000)) {
    const std::string lit = mechgen::string_literal_text(s);
    for (unsigned char u : lit) ASSERT_FALSE(u < 0x20 || u == 0x7f) << "raw control character in " << lit;
    std::string back;
    ASSERT_NO_THROW(back = unescape(lit)) << lit;
    ASSERT_EQ(back, s) << "literal: " << lit;
  }
}

}  // namespace

// exam_: the emitter's Printer — $var$ substitution, "$$", errors for unknown or unmatched
// names, indentation of each new line (never mid-line, never on empty lines), scopes.
#include "emit/printer.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace {

using mechgen::Printer;

std::string printed(const std::string& text, const Printer::Vars& vars = {}) {
  Printer p;
  p.print(text, vars);
  return p.text();
}

TEST(Printer, SubstitutesVariables) {
  EXPECT_EQ(printed("int $name$ = $value$;\n", {{"name", "x"}, {"value", "42"}}), "int x = 42;\n");
  EXPECT_EQ(printed("$a$$b$", {{"a", "left"}, {"b", "right"}}), "leftright");
  EXPECT_EQ(printed("$a$ and $a$", {{"a", "twice"}}), "twice and twice");
  EXPECT_EQ(printed("no variables at all"), "no variables at all");
  // values are not themselves expanded
  EXPECT_EQ(printed("$v$", {{"v", "$w$"}, {"w", "no"}}), "$w$");
  EXPECT_EQ(printed("[$e$]", {{"e", ""}}), "[]");
}

TEST(Printer, DoubleDollarIsALiteralDollar) {
  EXPECT_EQ(printed("cost: $$5"), "cost: $5");
  EXPECT_EQ(printed("$$$$"), "$$");
  EXPECT_EQ(printed("$$$x$$$", {{"x", "1"}}), "$1$");
}

TEST(Printer, UnknownVariableIsALogicError) {
  Printer p;
  EXPECT_THROW(p.print("int $missing$;", {{"present", "x"}}), std::logic_error);
  EXPECT_THROW(p.print("$missing$"), std::logic_error);
}

TEST(Printer, UnmatchedDollarIsALogicError) {
  Printer p;
  EXPECT_THROW(p.print("price $5"), std::logic_error);
  EXPECT_THROW(p.print("$name", {{"name", "x"}}), std::logic_error);
}

TEST(Printer, IndentsEachNewLineNotMidLine) {
  Printer p;
  p.print("a {\n");
  p.indent();
  p.print("b;\nc;\n");
  p.print("d");
  p.print("e");       // mid-line: no indentation
  p.print(" $v$;\n", {{"v", "f"}});
  p.outdent();
  p.print("}\n");
  EXPECT_EQ(p.text(), "a {\n  b;\n  c;\n  de f;\n}\n");
}

TEST(Printer, IndentationAppliesToLinesStartingWithAVariable) {
  Printer p;
  p.indent();
  p.print("$stmt$\n$stmt$\n", {{"stmt", "x = 1;"}});
  EXPECT_EQ(p.text(), "  x = 1;\n  x = 1;\n");
}

TEST(Printer, AValueEndingInNewlineStartsANewLine) {
  Printer p;
  p.indent();
  p.print("$line$next\n", {{"line", "first\n"}});
  EXPECT_EQ(p.text(), "  first\n  next\n");
}

TEST(Printer, EmptyLinesGetNoTrailingSpaces) {
  Printer p;
  p.indent();
  p.indent();
  p.print("a\n\nb\n");
  p.print("$empty$\n", {{"empty", ""}});
  EXPECT_EQ(p.text(), "    a\n\n    b\n\n");
}

TEST(Printer, ScopesNestAndOutdentOnDestruction) {
  Printer p;
  p.print("0\n");
  {
    Printer::Scope one(p);
    p.print("1\n");
    {
      Printer::Scope two(p);
      p.print("2\n");
    }
    p.print("1 again\n");
  }
  p.print("0 again\n");
  EXPECT_EQ(p.text(), "0\n  1\n    2\n  1 again\n0 again\n");
  EXPECT_THROW(p.outdent(), std::logic_error) << "every scope has outdented";
}

TEST(Printer, OutdentBelowZeroIsALogicError) {
  Printer p;
  EXPECT_THROW(p.outdent(), std::logic_error);
  p.indent();
  p.outdent();
  EXPECT_THROW(p.outdent(), std::logic_error);
  p.print("x\n");
  EXPECT_EQ(p.text(), "x\n") << "a failed outdent leaves the indentation at zero";
}

}  // namespace

// exam_: every broken model file yields exactly the error written in its first line, and
// the valid models load with the counts they declare.
#include "load/loader.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace {

std::string expected_error(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string first;
  std::getline(in, first);
  const std::string marker = "# expect: ";
  return first.rfind(marker, 0) == 0 ? first.substr(marker.size()) : "";
}

TEST(Loader, EveryBrokenModelGivesItsExactError) {
  const std::filesystem::path folder = std::filesystem::path(MECHGEN_SOURCE_DIR) / "tests/models/broken";
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    const std::string want = expected_error(entry.path());
    ASSERT_FALSE(want.empty()) << entry.path() << " has no '# expect:' line";
    std::ifstream in(entry.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    try {
      mechgen::parse_model(text, entry.path().filename().string());
      ADD_FAILURE() << entry.path().filename() << " loaded, but should fail with: " << want;
    } catch (const mechgen::ModelError& error) {
      EXPECT_EQ(error.formatted(), want) << entry.path().filename();
    }
  }
  EXPECT_GE(files, 10);
}

TEST(Loader, PrismaticDeltaDeclaresWhatTheIssueFixes) {
  const mechgen::Model m = mechgen::load_model(std::string(MECHGEN_SOURCE_DIR) + "/models/prismatic_delta.yaml");
  const std::vector<std::pair<std::string, double>> expected = {
      {"s_B", 0.218}, {"s_P", 0.050}, {"l", 0.218}, {"PQ", 0.030},
      {"m_cart", 0.25}, {"m_link", 0.02}, {"m_plat", 0.5}, {"g", 9.81}};
  ASSERT_EQ(m.parameters.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(m.parameters[i].name, expected[i].first);
    EXPECT_EQ(m.parameters[i].value.to_double(), expected[i].second);
  }
  ASSERT_EQ(m.actuated.size(), 3u);
  ASSERT_EQ(m.dependent.size(), 3u);
  EXPECT_EQ(m.actuated[0].name + m.actuated[1].name + m.actuated[2].name, "q1q2q3");
  EXPECT_EQ(m.dependent[0].name + m.dependent[1].name + m.dependent[2].name, "xyz");
  ASSERT_EQ(m.constraints.size(), 3u);
  for (const auto& c : m.constraints) EXPECT_EQ(c.kind, mechgen::Constraint::Kind::distance);
}

TEST(Loader, DecimalsAreExactRationals) {
  GiNaC::numeric v;
  ASSERT_TRUE(mechgen::parse_exact_number("0.218", v));
  EXPECT_EQ(v, GiNaC::numeric(109, 500));
  ASSERT_TRUE(mechgen::parse_exact_number("-1e-3", v));
  EXPECT_EQ(v, GiNaC::numeric(-1, 1000));
  ASSERT_TRUE(mechgen::parse_exact_number("3/4", v));
  EXPECT_EQ(v, GiNaC::numeric(3, 4));
  EXPECT_FALSE(mechgen::parse_exact_number("0.5m", v));
  EXPECT_FALSE(mechgen::parse_exact_number(".", v));
}

// check_expression_text: the first problem of a text, at its byte offset.
std::optional<mechgen::ExpressionTextError> text_problem(const std::string& text) {
  const auto known = [](std::string_view name) { return name == "q" || name == "x" || name == "l"; };
  return mechgen::check_expression_text(text, known);
}

void expect_problem(const std::string& text, size_t offset, const std::string& part) {
  const auto problem = text_problem(text);
  ASSERT_TRUE(problem.has_value()) << text;
  EXPECT_EQ(problem->offset, offset) << text << ": " << problem->message;
  EXPECT_NE(problem->message.find(part), std::string::npos) << text << ": " << problem->message;
}

TEST(Loader, ExpressionTextAcceptsTheModelsExpressions) {
  for (const char* text : {"x", "-q", "q^2 + x^2 - l^2", "sqrt(l^2 - (x - 1/2)^2)", "atan2(q, -x)",
                           "sin(pi/4)*cos(q)", "q^(1/2)", "q^(-2)", "1e-3*x", ".5*q", "-(-(+q))",
                           "abs(q) + exp(-q^2) + log(l)", "(q^2)^3", "2^(-3)"})
    EXPECT_FALSE(text_problem(text).has_value()) << text << ": " << text_problem(text)->message;
}

TEST(Loader, ExpressionTextLocatesEveryProblem) {
  expect_problem("sin()", 0, "needs 1 argument");
  expect_problem("x + atan2()", 4, "needs 2 arguments");
  expect_problem("atan2(q)", 0, "takes 2 arguments, not 1");
  expect_problem("sqrt(q, x)", 0, "takes 1 argument, not 2");
  expect_problem("q + sinh(q)", 4, "unknown function 'sinh'");
  expect_problem("pow(q, 2)", 0, "x^y");
  expect_problem("q + w", 4, "unknown symbol 'w'");
  expect_problem("q + sin", 4, "needs its arguments");
  expect_problem(std::string(33, '(') + "q" + std::string(33, ')'), 32, "nest at most 32");
  expect_problem("q - ----x", 7, "signs in a row");
  expect_problem("q*" + std::string(41, '1'), 2, "at most 40 digits");
  expect_problem("1e401*q", 0, "exponent is at most 400");
  expect_problem("2^100000000", 2, "exponent is at most 64");
  expect_problem("2^-65", 2, "signed exponent needs parentheses");
  expect_problem("10^(10^10)", 6, "power inside an exponent");
  expect_problem("x^2^3", 3, "power of a power");
  expect_problem("q + " + std::string(65, 'y'), 4, "at most 64 characters");
  expect_problem(std::string(5000, 'q'), 0, "at most 4096 characters");
  expect_problem("(q + 1", 0, "unbalanced '('");
  expect_problem("q)", 1, "unbalanced ')'");
  expect_problem("2 q", 2, "operator is missing");
  expect_problem("q # 1", 2, "unexpected character '#'");
  expect_problem("q\x01", 1, "unexpected byte 0x01");
  expect_problem("q +", 2, "ends where an operand");
  expect_problem("  ", 0, "empty");
  expect_problem("1.2.3", 0, "malformed number");
  expect_problem("q, x", 1, "unexpected ','");
}

TEST(Loader, NumbersAreFiniteDoublesOfBoundedSize) {
  GiNaC::numeric v;
  std::string why;
  EXPECT_FALSE(mechgen::parse_exact_number("1e400", v, &why));
  EXPECT_NE(why.find("finite double"), std::string::npos) << why;
  EXPECT_FALSE(mechgen::parse_exact_number("1e-400", v, &why));
  EXPECT_NE(why.find("underflow"), std::string::npos) << why;
  EXPECT_FALSE(mechgen::parse_exact_number("1e99999999999999999999", v, &why));
  EXPECT_NE(why.find("exponent"), std::string::npos) << why;
  EXPECT_FALSE(mechgen::parse_exact_number(std::string(50000, '1'), v, &why));
  EXPECT_NE(why.find("40 digits"), std::string::npos) << why;
  EXPECT_FALSE(mechgen::parse_exact_number("1/0", v, &why));
  ASSERT_TRUE(mechgen::parse_exact_number("1.7976931348623157e308", v));
  EXPECT_EQ(v.to_double(), 1.7976931348623157e308);
  ASSERT_TRUE(mechgen::parse_exact_number("5e-324", v));
  ASSERT_TRUE(mechgen::parse_exact_number("0e999", v) == false || v.is_zero());
  ASSERT_TRUE(mechgen::parse_exact_number(" -0.000 ", v));
  EXPECT_TRUE(v.is_zero());
}

TEST(Loader, ReservedNamesFollowOneRule) {
  for (const char* name : {"and", "or", "not", "nullptr", "constexpr", "NAN", "INFINITY", "HUGE_VAL",
                           "EOF", "NULL", "errno", "assert", "M_PI", "FLT_MAX", "DBL_EPSILON", "_Bool",
                           "_x", "a__b", "mechgen_q", "MECHGEN", "MechGenX", "in", "out", "p", "u",
                           "delta", "estimate", "solved", "status", "T", "system3", "solution0", "prepared", "prepared4", "roots1",
                           "pivot2_ok", "t0", "k17", "lambda1", "Q2_left", "fk_x", "fd_G1", "std", "sqrt", "fabs",
                           "I", "restrict", "char8_t"})
    EXPECT_FALSE(mechgen::reserved_name_reason(name).empty()) << name;
  for (const char* name : {"x", "q1", "s_B", "PQ", "I_Gb", "J_q", "m_cart", "and_", "Delta", "tk", "lambda",
                           "pivot", "theta", "prepare"})
    EXPECT_TRUE(mechgen::reserved_name_reason(name).empty()) << name << ": " << mechgen::reserved_name_reason(name);
  for (const std::string& name : std::vector<std::string>{"int", "class", "std", "status", "params",
                                                          "inverse_kinematics", "closure", "mechgen_x", "Slider",
                                                          "a__b", "x_", std::string(65, 'a')})
    EXPECT_FALSE(mechgen::model_name_reason(name).empty()) << name;
  EXPECT_TRUE(mechgen::model_name_reason("prismatic_delta").empty());
  EXPECT_TRUE(mechgen::model_name_reason("capaman").empty());
}

TEST(Loader, TheTextOverloadLoadsWhatTheFileDoes) {
  const std::string path = std::string(MECHGEN_SOURCE_DIR) + "/tests/models/slider.yaml";
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(mechgen::parse_model(text, "slider.yaml").parameters.size(), 3u);
  EXPECT_THROW(mechgen::parse_model(text + "---\nname: b\n", "s.yaml"), mechgen::ModelError);
  EXPECT_THROW(mechgen::parse_model(text + "name: again\n", "s.yaml"), mechgen::ModelError);
}

}  // namespace

// exam_: every broken model file yields exactly the error written in its first line, and
// the valid models load with the counts they declare.
#include "loader.hpp"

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

}  // namespace

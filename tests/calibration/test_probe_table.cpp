// calibration/probe_table.hpp: the columns it reads and every error's FILE:LINE:COLUMN.
#include "probe_table.hpp"

#include <gtest/gtest.h>

namespace {

using mechgen::calibration::parse_probe_table;
using mechgen::calibration::ProbeFileError;

const std::vector<std::string> columns = {"q1", "q2", "q3", "height"};

std::string error_of(const std::string& text) {
  try {
    parse_probe_table("p.csv", text, columns);
  } catch (const ProbeFileError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ProbeTable, ReadsTheNamedColumnsInAnyOrderAndSkipsCommentsAndExtras) {
  const auto table = parse_probe_table("p.csv", "# probes\n\nx, height,q3,q2,q1\n9,0.5,3,2,1\r\n7,-1e-3,6,5,4\n", columns);
  ASSERT_EQ(table.rows.size(), 2u);
  EXPECT_EQ(table.rows[0], (std::vector<double>{1, 2, 3, 0.5}));
  EXPECT_EQ(table.rows[1], (std::vector<double>{4, 5, 6, -1e-3}));
}

TEST(ProbeTable, LocatesEveryError) {
  EXPECT_EQ(error_of("q1,q2,height\n1,2,3\n"), "p.csv:1:1: error: no column 'q3' in the header: 'q1,q2,height'");
  EXPECT_EQ(error_of("q1,q2,q3,q1,height\n"), "p.csv:1:10: error: column 'q1' appears twice: 'q1'");
  EXPECT_EQ(error_of("q1,q2,q3,height\n1,2,x3,0\n"), "p.csv:2:5: error: not a number: 'x3'");
  EXPECT_EQ(error_of("q1,q2,q3,height\n1,2, 3,\n"), "p.csv:2:8: error: not a number: ''");
  EXPECT_EQ(error_of("q1,q2,q3,height\n1,2,3,inf\n"), "p.csv:2:7: error: not a finite number: 'inf'");
  EXPECT_EQ(error_of("q1,q2,q3,height\n1,2,3\n"), "p.csv:2:6: error: 3 fields, the header has 4: '1,2,3'");
  EXPECT_EQ(error_of("q1,q2,q3,height\n"), "p.csv:2:1: error: no probes after the header: 'q1,q2,q3,height'");
  EXPECT_EQ(error_of("# nothing\n"), "p.csv:2:1: error: no header (the file is empty): ''");
}

}  // namespace

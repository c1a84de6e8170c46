// `mechgen gcode` as a user drives it: the committed sliced job against `mechgen eval
// inverse_dynamics_task` on the same samples, the static sum at rest (paper 001, eq. 17: the
// carts carry the whole weight), poses outside the workspace reported with their G-code line,
// transmissions, the figure, usage errors; and `mechgen eval --keep-inputs`.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;

struct Result {
  int exit_code = -1;
  std::string out, err;
};

fs::path scratch() {
  const fs::path dir = fs::temp_directory_path() / ("mechgen_gcode_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs mechgen in the source folder with `input` on stdin.
Result mechgen(const std::string& args, const std::string& input = "") {
  const fs::path dir = scratch();
  { std::ofstream(dir / "stdin") << input; }
  const std::string command = std::string("cd ") + MECHGEN_SOURCE_DIR + " && " + MECHGEN_EXECUTABLE + " " + args + " < " +
                              (dir / "stdin").string() + " > " + (dir / "stdout").string() + " 2> " + (dir / "stderr").string();
  const int status = std::system(command.c_str());
  Result r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(dir / "stdout");
  r.err = slurp(dir / "stderr");
  return r;
}

/// A CSV with a header: rows of fields, and the column of each name (the first, for a repeated one).
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::map<std::string, size_t> column;
  double number(size_t row, const std::string& name) const { return std::stod(rows.at(row).at(column.at(name))); }
};

Csv parse_csv(const std::string& text) {
  Csv csv;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::istringstream f(line);
    for (std::string field; std::getline(f, field, ',');) fields.push_back(field);
    if (!line.empty() && line.back() == ',') fields.push_back("");
    if (csv.header.empty()) {
      csv.header = fields;
      for (size_t c = fields.size(); c-- > 0;) csv.column[fields[c]] = c;
    } else {
      csv.rows.push_back(fields);
    }
  }
  return csv;
}

const std::string model = "models/prismatic_delta.yaml";
const std::string job = "examples/gcode/test_cylinder.gcode";
const char* const pose_columns[] = {"t", "line", "x", "y", "z", "x_d", "y_d", "z_d", "x_dd", "y_dd", "z_dd"};

/// The summary's row for `name`: peak, time of the peak, line of the peak, RMS.
std::array<double, 4> summary_row(const std::string& summary, const std::string& name) {
  std::istringstream in(summary);
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string first, unit;
    words >> first;
    if (first != name) continue;
    std::array<double, 4> v{};
    words >> unit >> v[0] >> v[1] >> v[2] >> v[3];
    return v;
  }
  ADD_FAILURE() << "no row " << name << " in\n" << summary;
  return {};
}

TEST(GcodeCommand, TheCommittedJobsPeaksAgreeWithEvalAtTheSameSamples) {
  {
    std::ifstream in(std::string(MECHGEN_SOURCE_DIR) + "/" + job);
    int lines = 0;
    for (std::string l; std::getline(in, l);) ++lines;
    EXPECT_GE(lines, 2000) << "the committed job is a few thousand lines";
  }
  const fs::path dir = scratch();
  const Result run = mechgen("gcode " + model + " " + job + " --rate 50 -o " + (dir / "job.csv").string() +
                             " --summary " + (dir / "summary.txt").string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string summary = slurp(dir / "summary.txt");
  EXPECT_NE(summary.find("every sample ok"), std::string::npos) << summary;
  EXPECT_NE(summary.find("offset (0, 0, 30) mm"), std::string::npos) << summary;
  const Csv forces = parse_csv(slurp(dir / "job.csv"));
  ASSERT_GT(forces.rows.size(), 10000u);

  // the pose columns (and t and line, which eval passes through) → eval inverse_dynamics_task
  std::string poses;
  for (const char* name : pose_columns) poses += std::string(poses.empty() ? "" : ",") + name;
  poses += '\n';
  for (const auto& row : forces.rows) {
    for (size_t k = 0; k < std::size(pose_columns); ++k) poses += (k ? "," : "") + row.at(forces.column.at(pose_columns[k]));
    poses += '\n';
  }
  const Result eval = mechgen("eval " + model + " inverse_dynamics_task --keep-inputs", poses);
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  const Csv evaluated = parse_csv(eval.out);
  ASSERT_EQ(evaluated.rows.size(), forces.rows.size());
  EXPECT_EQ(evaluated.header.at(0), "t");
  EXPECT_EQ(evaluated.header.at(std::size(pose_columns)), "Q1");
  for (const std::string q : {"Q1", "Q2", "Q3"}) {
    double peak = 0, peak_t = 0, sum2 = 0;
    int peak_line = 0;
    for (size_t r = 0; r < evaluated.rows.size(); ++r) {
      ASSERT_EQ(evaluated.rows[r].at(0), forces.rows[r].at(0)) << "t passes through";
      const double value = evaluated.number(r, q);
      ASSERT_NEAR(value, forces.number(r, q), 1e-12 * std::abs(value)) << q << " row " << r;
      sum2 += value * value;
      if (std::abs(value) > peak) peak = std::abs(value), peak_t = evaluated.number(r, "t"), peak_line = std::stoi(evaluated.rows[r].at(1));
    }
    const auto row = summary_row(summary, q);
    EXPECT_NEAR(row[0], peak, 1e-5 * peak) << q;
    EXPECT_NEAR(row[1], peak_t, 1e-4) << q;
    EXPECT_EQ(static_cast<int>(row[2]), peak_line) << q;
    EXPECT_NEAR(row[3], std::sqrt(sum2 / static_cast<double>(evaluated.rows.size())), 1e-5 * peak) << q;
  }
}

TEST(GcodeCommand, AtRestTheActuatorForcesSumToTheWeightEq17) {
  // paper 001, eq. 17: with the rails vertical the carts carry the whole weight at rest,
  // ΣQ = g (3 m_cart + 6 m_link + m_plat), anywhere; the masses from the model file
  const YAML::Node file = YAML::LoadFile(std::string(MECHGEN_SOURCE_DIR) + "/" + model);
  std::map<std::string, double> p;
  for (const auto& parameter : file["parameters"]) p[parameter["name"].as<std::string>()] = parameter["value"].as<double>();
  const double weight = p.at("g") * (3 * p.at("m_cart") + 6 * p.at("m_link") + p.at("m_plat"));
  EXPECT_NEAR(weight, 13.4397, 5e-5);  // the value the paper prints
  const Result run = mechgen("gcode " + model + " - --rate 100", "G1 X20 Y-10 Z15 F3000\nG4 P200\nG1 X-30 Y25 Z40\nG4 S0.1\n");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const Csv csv = parse_csv(run.out);
  int at_rest = 0;
  for (size_t r = 0; r < csv.rows.size(); ++r) {
    const std::string line = csv.rows[r].at(1);
    if (line != "2" && line != "4") continue;
    ++at_rest;
    EXPECT_EQ(csv.number(r, "x_d"), 0);
    EXPECT_NEAR(csv.number(r, "Q1") + csv.number(r, "Q2") + csv.number(r, "Q3"), weight, 1e-12) << "row " << r;
  }
  EXPECT_GE(at_rest, 20);
}

TEST(GcodeCommand, PosesOutsideTheWorkspaceAreReportedWithTheirLine) {
  const Result run = mechgen("gcode " + model + " - --rate 100", "G1 X10 F3000\nG1 X300 ; beyond the rods\nG1 X0\n");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("samples not ok"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("line 2 (t "), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("outside_workspace"), std::string::npos) << run.err;
  const Csv csv = parse_csv(run.out);
  int outside = 0;
  for (const auto& row : csv.rows) {
    ASSERT_EQ(row.size(), csv.header.size());
    if (row.back() == "ok") continue;
    ++outside;
    EXPECT_EQ(row.back(), "outside_workspace");
    EXPECT_TRUE(row.at(1) == "2" || row.at(1) == "3") << row.at(1);
    EXPECT_EQ(row.at(csv.column.at("Q1")), "");
  }
  EXPECT_GT(outside, 0);
  EXPECT_NE(run.err.find(std::to_string(outside) + " of " + std::to_string(csv.rows.size()) + " samples not ok"),
            std::string::npos) << run.err;
}

TEST(GcodeCommand, TransmissionsGiveMotorTorqueAndSpeed) {
  const double pi = 3.14159265358979323846;
  const std::string moves = "G1 X20 Y-10 Z15 F6000\nG1 X-20 Y10\n";
  const Csv pulley = parse_csv(mechgen("gcode " + model + " - --rate 200 --pulley-radius 10", moves).out);
  const Csv screw = parse_csv(mechgen("gcode " + model + " - --rate 200 --lead 8", moves).out);
  ASSERT_EQ(pulley.rows.size(), screw.rows.size());
  for (size_t r = 0; r < pulley.rows.size(); r += 7) {
    for (const std::string q : {"q1", "q2", "q3"}) {
      const double force = pulley.number(r, "Q" + q.substr(1)), speed = pulley.number(r, q + "_d");
      EXPECT_NEAR(pulley.number(r, "torque_" + q), force * 0.010, 1e-12);
      EXPECT_NEAR(pulley.number(r, "rpm_" + q), speed / 0.010 * 60 / (2 * pi), 1e-9);
      EXPECT_NEAR(screw.number(r, "torque_" + q), force * 0.008 / (2 * pi), 1e-12);
      EXPECT_NEAR(screw.number(r, "rpm_" + q), speed / 0.008 * 60, 1e-9);
      EXPECT_NEAR(pulley.number(r, "power_" + q), force * speed, 1e-12);
    }
  }
}

TEST(GcodeCommand, DrawsTheForcesWithThePeaksLines) {
  if (!fs::exists("/usr/bin/gnuplot")) GTEST_SKIP() << "no gnuplot";
  const fs::path dir = scratch();
  fs::remove(dir / "forces.png");
  const Result run = mechgen("gcode " + model + " - -o " + (dir / "f.csv").string() + " --plot " + (dir / "forces.png").string(),
                             "G1 X20 F6000\nG1 Y20\nG1 X0 Y0\n");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_GT(fs::file_size(dir / "forces.png"), 1000u);
  const std::string script = slurp(dir / "forces.png.gp");
  EXPECT_NE(script.find("G-code line"), std::string::npos);
  EXPECT_NE(script.find("actuator force (N)"), std::string::npos);
}

TEST(GcodeCommand, UsageAndInputErrors) {
  EXPECT_EQ(mechgen("gcode " + model).exit_code, 2);
  EXPECT_EQ(mechgen("gcode " + model + " - --plot x.png", "G1 X1\n").exit_code, 2);
  EXPECT_EQ(mechgen("gcode " + model + " - --rate 0", "G1 X1\n").exit_code, 2);
  EXPECT_EQ(mechgen("gcode " + model + " - --lead 8 --pulley-radius 5", "G1 X1\n").exit_code, 2);
  EXPECT_EQ(mechgen("gcode " + model + " - --offset 1,2", "G1 X1\n").exit_code, 2);
  EXPECT_EQ(mechgen("gcode " + model + " - --frobnicate", "G1 X1\n").exit_code, 2);
  const Result arc = mechgen("gcode " + model + " -", "G1 X1\nG2 X2 Y2 I1 J0\n");
  EXPECT_EQ(arc.exit_code, 2);
  EXPECT_NE(arc.err.find("<stdin>:2: arcs (G2/G3) are not supported"), std::string::npos) << arc.err;
  const Result missing = mechgen("gcode " + model + " no/such/job.gcode");
  EXPECT_EQ(missing.exit_code, 4);
  EXPECT_NE(missing.err.find("error: cannot read no/such/job.gcode"), std::string::npos) << missing.err;
  const Result help = mechgen("gcode --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("gcode MODEL JOB.gcode"), std::string::npos);
}

TEST(EvalKeepInputs, EveryInputColumnPassesThroughBeforeTheOutputs) {
  const std::string in = "t,x,y,z,note\n0.5,0,0,0.03,first\n0.75,0.01,0,0.05,second\n";
  const Result kept = mechgen("eval " + model + " inverse_kinematics --keep-inputs", in);
  ASSERT_EQ(kept.exit_code, 0) << kept.err;
  const Csv csv = parse_csv(kept.out);
  EXPECT_EQ(csv.header, (std::vector<std::string>{"t", "x", "y", "z", "note", "q1", "q2", "q3", "status"}));
  ASSERT_EQ(csv.rows.size(), 2u);
  EXPECT_EQ(csv.rows[1].at(0), "0.75");
  EXPECT_EQ(csv.rows[1].at(4), "second");
  const Csv plain = parse_csv(mechgen("eval " + model + " inverse_kinematics", in).out);
  EXPECT_EQ(plain.header, (std::vector<std::string>{"q1", "q2", "q3", "status"}));
  EXPECT_EQ(plain.rows[1].at(0), csv.rows[1].at(5));  // the same outputs
}

}  // namespace

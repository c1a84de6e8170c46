// exam_: the mechgen command as a user drives it — CSV through eval (compiled and GiNaC
// paths), --set for another geometry checked against the independent reference, exit codes,
// located errors for broken models, and no file written when generation fails.
#include "capaman_reference.hpp"
#include "prismatic_delta_reference.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

namespace {

struct Result {
  int exit_code = -1;
  std::string out, err;
};

/// Runs mechgen with `args` and `input` on stdin (`env`: NAME=VALUE assignments before it).
Result mechgen(const std::string& args, const std::string& input = "", const std::string& env = "") {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("mechgen_cli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  { std::ofstream(dir / "in.csv") << input; }
  const std::string command = std::string("cd ") + MECHGEN_SOURCE_DIR + " && " + env + " " + MECHGEN_EXECUTABLE + " " + args +
                              " < " + (dir / "in.csv").string() + " > " + (dir / "out").string() + " 2> " +
                              (dir / "err").string();
  const int status = std::system(command.c_str());
  Result r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream out(dir / "out"), err(dir / "err");
  std::stringstream o, e;
  o << out.rdbuf();
  e << err.rdbuf();
  r.out = o.str();
  r.err = e.str();
  return r;
}

std::vector<std::vector<std::string>> csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> row;
    std::istringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) row.push_back(f);
    if (!line.empty() && line.back() == ',') row.push_back("");
    rows.push_back(row);
  }
  return rows;
}

const std::string model = "models/prismatic_delta.yaml";

TEST(Cli, HelpAndUsage) {
  const Result help = mechgen("--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("usage: mechgen"), std::string::npos);
  EXPECT_NE(help.out.find("3 bad model file,\n  4 an I/O error"), std::string::npos) << help.out;
  EXPECT_EQ(mechgen("").exit_code, 2);
  const Result unknown = mechgen("frobnicate");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("unknown command 'frobnicate'"), std::string::npos);
  EXPECT_EQ(mechgen("eval " + model + " no_such_kernel").exit_code, 2);
}

// `mechgen <command> --help` (or -h, or `mechgen help <command>`) is that command's usage, not
// the general text; the general text lists every command; an unknown command's help is an error.
TEST(Cli, EveryCommandHasItsOwnHelp) {
  const Result general = mechgen("--help");
  ASSERT_EQ(general.exit_code, 0);
  // each command with options its help must name (and their defaults)
  const std::vector<std::pair<std::string, std::vector<std::string>>> commands = {
      {"generate", {"-o, --output DIR", "default: generated", "--bake", "--c-prefix P", "--namespace NS"}},
      {"check", {"--samples N", "default: 200", "--seed S", "--kernels DIR"}},
      {"eval", {"KERNEL", "FILE", "-o OUT", "--keep-inputs", "--set NAME=VALUE", "--symbolic"}},
      {"sample", {"--kernel KERNEL", "--count N", "default: 10", "--seed S", "--symbolic"}},
      {"gcode", {"--rate HZ", "default: 1000", "--junction-deviation D", "default: 0.013", "--pulley-radius"}},
      {"simulate", {"--duration T", "default: 1e-3", "--integrator", "--track", "--every N"}}};
  for (const auto& [command, mentions] : commands) {
    EXPECT_NE(general.out.find("\n  " + command + " "), std::string::npos) << command << " missing from --help";
    const Result sub = mechgen(command + " --help");
    EXPECT_EQ(sub.exit_code, 0) << command << sub.err;
    EXPECT_EQ(sub.out.rfind("usage: mechgen " + command + " ", 0), 0u) << command << ":\n" << sub.out;
    EXPECT_NE(sub.out.find("exit status: 0 ok"), std::string::npos) << command;
    EXPECT_NE(sub.out, general.out) << command;
    for (const std::string& mention : mentions) EXPECT_NE(sub.out.find(mention), std::string::npos) << command << ": " << mention;
    EXPECT_EQ(mechgen(command + " -h").out, sub.out) << command;
    EXPECT_EQ(mechgen("help " + command).out, sub.out) << command;
  }
  EXPECT_EQ(mechgen("eval " + model + " inverse_kinematics --help").out, mechgen("eval --help").out)
      << "--help after arguments";
  for (const std::string asks : {"no-such-command --help", "help no-such-command", "no-such-command -h"}) {
    const Result r = mechgen(asks);
    EXPECT_EQ(r.exit_code, 2) << asks;
    EXPECT_EQ(r.out, "") << asks;
    EXPECT_NE(r.err.find("mechgen: error: unknown command 'no-such-command'"), std::string::npos) << asks << r.err;
  }
}

TEST(Cli, NumericOptionsMustBeWholeNumbersInRange) {
  const Result letters = mechgen("check " + model + " --samples abc");
  EXPECT_EQ(letters.exit_code, 2);
  EXPECT_NE(letters.err.find("--samples: not a number: 'abc'"), std::string::npos) << letters.err;
  const Result fraction = mechgen("sample " + model + " --count 2.5");
  EXPECT_EQ(fraction.exit_code, 2);
  EXPECT_NE(fraction.err.find("--count: not a whole number: '2.5'"), std::string::npos) << fraction.err;
  const Result zero = mechgen("sample " + model + " --count 0");
  EXPECT_EQ(zero.exit_code, 2);
  EXPECT_NE(zero.err.find("--count must be from 1 to"), std::string::npos) << zero.err;
  const Result huge = mechgen("sample " + model + " --seed 99999999999999999999999");
  EXPECT_EQ(huge.exit_code, 2);
  EXPECT_NE(huge.err.find("--seed: not a whole number"), std::string::npos) << huge.err;
  const Result missing = mechgen("check " + model + " --samples");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("--samples needs a value"), std::string::npos) << missing.err;
}

// Every numeric option of every command: letters, trailing garbage and blanks are "not a number"
// (a usage error), never a range message such as "must be at least 1".
TEST(Cli, NonNumericOptionValuesAreNotANumberInEveryCommand) {
  const std::string job = "G1 X1\n";
  const std::vector<std::pair<std::string, std::vector<std::string>>> options = {
      {"check " + model, {"--samples", "--seed"}},
      {"sample " + model, {"--count", "--seed"}},
      {"simulate " + model, {"--duration", "--dt", "--every", "--kp", "--kd"}},
      {"simulate " + model + " --track", {"--move-time"}},
      {"gcode " + model + " -", {"--rate", "--acceleration", "--feed", "--max-velocity", "--junction-deviation",
                                 "--square-corner-velocity", "--pulley-radius", "--lead"}}};
  for (const auto& [command, names] : options)
    for (const std::string& option : names)
      // every option with trailing garbage; letters, blanks and empty on the first of each command
      // (one run each: a few dozen runs, as each costs a start of mechgen)
      for (const std::string& value : option == names.front() ? std::vector<std::string>{"abc", "10x", "' 5'", "''"}
                                                            : std::vector<std::string>{"10x"}) {
        const Result r = mechgen(command + " " + option + " " + value, job);
        const std::string shown = value.front() == '\'' ? value : "'" + value + "'";
        EXPECT_EQ(r.exit_code, 2) << command << " " << option << " " << value << ": " << r.err;
        EXPECT_NE(r.err.find(option + ": not a number: " + shown), std::string::npos)
            << command << " " << option << " " << value << ": " << r.err;
        EXPECT_EQ(r.err.find("must be"), std::string::npos) << r.err;
      }
  const Result offset = mechgen("gcode " + model + " - --offset 1,abc,3", job);
  EXPECT_EQ(offset.exit_code, 2);
  EXPECT_NE(offset.err.find("--offset: not a number: 'abc'"), std::string::npos) << offset.err;
  EXPECT_EQ(mechgen("gcode " + model + " - --offset 1,2,3,4", job).exit_code, 2);
  const Result set = mechgen("eval " + model + " inverse_kinematics --set l=0.2x", "x,y,z\n0,0,0.05\n");
  EXPECT_EQ(set.exit_code, 2);
  EXPECT_NE(set.err.find("--set l: not a number: '0.2x'"), std::string::npos) << set.err;
}

size_t occurrences(const std::string& text, const std::string& word) {
  size_t n = 0;
  for (size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) ++n;
  return n;
}

// Each failure is one message with one "error:" (a missing model file printed two).
TEST(Cli, EveryErrorSaysErrorOnce) {
  const std::vector<std::pair<std::string, int>> failures = {
      {"generate /nonexistent.yaml", 3},
      {"check /nonexistent.yaml", 3},
      {"eval /nonexistent.yaml inverse_kinematics", 3},
      {"sample /nonexistent.yaml", 3},
      {"simulate /nonexistent.yaml", 3},
      {"gcode /nonexistent.yaml -", 3},
      {"generate tests/models/broken/unknown_symbol.yaml -o /nonexistent/x", 3},
      {"eval " + model + " inverse_kinematics /nonexistent.csv", 4},
      {"eval " + model + " inverse_kinematics --frobnicate", 2},
      {"sample " + model + " --count abc", 2},
      {"generate", 2},
      {"frobnicate", 2}};
  for (const auto& [args, code] : failures) {
    const Result r = mechgen(args, "G1 X1\n");
    EXPECT_EQ(r.exit_code, code) << args << ": " << r.err;
    EXPECT_EQ(occurrences(r.err, "error:"), 1u) << args << ": " << r.err;
  }
  const Result missing = mechgen("generate /nonexistent.yaml");
  EXPECT_EQ(missing.err, "mechgen: error: cannot read the model file /nonexistent.yaml: No such file or directory\n");
}

// `eval MODEL KERNEL FILE` reads FILE (- or none: stdin); `-o OUT` writes OUT whole (a temporary
// file renamed into place), or nothing when the run fails; `-o -` is stdout.
TEST(Cli, EvalReadsAFileAndWritesOutputWithMinusO) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("mechgen_cli_eval_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string input = "x,y,z\n0,0,0.05\n0.01,-0.02,0.04\n", in = (dir / "poses.csv").string();
  std::ofstream(in) << input;
  const Result piped = mechgen("eval " + model + " inverse_kinematics", input);
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  ASSERT_EQ(csv(piped.out).size(), 3u);
  for (const std::string& args : std::vector<std::string>{" " + in, " " + in + " -o -", " - -o -", " -o - " + in}) {
    const Result r = mechgen("eval " + model + " inverse_kinematics" + args, args.find(in) == std::string::npos ? input : "");
    EXPECT_EQ(r.exit_code, 0) << args << r.err;
    EXPECT_EQ(r.out, piped.out) << args;
    EXPECT_EQ(r.err.find("needs MODEL and KERNEL"), std::string::npos) << r.err;
  }
  const std::string out = (dir / "joints.csv").string();
  const Result to_file = mechgen("eval " + model + " inverse_kinematics " + in + " -o " + out);
  ASSERT_EQ(to_file.exit_code, 0) << to_file.err;
  EXPECT_EQ(to_file.out, "");
  std::ifstream written(out);
  std::stringstream text;
  text << written.rdbuf();
  EXPECT_EQ(text.str(), piped.out);
  // a row that is not a number: a usage error, and the previous OUT stays as it was
  std::ofstream(dir / "bad.csv") << "x,y,z\n0,0,0.05\n0,zero,0.05\n";
  const Result bad = mechgen("eval " + model + " inverse_kinematics " + (dir / "bad.csv").string() + " -o " + out);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("line 3, column 'y': not a number: 'zero'"), std::string::npos) << bad.err;
  std::ifstream kept(out);
  std::stringstream kept_text;
  kept_text << kept.rdbuf();
  EXPECT_EQ(kept_text.str(), piped.out);
  size_t entries = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) entries += entry.is_regular_file();
  EXPECT_EQ(entries, 3u) << "no temporary file is left behind";
  const Result two = mechgen("eval " + model + " inverse_kinematics " + in + " " + in);
  EXPECT_EQ(two.exit_code, 2);
  EXPECT_NE(two.err.find("one too many"), std::string::npos) << two.err;
  std::filesystem::remove_all(dir);
}

// `sample --every-kernel DIR` writes DIR/<kernel>.csv for every kernel of the model, each byte for
// byte what `sample --kernel <kernel>` writes with the same seed (one derivation instead of one
// per kernel); --kernel and --every-kernel together are a usage error.
TEST(Cli, SampleEveryKernelWritesWhatKernelByKernelWrites) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("mechgen_every_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const Result every = mechgen("sample " + model + " --every-kernel " + dir.string() + " --count 5 --seed 4");
  ASSERT_EQ(every.exit_code, 0) << every.err;
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    ++files;
    const std::string kernel = entry.path().stem().string();
    const Result one = mechgen("sample " + model + " --kernel " + kernel + " --count 5 --seed 4");
    ASSERT_EQ(one.exit_code, 0) << kernel << ": " << one.err;
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(text.str(), one.out) << kernel;
    EXPECT_EQ(std::count(one.out.begin(), one.out.end(), '\n'), 6) << kernel;  // header and 5 rows
  }
  EXPECT_GE(files, 15);  // the delta has a kernel per map, force and energy, and their sensitivities
  for (const char* kernel : {"inverse_kinematics", "forward_dynamics", "rod_tension"})
    EXPECT_TRUE(std::filesystem::exists(dir / (std::string(kernel) + ".csv"))) << kernel;
  const Result both = mechgen("sample " + model + " --kernel closure --every-kernel " + dir.string());
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_NE(both.err.find("--kernel and --every-kernel exclude each other"), std::string::npos) << both.err;
  std::filesystem::remove_all(dir);
}

// The progress bar goes to stderr only when it is a terminal (here it is a file: nothing), or
// when the test hook MECHGEN_PROGRESS=always forces it; stdout is the same either way.
TEST(Cli, ProgressGoesToStderrOnlyWhenAsked) {
  const std::string command = "sample " + model + " --count 300";
  const Result quiet = mechgen(command);
  ASSERT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
  const Result shown = mechgen(command, "", "MECHGEN_PROGRESS=always");
  ASSERT_EQ(shown.exit_code, 0) << shown.err;
  EXPECT_EQ(shown.out, quiet.out);
  EXPECT_NE(shown.err.find("\rmechgen sample [##############################] 100%"), std::string::npos) << shown.err;
  EXPECT_NE(shown.err.find("\rmechgen sample [#.............................]   3%"), std::string::npos) << shown.err;
  const Result rows = mechgen("sample " + model + " --kernel inverse_velocity --count 300");
  ASSERT_EQ(rows.exit_code, 0) << rows.err;
  const Result eval = mechgen("eval " + model + " inverse_velocity", rows.out, "MECHGEN_PROGRESS=always");
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  EXPECT_NE(eval.err.find("\rmechgen eval [##############################] 100%"), std::string::npos) << eval.err;
  {  // from a pipe the size is unknown: the bar counts rows
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("mechgen_cli_pipe_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "rows.csv") << rows.out;
    const std::string command = "cd " + std::string(MECHGEN_SOURCE_DIR) + " && cat " + (dir / "rows.csv").string() +
                                " | MECHGEN_PROGRESS=always " + MECHGEN_EXECUTABLE + " eval " + model +
                                " inverse_velocity > /dev/null 2> " + (dir / "err").string();
    ASSERT_EQ(std::system(command.c_str()), 0);
    std::ifstream err(dir / "err");
    std::stringstream text;
    text << err.rdbuf();
    EXPECT_NE(text.str().find("\rmechgen eval: 300 rows"), std::string::npos) << text.str().substr(0, 300);
    std::filesystem::remove_all(dir);
  }
  for (const std::string& command : {"simulate " + model + " --duration 0.1", "gcode " + model + " - -o /dev/null"}) {
    const std::string name = command.substr(0, command.find(' '));
    const Result plain = mechgen(command, "G1 X1 F600\n");
    const Result forced = mechgen(command, "G1 X1 F600\n", "MECHGEN_PROGRESS=always");
    ASSERT_EQ(plain.exit_code, 0) << plain.err;
    ASSERT_EQ(forced.exit_code, 0) << forced.err;
    EXPECT_EQ(forced.out, plain.out) << name;
    EXPECT_EQ(plain.err.find("mechgen " + name + " ["), std::string::npos) << plain.err;
    EXPECT_NE(forced.err.find("\rmechgen " + name + " [##############################] 100%"), std::string::npos)
        << name << ": " << forced.err.substr(0, 300);
  }
}

// A row whose inputs (or a parameter) are not finite gets non_finite and the run goes on, on the
// compiled and on the symbolic path alike (the symbolic path used to abort with exit 3).
TEST(Cli, NonFiniteRowsGetTheirStatusOnBothPaths) {
  const std::string rows = "x,y,z\n0,0,0.03\nnan,0,0.03\ninf,0,0.03\n0.5,0,0.03\n0,0,0.03\n";
  for (const std::string path : {"", " --symbolic"}) {
    const Result r = mechgen("eval " + model + " inverse_kinematics" + path, rows);
    EXPECT_EQ(r.exit_code, 1) << path << r.err;
    const auto table = csv(r.out);
    ASSERT_EQ(table.size(), 6u) << path << r.out << r.err;
    EXPECT_EQ(table[1].back(), "ok") << path;
    EXPECT_EQ(table[2].back(), "non_finite") << path;
    EXPECT_EQ(table[3].back(), "non_finite") << path;
    EXPECT_EQ(table[4].back(), "outside_workspace") << path;
    EXPECT_EQ(table[5].back(), "ok") << path;
    const Result nan_rod = mechgen("eval " + model + " inverse_kinematics --set l=nan" + path, rows);
    EXPECT_EQ(nan_rod.exit_code, 1) << path << nan_rod.err;
    const auto all = csv(nan_rod.out);
    ASSERT_EQ(all.size(), 6u) << path << nan_rod.out << nan_rod.err;
    for (size_t i = 1; i < all.size(); ++i) EXPECT_EQ(all[i].back(), "non_finite") << path << " row " << i;
  }
}

// A model that loads but never assembles near its home pose is not "checked": check says why
// and fails (it used to report "0 random consistent states" and exit 0).
TEST(Cli, CheckFailsWhenNoStateAssembles) {
  for (const char* file : {"tests/models/hostile/zero_length_rod.yaml", "tests/models/hostile/home_1e300.yaml"}) {
    const Result r = mechgen(std::string("check ") + file + " --samples 5");
    EXPECT_EQ(r.exit_code, 1) << file << r.out << r.err;
    EXPECT_NE(r.out.find("0 random consistent states"), std::string::npos) << file << r.out;
    EXPECT_NE(r.out.find("assemble"), std::string::npos) << file << r.out;
    EXPECT_NE(r.out.find("check: FAILED"), std::string::npos) << file << r.out;
  }
}

TEST(Cli, EvalInverseKinematicsForAnotherGeometryMatchesTheReference) {
  // A geometry other than the default, checked against the hand-written eq. 6.
  reference::prismatic_delta::Params p;
  p.s_B = 0.3;
  p.s_P = 0.06;
  p.l = 0.25;
  const std::vector<Eigen::Vector3d> points = {{0, 0, 0.05}, {0.05, -0.03, 0.02}, {-0.07, 0.04, 0.1}};
  std::string input = "x,y,z,ignored\n";
  for (const auto& x : points) input += std::to_string(x[0]) + "," + std::to_string(x[1]) + "," + std::to_string(x[2]) + ",9\n";
  for (const std::string extra : {"", " --symbolic"}) {
    const Result r = mechgen("eval " + model + " inverse_kinematics --set s_B=0.3 --set s_P=0.06 --set l=0.25" + extra, input);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto rows = csv(r.out);
    ASSERT_EQ(rows.size(), points.size() + 1);
    EXPECT_EQ(rows[0], (std::vector<std::string>{"q1", "q2", "q3", "status"}));
    for (size_t i = 0; i < points.size(); ++i) {
      Eigen::Vector3d x(std::stod(std::to_string(points[i][0])), std::stod(std::to_string(points[i][1])),
                        std::stod(std::to_string(points[i][2])));
      Eigen::Vector3d q;
      ASSERT_TRUE(reference::prismatic_delta::inverse_kinematics(p, x, q));
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(std::stod(rows[i + 1][k]), q[k], 1e-15) << extra;
      EXPECT_EQ(rows[i + 1][3], "ok");
    }
  }
}

TEST(Cli, EvalForwardKinematicsReturnsToThePointWithin1e12Metres) {
  const std::string set = " --set s_B=0.3 --set s_P=0.06 --set l=0.25";
  const Result ik = mechgen("eval " + model + " inverse_kinematics" + set, "x,y,z\n0.031,-0.047,0.062\n");
  ASSERT_EQ(ik.exit_code, 0) << ik.err;
  const auto q = csv(ik.out)[1];
  const Result fk = mechgen("eval " + model + " forward_kinematics" + set,
                         "q1,q2,q3\n" + q[0] + "," + q[1] + "," + q[2] + "\n");
  ASSERT_EQ(fk.exit_code, 0) << fk.err;
  const auto x = csv(fk.out)[1];
  EXPECT_NEAR(std::stod(x[0]), 0.031, 1e-12);
  EXPECT_NEAR(std::stod(x[1]), -0.047, 1e-12);
  EXPECT_NEAR(std::stod(x[2]), 0.062, 1e-12);
}

TEST(Cli, EvalInverseDynamicsForAnotherGeometryAndMassesMatchesVirtualPower) {
  // States made by the reference (eqs. 6–8), forces by its virtual-power method: nothing from
  // the generator but the kernel under test.
  namespace ref = reference::prismatic_delta;
  ref::Params p;
  p.s_B = 0.3, p.s_P = 0.06, p.l = 0.25, p.m_cart = 0.4, p.m_link = 0.035, p.m_plat = 0.8, p.g = 9.80665;
  const std::string set = " --set s_B=0.3 --set s_P=0.06 --set l=0.25 --set m_cart=0.4 --set m_link=0.035"
                          " --set m_plat=0.8 --set g=9.80665";
  std::vector<ref::State> states;
  const std::vector<std::array<double, 9>> motions = {
      {0.02, -0.01, 0.05, 0.3, -0.2, 0.1, 4, -3, 8}, {-0.06, 0.04, 0.09, -0.5, 0.4, -0.3, -9, 6, -2},
      {0.0, 0.07, 0.02, 0.1, 0.1, 0.6, 2, 2, 12}};
  std::string input = "q1,q2,q3,x,y,z,q1_d,q2_d,q3_d,x_d,y_d,z_d,q1_dd,q2_dd,q3_dd,x_dd,y_dd,z_dd\n";
  char buffer[64];
  for (const auto& m : motions) {
    ref::State s;
    ASSERT_TRUE(ref::state_from_task(p, {m[0], m[1], m[2]}, {m[3], m[4], m[5]}, {m[6], m[7], m[8]}, s));
    states.push_back(s);
    for (const Eigen::Vector3d* v : {&s.q, &s.x, &s.qd, &s.xd, &s.qdd, &s.xdd})
      for (int i = 0; i < 3; ++i) {
        std::snprintf(buffer, sizeof buffer, "%.17g", (*v)[i]);
        input += std::string(buffer) + (v == &s.xdd && i == 2 ? "\n" : ",");
      }
  }
  const Result r = mechgen("eval " + model + " inverse_dynamics" + set, input);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = csv(r.out);
  ASSERT_EQ(rows.size(), states.size() + 1);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"Q1", "Q2", "Q3", "lambda1", "lambda2", "lambda3", "status"}));
  for (size_t k = 0; k < states.size(); ++k) {
    const ref::Forces f = ref::inverse_dynamics_virtual_power(p, states[k], ref::RodModel::lumped);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(std::stod(rows[k + 1][i]), f.Q[i], 1e-9 * f.Q.cwiseAbs().maxCoeff());
      EXPECT_NEAR(std::stod(rows[k + 1][3 + i]), f.lambda[i], 1e-9 * f.lambda.cwiseAbs().maxCoeff());
    }
  }
}

TEST(Cli, EvalCapamanJointInverseDynamicsMatchesNewtonEuler) {
  // asymmetric joint states (tilted platform, non-zero rates) against the Newton–Euler reference
  const std::vector<std::array<double, 9>> states = {
      {70, 100, 120, 1, -2, 0.5, 10, -5, 20}, {55, 95, 125, -2.5, 1.5, 3, -20, 25, 5}, {110, 65, 85, 0.3, 2, -1, 4, -8, -12}};
  const double degree = M_PI / 180;
  std::string input = "alpha1,alpha2,alpha3,alpha1_d,alpha2_d,alpha3_d,alpha1_dd,alpha2_dd,alpha3_dd\n";
  char buffer[64];
  for (const auto& s : states)
    for (int i = 0; i < 9; ++i) {
      std::snprintf(buffer, sizeof buffer, "%.17g", i < 3 ? s[i] * degree : s[i]);
      input += std::string(buffer) + (i == 8 ? "\n" : ",");
    }
  const Result r = mechgen("eval models/capaman.yaml inverse_dynamics_joint", input);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = csv(r.out);
  ASSERT_EQ(rows.size(), states.size() + 1);
  EXPECT_EQ(rows[0][3], "Q1_platform");
  for (size_t k = 0; k < states.size(); ++k) {
    const auto& s = states[k];
    reference::capaman::Torques want;
    ASSERT_TRUE(reference::capaman::inverse_dynamics_joint(
        reference::capaman::Params{}, {s[0] * degree, s[1] * degree, s[2] * degree}, {s[3], s[4], s[5]},
        {s[6], s[7], s[8]}, want));
    const double scale = want.Q.cwiseAbs().maxCoeff();
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(std::stod(rows[k + 1][i]), want.Q[i], 1e-9 * scale);
      EXPECT_NEAR(std::stod(rows[k + 1][3 + i]), want.Q_platform[i], 1e-9 * scale);
      EXPECT_NEAR(std::stod(rows[k + 1][6 + i]), want.Q_legs[i], 1e-9 * scale);
    }
  }
}

TEST(Cli, SampledForcesDriveTheForwardDynamicsToTheSampledAccelerations) {
  // `sample --kernel forward_dynamics_joint` gives each state's actuator forces (the inverse
  // dynamics' Q): `eval` of the compiled kernel must return that state's own accelerations, which
  // `sample` without a kernel lists for the same seed.
  for (const std::string model_file : {"models/prismatic_delta.yaml", "models/capaman.yaml", "models/rotary_delta.yaml"}) {
    const Result inputs = mechgen("sample " + model_file + " --kernel forward_dynamics_joint --count 5 --seed 3");
    const Result states = mechgen("sample " + model_file + " --count 5 --seed 3");
    ASSERT_EQ(inputs.exit_code, 0) << inputs.err;
    ASSERT_EQ(states.exit_code, 0) << states.err;
    const Result r = mechgen("eval " + model_file + " forward_dynamics_joint", inputs.out);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto got = csv(r.out), want = csv(states.out);
    ASSERT_EQ(got.size(), 6u);
    ASSERT_EQ(want.size(), 6u);
    const auto& header = want[0];
    for (size_t column = 0; column < got[0].size() && got[0][column].size() > 3 &&
                            got[0][column].compare(got[0][column].size() - 3, 3, "_dd") == 0;
         ++column) {
      const size_t at = static_cast<size_t>(std::find(header.begin(), header.end(), got[0][column]) - header.begin());
      ASSERT_LT(at, header.size()) << got[0][column];
      for (size_t k = 1; k < got.size(); ++k)
        EXPECT_NEAR(std::stod(got[k][column]), std::stod(want[k][at]), 1e-9 * (1 + std::fabs(std::stod(want[k][at]))))
            << model_file << " " << got[0][column] << " row " << k;
    }
    EXPECT_EQ(got[0][0].substr(got[0][0].size() - 3), "_dd") << "the accelerations come first";
  }
}

// `sample` solves its states with the compiled kernels: every state must be the independent
// reference's (eqs. 3-5 from the drawn cart motion, forces by virtual power), for another
// geometry and masses given with --set; and the symbolic path (--symbolic) must draw the same states.
TEST(Cli, SampledStatesAreTheReferencesConsistentStates) {
  namespace ref = reference::prismatic_delta;
  ref::Params p;
  p.s_B = 0.3, p.s_P = 0.06, p.l = 0.25, p.m_cart = 0.4, p.m_link = 0.035, p.m_plat = 0.8, p.g = 9.80665;
  const std::string set = " --set s_B=0.3 --set s_P=0.06 --set l=0.25 --set m_cart=0.4 --set m_link=0.035"
                          " --set m_plat=0.8 --set g=9.80665 --count 200 --seed 11";
  const Result states = mechgen("sample " + model + set);
  const Result inputs = mechgen("sample " + model + " --kernel forward_dynamics_joint" + set);
  const Result symbolic = mechgen("sample " + model + " --symbolic" + set);
  ASSERT_EQ(states.exit_code, 0) << states.err;
  ASSERT_EQ(inputs.exit_code, 0) << inputs.err;
  ASSERT_EQ(symbolic.exit_code, 0) << symbolic.err;
  EXPECT_EQ(states.err, "") << "the compiled kernels are found";
  const auto full = csv(states.out), forces = csv(inputs.out), slow = csv(symbolic.out);
  ASSERT_EQ(full.size(), 201u);
  ASSERT_EQ(forces.size(), 201u);
  ASSERT_EQ(slow.size(), 201u);
  EXPECT_EQ(full[0], (std::vector<std::string>{"q1", "q2", "q3", "x", "y", "z", "q1_d", "q2_d", "q3_d", "x_d", "y_d",
                                               "z_d", "q1_dd", "q2_dd", "q3_dd", "x_dd", "y_dd", "z_dd"}));
  EXPECT_EQ(forces[0], (std::vector<std::string>{"q1", "q2", "q3", "q1_d", "q2_d", "q3_d", "Q1", "Q2", "Q3"}));
  EXPECT_EQ(slow[0], full[0]);
  auto vec = [](const std::vector<std::string>& row, size_t first) {
    return Eigen::Vector3d(std::stod(row[first]), std::stod(row[first + 1]), std::stod(row[first + 2]));
  };
  for (size_t k = 1; k < full.size(); ++k) {
    ASSERT_EQ(full[k].size(), 18u) << k;
    ref::State s;
    ASSERT_TRUE(ref::state_from_joints(p, vec(full[k], 0), vec(full[k], 6), vec(full[k], 12), s)) << k;
    EXPECT_LT((vec(full[k], 3) - s.x).norm(), 1e-12) << "row " << k;
    EXPECT_LT((vec(full[k], 9) - s.xd).norm(), 1e-10 * (1 + s.xd.norm())) << "row " << k;
    EXPECT_LT((vec(full[k], 15) - s.xdd).norm(), 1e-9 * (1 + s.xdd.norm())) << "row " << k;
    // the kernel inputs of the same draw: the same cart motion, and the forces that produce it
    EXPECT_EQ(std::vector<std::string>(forces[k].begin(), forces[k].begin() + 3),
              std::vector<std::string>(full[k].begin(), full[k].begin() + 3));
    const ref::Forces f = ref::inverse_dynamics_virtual_power(p, s, ref::RodModel::lumped);
    EXPECT_LT((vec(forces[k], 6) - f.Q).norm(), 1e-9 * f.Q.norm()) << "row " << k;
    for (size_t c = 0; c < 18; ++c)
      EXPECT_NEAR(std::stod(slow[k][c]), std::stod(full[k][c]), 1e-12 * (1 + std::fabs(std::stod(full[k][c]))))
          << "row " << k << " " << full[0][c];
  }
}

TEST(Cli, EvalReportsStatusesAndMissingColumns) {
  const Result r = mechgen("eval " + model + " inverse_kinematics", "x,y,z\n0,0,0.05\n0.5,0,0.05\n");
  EXPECT_EQ(r.exit_code, 1) << "a row that failed";
  const auto rows = csv(r.out);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1][3], "ok");
  EXPECT_EQ(rows[2], (std::vector<std::string>{"", "", "", "outside_workspace"}));
  EXPECT_EQ(r.out.find("nan"), std::string::npos);
  const Result missing = mechgen("eval " + model + " inverse_kinematics", "x,y\n0,0\n");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("no column 'z'"), std::string::npos) << missing.err;
  const Result bad_set = mechgen("eval " + model + " inverse_kinematics --set nope=1", "x,y,z\n0,0,0\n");
  EXPECT_EQ(bad_set.exit_code, 2);
  EXPECT_NE(bad_set.err.find("no parameter 'nope'"), std::string::npos);
}

TEST(Cli, AModelFileThatIsNotBuiltInRunsThroughGinac) {
  // A copy with another geometry: its hash differs from the compiled one, so eval must
  // evaluate the symbolic kernels, and agree with the compiled kernels run with --set.
  const std::filesystem::path copy = std::filesystem::temp_directory_path() / "mechgen_delta_copy.yaml";
  std::ifstream in(std::string(MECHGEN_SOURCE_DIR) + "/" + model);
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string from = "{name: l,      value: 0.218";
  ASSERT_NE(yaml.find(from), std::string::npos);
  yaml.replace(yaml.find(from), from.size(), "{name: l,      value: 0.25");
  std::ofstream(copy) << yaml;
  const std::string input = "x,y,z,x_d,y_d,z_d\n0.01,0.02,0.05,0.1,-0.2,0.3\n";
  const Result symbolic = mechgen("eval " + copy.string() + " inverse_velocity", input);
  const Result compiled = mechgen("eval " + model + " inverse_velocity --set l=0.25", input);
  ASSERT_EQ(symbolic.exit_code, 0) << symbolic.err;
  ASSERT_EQ(compiled.exit_code, 0) << compiled.err;
  const auto a = csv(symbolic.out)[1], b = csv(compiled.out)[1];
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(std::stod(a[k]), std::stod(b[k]), 1e-12 * std::fabs(std::stod(b[k])));
}

TEST(Cli, BrokenModelsFailWithTheirLocationAndWriteNothing) {
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "mechgen_cli_generate";
  std::filesystem::remove_all(out);
  const Result r = mechgen("generate tests/models/broken/unknown_symbol.yaml -o " + out.string());
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("tests/models/broken/unknown_symbol.yaml:12:11: error: unknown symbol 'w'"), std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  // A good model and a broken one together: nothing is written either.
  const Result both = mechgen("generate " + model + " tests/models/broken/duplicate_name.yaml -o " + out.string());
  EXPECT_EQ(both.exit_code, 3);
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(Cli, CheckPassesOnTheBuiltInModel) {
  const Result r = mechgen("check " + model + " --samples 20");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("inverse_kinematics"), std::string::npos);
  EXPECT_NE(r.out.find("compiled kernels: " + std::string(MECHGEN_KERNEL_DIR) +
                       "/libmechgen_prismatic_delta.so, same model file: checked too"),
            std::string::npos)
      << r.out;
}

// The compiled kernels come from the model's shared library, found at run time: mechgen links
// no generated code.
const std::string ik_input = "x,y,z\n0.031,-0.047,0.062\n0,0,0.05\n";
const std::string no_default = "MECHGEN_NO_DEFAULT_KERNELS=1 ";

TEST(Cli, EvalRunsTheSharedLibraryFoundOnTheSearchPath) {
  const Result by_default = mechgen("eval " + model + " inverse_kinematics", ik_input, "MECHGEN_KERNEL_PATH=");
  ASSERT_EQ(by_default.exit_code, 0) << by_default.err;
  EXPECT_EQ(by_default.err, "") << "the build's kernel folder is the default";
  const Result by_option = mechgen("eval " + model + " inverse_kinematics --kernels " + MECHGEN_KERNEL_DIR, ik_input,
                                   no_default + "MECHGEN_KERNEL_PATH=/nonexistent");
  ASSERT_EQ(by_option.exit_code, 0) << by_option.err;
  EXPECT_EQ(by_option.err, "");
  EXPECT_EQ(by_option.out, by_default.out);
  const Result by_path = mechgen("eval " + model + " inverse_kinematics", ik_input,
                                 no_default + "MECHGEN_KERNEL_PATH=/nonexistent:" + MECHGEN_KERNEL_DIR);
  ASSERT_EQ(by_path.exit_code, 0) << by_path.err;
  EXPECT_EQ(by_path.err, "");
  EXPECT_EQ(by_path.out, by_default.out);
  // --kernels comes first: an impostor there is used (and refused) before the real library
  const Result first = mechgen("eval " + model + " inverse_kinematics --kernels " + MECHGEN_FAKE_KERNELS + "/stale",
                               ik_input, "MECHGEN_KERNEL_PATH=" + std::string(MECHGEN_KERNEL_DIR));
  EXPECT_NE(first.err.find(std::string(MECHGEN_FAKE_KERNELS) + "/stale/libmechgen_prismatic_delta.so was built from "
                           "another version of the file"),
            std::string::npos)
      << first.err;
}

TEST(Cli, WithoutALibraryEvalAndCheckFallBackToGinacAndSaySo) {
  const std::filesystem::path empty = std::filesystem::temp_directory_path() / "mechgen_cli_no_kernels";
  std::filesystem::remove_all(empty);
  std::filesystem::create_directories(empty);
  const std::string env = no_default + "MECHGEN_KERNEL_PATH=" + empty.string();
  const Result r = mechgen("eval " + model + " inverse_kinematics", ik_input, env);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("no compiled kernels found for prismatic_delta (no libmechgen_prismatic_delta.so in " +
                       empty.string() + "); evaluating with GiNaC numerics"),
            std::string::npos)
      << r.err;
  const Result compiled = mechgen("eval " + model + " inverse_kinematics", ik_input, "MECHGEN_KERNEL_PATH=");
  ASSERT_EQ(compiled.exit_code, 0) << compiled.err;
  const auto a = csv(r.out), b = csv(compiled.out);
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), 3u);
  for (size_t row = 1; row < a.size(); ++row)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(std::stod(a[row][k]), std::stod(b[row][k]), 1e-15);
  const Result check = mechgen("check " + model + " --samples 5", "", env);
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  EXPECT_NE(check.out.find("compiled kernels: none: no compiled kernels found for prismatic_delta"), std::string::npos)
      << check.out;
}

TEST(Cli, ABadLibraryIsAnErrorNamingTheFileNotACrash) {
  const std::string fake = MECHGEN_FAKE_KERNELS;
  const std::string env = no_default + "MECHGEN_KERNEL_PATH=";
  // not a shared library at all
  const std::filesystem::path junk = std::filesystem::temp_directory_path() / "mechgen_cli_junk_kernels";
  std::filesystem::create_directories(junk);
  std::ofstream(junk / "libmechgen_prismatic_delta.so") << "not an ELF file\n";
  const Result not_elf = mechgen("eval " + model + " inverse_kinematics --kernels " + junk.string(), ik_input, env);
  EXPECT_EQ(not_elf.exit_code, 3);
  EXPECT_NE(not_elf.err.find((junk / "libmechgen_prismatic_delta.so").string() + ": cannot load the compiled kernels"),
            std::string::npos)
      << not_elf.err;
  const Result malformed = mechgen("eval " + model + " inverse_kinematics --kernels " + fake + "/malformed", ik_input, env);
  EXPECT_EQ(malformed.exit_code, 3);
  EXPECT_NE(malformed.err.find(fake + "/malformed/libmechgen_prismatic_delta.so: the table mechgen_prismatic_delta_model "
                               "is malformed: the kernels are a null pointer"),
            std::string::npos)
      << malformed.err;
  const Result no_table = mechgen("check " + model + " --samples 2 --kernels " + fake + "/no_table", "", env);
  EXPECT_EQ(no_table.exit_code, 3);
  EXPECT_NE(no_table.err.find(fake + "/no_table/libmechgen_prismatic_delta.so: no table mechgen_prismatic_delta_model"),
            std::string::npos)
      << no_table.err;
  // a well-formed table of another version of the file: not used, and said so
  const Result stale = mechgen("check " + model + " --samples 2 --kernels " + fake + "/stale", "", env);
  EXPECT_EQ(stale.exit_code, 0) << stale.out << stale.err;
  EXPECT_NE(stale.out.find("compiled kernels: " + fake + "/stale/libmechgen_prismatic_delta.so was built from another "
                           "version of the file: not checked"),
            std::string::npos)
      << stale.out;
}

}  // namespace

namespace {

TEST(Cli, GenerateOptionsAreCheckedAndBakingWorksForEveryModel) {
  const std::string out = (std::filesystem::temp_directory_path() / "mechgen_cli_bake").string();
  std::filesystem::remove_all(out);
  EXPECT_EQ(mechgen("generate models/prismatic_delta.yaml --c-prefix fw_ -o " + out).exit_code, 2);
  EXPECT_EQ(mechgen("generate models/prismatic_delta.yaml --namespace 1bad::ns -o " + out).exit_code, 2);
  for (const char* prefix : {"_fw", "fw__x", "fw-x", "9fw"})
    EXPECT_EQ(mechgen(std::string("generate models/prismatic_delta.yaml --c-prefix ") + prefix + " -o " + out).exit_code, 2)
        << prefix;
  for (const char* name : {"acme::", "::acme", "acme__kin", "acme:kin", "acme::1kin", "acme::::kin"})
    EXPECT_EQ(mechgen(std::string("generate models/prismatic_delta.yaml --namespace ") + name + " -o " + out).exit_code, 2)
        << name;
  EXPECT_FALSE(std::filesystem::exists(out));
  const Result baked = mechgen("generate models/prismatic_delta.yaml models/capaman.yaml --bake --c-prefix acme "
                               "--namespace acme::kin -o " + out);
  ASSERT_EQ(baked.exit_code, 0) << baked.err;
  std::ifstream header(out + "/capaman/acme_capaman.h");
  std::stringstream text;
  text << header.rdbuf();
  EXPECT_NE(text.str().find("int acme_capaman_inverse_dynamics_joint_d("), std::string::npos);
}

}  // namespace

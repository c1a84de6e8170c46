// `mechgen calibrate`'s refusals: usage errors (exit 2), a bad probe file located by
// FILE:LINE:COLUMN (exit 2), a library without the sensitivity kernel (exit 1, no finite
// differences instead), and --help.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;

const std::string source = MECHGEN_SOURCE_DIR;
const std::string calibrated = source + "/models/prismatic_delta_calibrated.yaml";

struct Result {
  int exit_code;
  std::string output;
};

Result run(const std::string& arguments) {
  const fs::path log = fs::temp_directory_path() / ("mechgen_calibrate_errors_" + std::to_string(::getpid()) + ".txt");
  const std::string command = std::string(MECHGEN_EXECUTABLE) + " calibrate " + arguments + " > " + log.string() + " 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  fs::remove(log);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text.str()};
}

fs::path probe_file(const std::string& name, const std::string& content) {
  const fs::path file = fs::temp_directory_path() / ("mechgen_calibrate_errors_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(file) << content;
  return file;
}

TEST(CalibrateErrors, HelpDescribesTheCommand) {
  const Result r = run("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("usage: mechgen calibrate MODEL --probes FILE --fit NAME,NAME,..."), std::string::npos) << r.output;
}

TEST(CalibrateErrors, UsageErrorsExitTwo) {
  Result r = run(calibrated + " --fit e1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("calibrate needs --probes FILE"), std::string::npos) << r.output;
  r = run(calibrated + " --probes x.csv");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("calibrate needs --fit NAME,NAME,..."), std::string::npos) << r.output;
  r = run(calibrated + " --probes x.csv --fit e1,zz");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--fit: the model has no parameter 'zz'"), std::string::npos) << r.output;
  r = run(calibrated + " --probes x.csv --fit e1,e1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--fit: 'e1' is given twice"), std::string::npos) << r.output;
}

TEST(CalibrateErrors, ABadProbeFileIsLocated) {
  const fs::path file = probe_file("bad.csv", "q1,q2,q3,height\n0.2,0.2,0.2,0\n0.2,0.2x,0.2,0\n");
  const Result r = run(calibrated + " --probes " + file.string() + " --fit e1");
  fs::remove(file);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.output, file.string() + ":3:5: error: not a number: '0.2x'\n");
}

TEST(CalibrateErrors, AMissingProbeFileIsAnIoError) {
  const Result r = run(calibrated + " --probes /nonexistent/probes.csv --fit e1");
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.output.find("cannot read /nonexistent/probes.csv"), std::string::npos) << r.output;
}

TEST(CalibrateErrors, ALibraryWithoutTheSensitivityKernelIsRefused) {
  // the rotary delta lists no sensitivities: its library has no forward_kinematics_sensitivity
  const fs::path file = probe_file("ok.csv", "th1,th2,th3,height\n0.4,0.4,0.4,0\n");
  const Result r = run(source + "/models/rotary_delta.yaml --probes " + file.string() + " --fit L_a --height z");
  fs::remove(file);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("has no kernel forward_kinematics_sensitivity"), std::string::npos) << r.output;
}

TEST(CalibrateErrors, AParameterWithoutItsSensitivityIsRefused) {
  // the symmetric delta's forward_kinematics_sensitivity has s_B, s_P and l only
  const fs::path file = probe_file("ok3.csv", "q1,q2,q3,height\n0.2,0.2,0.2,0\n");
  const Result r = run(source + "/models/prismatic_delta.yaml --probes " + file.string() + " --fit PQ --height z");
  fs::remove(file);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("forward_kinematics_sensitivity has no output dz_dPQ"), std::string::npos) << r.output;
}

}  // namespace

// `mechgen calibrate` on synthetic probes from the independent reference (issue 16): recovery
// of perturbed geometries from noiseless probes to 1e-6 mm / 1e-6°, the true geometry's
// residual from probes with 10 µm noise, and RepRapFirmware's 6- and 7-factor method
// (tests/reference/rrf_delta_calibration.hpp) on the same probes: final residual and iterations.
#include "calibrated_delta_reference.hpp"
#include "rrf_delta_calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <unistd.h>

namespace {

namespace cd = reference::calibrated_delta;
namespace fs = std::filesystem;

const std::string model = std::string(MECHGEN_SOURCE_DIR) + "/models/prismatic_delta_calibrated.yaml";

struct CalibrateRun {
  int exit_code = -1;
  std::string report;
  std::map<std::string, double> fitted;
  double rms_after = -1;
  int iterations = -1;
};

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("mechgen_calibrate_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

void write_probes(const fs::path& file, const std::vector<cd::Probe>& probes) {
  std::ofstream out(file);
  out << "q1,q2,q3,height\n";
  char line[128];
  for (const cd::Probe& p : probes) {
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g\n", static_cast<double>(p.q[0]), static_cast<double>(p.q[1]),
                  static_cast<double>(p.q[2]), static_cast<double>(p.height));
    out << line;
  }
}

/// Runs mechgen calibrate on the probes, parses the report's table.
CalibrateRun calibrate(const std::vector<cd::Probe>& probes, const std::string& fit, const std::string& tag,
                       const std::string& options = "") {
  const fs::path csv = scratch(tag + ".csv"), report = scratch(tag + ".txt");
  write_probes(csv, probes);
  const std::string command = std::string(MECHGEN_EXECUTABLE) + " calibrate " + model + " --probes " + csv.string() +
                              " --fit " + fit + " --homed-height 250 " + options + " -o " + report.string() + " 2>&1";
  CalibrateRun run;
  const int status = std::system(command.c_str());
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(report);
  std::stringstream text;
  text << in.rdbuf();
  run.report = text.str();
  std::istringstream lines(run.report);
  std::string line;
  bool table = false;
  while (std::getline(lines, line)) {
    if (line.rfind("parameter ", 0) == 0) { table = true; continue; }
    if (table && line.empty()) table = false;
    char name[64];
    double start, value;
    if (table && std::sscanf(line.c_str(), "%63s %lf %lf", name, &start, &value) == 3) run.fitted[name] = value;
    std::sscanf(line.c_str(), "Levenberg-Marquardt: converged after %d", &run.iterations);
    if (line.find("after:  RMS") != std::string::npos) std::sscanf(line.substr(line.find("RMS") + 3).c_str(), "%lf", &run.rms_after);
  }
  return run;
}

/// RMS of the residuals of a geometry on the probes (the reference's heights).
double rms_of(const cd::Geometry& g, const std::vector<cd::Probe>& probes) {
  Eigen::VectorXd r;
  EXPECT_TRUE(reference::rrf_calibration::residuals(g, probes, r));
  return std::sqrt(r.squaredNorm() / static_cast<double>(r.size()));
}

constexpr double degree = 3.14159265358979323846 / 180;

/// Nine factors perturbed by up to 2 mm and 1° (the slopes by 0.5 %, 0.35 mm across the disc).
cd::Geometry nine_factor_truth() {
  cd::Geometry g;
  g.e = {0.0017L, -0.0020L, 0.0008L};
  g.s_B += 0.0015L;
  g.da[0] = 0.8L * cd::pi / 180, g.da[1] = -1.0L * cd::pi / 180;
  g.l += 0.0020L;
  g.tilt_x = 0.005L, g.tilt_y = -0.003L;
  return g;
}

void expect_recovered(const CalibrateRun& run, const cd::Geometry& truth, const std::vector<std::string>& names) {
  const double mm = 1e-3;
  for (const std::string& name : names) {
    ASSERT_TRUE(run.fitted.count(name)) << name << "\n" << run.report;
    double want = 0, tolerance = 1e-6 * mm;
    for (int i = 0; i < 3; ++i) {
      if (name == "e" + std::to_string(i + 1)) want = static_cast<double>(truth.e[i]);
      if (name == "da" + std::to_string(i + 1)) want = static_cast<double>(truth.da[i]), tolerance = 1e-6 * degree;
      if (name == "dl" + std::to_string(i + 1)) want = static_cast<double>(truth.dl[i]);
    }
    if (name == "s_B") want = static_cast<double>(truth.s_B);
    if (name == "l") want = static_cast<double>(truth.l);
    if (name == "tilt_x") want = static_cast<double>(truth.tilt_x), tolerance = 1e-9;  // 1e-6 mm per mm
    if (name == "tilt_y") want = static_cast<double>(truth.tilt_y), tolerance = 1e-9;
    EXPECT_NEAR(run.fitted.at(name), want, tolerance) << name << "\n" << run.report;
  }
}

TEST(CalibrateCli, RecoversNineFactorsFromNoiselessProbes) {
  const cd::Geometry truth = nine_factor_truth();
  std::vector<cd::Probe> probes;
  ASSERT_TRUE(cd::make_probes(cd::Geometry{}, truth, 16, 0.07L, 0, 1, probes));
  const CalibrateRun run = calibrate(probes, "e1,e2,e3,s_B,da1,da2,l,tilt_x,tilt_y", "nine");
  ASSERT_EQ(run.exit_code, 0) << run.report;
  expect_recovered(run, truth, {"e1", "e2", "e3", "s_B", "da1", "da2", "l", "tilt_x", "tilt_y"});
  EXPECT_NE(run.report.find("M666 X"), std::string::npos);
  std::printf("nine factors, noiseless: %d iterations, RMS after %.3g m\n", run.iterations, run.rms_after);
}

TEST(CalibrateCli, HeightWithoutTheOffsetParameter) {
  // --height-offset -: the residual is z − height; heights of PQ (the platform centre above the
  // bed when the nozzle touches it) are the same probes
  const cd::Geometry truth = nine_factor_truth();
  std::vector<cd::Probe> probes;
  ASSERT_TRUE(cd::make_probes(cd::Geometry{}, truth, 16, 0.07L, 0, 1, probes));
  for (cd::Probe& p : probes) p.height = 0.030L;
  const CalibrateRun run = calibrate(probes, "e1,e2,e3,s_B,da1,da2,l,tilt_x,tilt_y", "offset", "--height z --height-offset -");
  ASSERT_EQ(run.exit_code, 0) << run.report;
  expect_recovered(run, truth, {"e1", "e2", "e3", "s_B", "da1", "da2", "l", "tilt_x", "tilt_y"});
}

TEST(CalibrateCli, RecoversPerTowerRodsFromNoiselessProbes) {
  cd::Geometry truth;
  truth.e = {-0.0012L, 0.0019L, 0.0004L};
  truth.dl = {0.0015L, -0.0020L, 0.0007L};
  truth.da[0] = -0.6L * cd::pi / 180, truth.da[1] = 0.9L * cd::pi / 180;
  truth.s_B -= 0.0018L;
  std::vector<cd::Probe> probes;
  ASSERT_TRUE(cd::make_probes(cd::Geometry{}, truth, 37, 0.07L, 0, 1, probes));
  const CalibrateRun run = calibrate(probes, "e1,e2,e3,s_B,da1,da2,dl1,dl2,dl3", "rods");
  ASSERT_EQ(run.exit_code, 0) << run.report;
  expect_recovered(run, truth, {"e1", "e2", "e3", "s_B", "da1", "da2", "dl1", "dl2", "dl3"});
}

/// The reference geometry with the report's fitted values (names as the model's).
cd::Geometry geometry_from(const std::map<std::string, double>& fitted) {
  cd::Geometry g;
  for (const auto& [name, value] : fitted) {
    const cd::real v = value;
    for (int i = 0; i < 3; ++i) {
      const std::string k = std::to_string(i + 1);
      if (name == "e" + k) g.e[i] = v;
      if (name == "da" + k) g.da[i] = v;
      if (name == "dl" + k) g.dl[i] = v;
      if (name == "dr" + k) g.dr[i] = v;
    }
    if (name == "s_B") g.s_B = v;
    if (name == "l") g.l = v;
    if (name == "tilt_x") g.tilt_x = v;
    if (name == "tilt_y") g.tilt_y = v;
  }
  return g;
}

/// The largest |∂(½|r|²)/∂p_j| / (|∂r/∂p_j| |r|) at the fitted values, with the reference's
/// residuals and central differences (long double): zero at a least-squares minimum.
double stationarity(const std::map<std::string, double>& fitted, const std::vector<cd::Probe>& probes) {
  Eigen::VectorXd r;
  EXPECT_TRUE(reference::rrf_calibration::residuals(geometry_from(fitted), probes, r));
  double worst = 0;
  for (const auto& [name, value] : fitted) {
    const double h = 1e-7;
    auto hi = fitted, lo = fitted;
    hi[name] = value + h, lo[name] = value - h;
    Eigen::VectorXd r_hi, r_lo;
    EXPECT_TRUE(reference::rrf_calibration::residuals(geometry_from(hi), probes, r_hi));
    EXPECT_TRUE(reference::rrf_calibration::residuals(geometry_from(lo), probes, r_lo));
    const Eigen::VectorXd column = (r_hi - r_lo) / (2 * h);
    worst = std::max(worst, std::abs(column.dot(r)) / (column.norm() * r.norm()));
  }
  return worst;
}

TEST(CalibrateCli, ReachesTheTrueGeometrysResidualWithTenMicronNoise) {
  const cd::Geometry truth = nine_factor_truth();
  std::vector<cd::Probe> probes;
  ASSERT_TRUE(cd::make_probes(cd::Geometry{}, truth, 16, 0.07L, 10e-6L, 5, probes));
  const double true_rms = rms_of(truth, probes);
  const CalibrateRun run = calibrate(probes, "e1,e2,e3,s_B,da1,da2,l,tilt_x,tilt_y", "noisy");
  ASSERT_EQ(run.exit_code, 0) << run.report;
  std::printf("10 um noise: the true geometry's RMS %.4g m, the fit's %.4g m\n", true_rms, run.rms_after);
  EXPECT_GT(true_rms, 3e-6);  // the noise is there
  EXPECT_LE(run.rms_after, true_rms * (1 + 1e-5));  // the report prints 7 digits
  // and it is the least-squares minimum: the residuals are orthogonal to every parameter's
  // direction, by the independent reference's own heights and derivatives
  const double cosine = stationarity(run.fitted, probes);
  std::printf("largest cosine between the residuals and a parameter's direction: %.2g\n", cosine);
  EXPECT_LT(cosine, 1e-6);
}

/// mechgen's fit and RRF's method (run to convergence) on the same probes.
void compare_with_rrf(int factors, double noise, const std::string& tag) {
  cd::Geometry truth;
  truth.e = {0.0014L, -0.0017L, 0.0020L};
  truth.s_B += 0.0016L;
  truth.da[0] = 0.7L * cd::pi / 180, truth.da[1] = -0.9L * cd::pi / 180;
  if (factors == 7) truth.l -= 0.0019L;
  std::vector<cd::Probe> probes;
  ASSERT_TRUE(cd::make_probes(cd::Geometry{}, truth, 16, 0.07L, static_cast<cd::real>(noise), 3, probes));
  const std::string fit = factors == 7 ? "e1,e2,e3,s_B,da1,da2,l" : "e1,e2,e3,s_B,da1,da2";
  const CalibrateRun ours = calibrate(probes, fit, tag);
  ASSERT_EQ(ours.exit_code, 0) << ours.report;
  const auto rrf_default = reference::rrf_calibration::calibrate(cd::Geometry{}, probes, factors, 2);
  const auto rrf = reference::rrf_calibration::calibrate(cd::Geometry{}, probes, factors, 100, 1e-10);
  ASSERT_TRUE(rrf.ok && rrf_default.ok);
  std::printf("%d factors, noise %g m: mechgen %d iterations, RMS %.6g m; RRF's method %d iterations to converge, "
              "RMS %.6g m (its default 2 iterations: RMS %.6g m)\n",
              factors, noise, ours.iterations, ours.rms_after, rrf.iterations, rrf.rms_after, rrf_default.rms_after);
  EXPECT_LE(ours.rms_after, rrf.rms_after * (1 + 1e-5) + 1e-15);
  EXPECT_LT(ours.iterations, rrf.iterations);
}

TEST(CalibrateCli, SixFactorsBeatRepRapFirmwaresMethodNoiseless) { compare_with_rrf(6, 0, "rrf6"); }
TEST(CalibrateCli, SevenFactorsBeatRepRapFirmwaresMethodNoiseless) { compare_with_rrf(7, 0, "rrf7"); }
TEST(CalibrateCli, SixFactorsBeatRepRapFirmwaresMethodWithNoise) { compare_with_rrf(6, 10e-6, "rrf6n"); }
TEST(CalibrateCli, SevenFactorsBeatRepRapFirmwaresMethodWithNoise) { compare_with_rrf(7, 10e-6, "rrf7n"); }

}  // namespace

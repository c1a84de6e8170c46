// The calibration's independent side as a program, for scripts/calibration_report.sh and the
// README: `delta_probe_tool probes [--count N] [--radius M] [--noise SIGMA] [--seed S] [NAME=VALUE]...`
// writes the probes a printer would record (tests/reference/calibrated_delta_reference.hpp) for
// the true geometry NAME=VALUE (the model's trim names, SI units; the nominal geometry is the
// model's defaults) as the CSV `mechgen calibrate` reads; `delta_probe_tool rrf FILE [--factors 6|7]
// [--iterations N]` runs RepRapFirmware's method (tests/reference/rrf_delta_calibration.hpp) on
// such a file from the nominal geometry and prints its factors, residuals and iterations.
#include "calibrated_delta_reference.hpp"
#include "rrf_delta_calibration.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace cd = reference::calibrated_delta;

bool set_trim(cd::Geometry& g, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos) return false;
  const std::string name = assignment.substr(0, eq);
  const cd::real value = std::strtold(assignment.c_str() + eq + 1, nullptr);
  for (int i = 0; i < 3; ++i) {
    const std::string k = std::to_string(i + 1);
    if (name == "da" + k) return g.da[i] = value, true;
    if (name == "dr" + k) return g.dr[i] = value, true;
    if (name == "dl" + k) return g.dl[i] = value, true;
    if (name == "e" + k) return g.e[i] = value, true;
  }
  if (name == "tilt_x") return g.tilt_x = value, true;
  if (name == "tilt_y") return g.tilt_y = value, true;
  if (name == "l") return g.l = value, true;
  if (name == "s_B") return g.s_B = value, true;
  return false;
}

int probes(const std::vector<std::string>& args) {
  int count = 16;
  double radius = 0.07, noise = 0;
  unsigned seed = 1;
  cd::Geometry truth;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--count" && i + 1 < args.size()) count = std::atoi(args[++i].c_str());
    else if (a == "--radius" && i + 1 < args.size()) radius = std::atof(args[++i].c_str());
    else if (a == "--noise" && i + 1 < args.size()) noise = std::atof(args[++i].c_str());
    else if (a == "--seed" && i + 1 < args.size()) seed = static_cast<unsigned>(std::atol(args[++i].c_str()));
    else if (!set_trim(truth, a)) return std::cerr << "delta_probe_tool: bad argument " << a << "\n", 2;
  }
  std::vector<cd::Probe> list;
  if (!cd::make_probes(cd::Geometry{}, truth, count, radius, noise, seed, list))
    return std::cerr << "delta_probe_tool: a probe point is out of reach\n", 1;
  std::printf("# %d probes on a disc of radius %g m, trigger noise %g m (seed %u), made by tests/reference/calibrated_delta_reference.hpp\n",
              count, radius, noise, seed);
  std::printf("q1,q2,q3,height\n");
  for (const cd::Probe& p : list)
    std::printf("%.17g,%.17g,%.17g,%.17g\n", static_cast<double>(p.q[0]), static_cast<double>(p.q[1]),
                static_cast<double>(p.q[2]), static_cast<double>(p.height));
  return 0;
}

int rrf(const std::vector<std::string>& args) {
  if (args.empty()) return std::cerr << "delta_probe_tool rrf FILE [--factors 6|7] [--iterations N]\n", 2;
  int factors = 6, iterations = 2;
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (args[i] == "--factors" && i + 1 < args.size()) factors = std::atoi(args[++i].c_str());
    else if (args[i] == "--iterations" && i + 1 < args.size()) iterations = std::atoi(args[++i].c_str());
    else return std::cerr << "delta_probe_tool: bad argument " << args[i] << "\n", 2;
  }
  std::ifstream in(args[0]);
  if (!in) return std::cerr << "delta_probe_tool: cannot read " << args[0] << "\n", 4;
  std::vector<cd::Probe> list;
  std::string line;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header) { header = true; continue; }  // q1,q2,q3,height, as `probes` writes it
    cd::Probe p{};
    std::istringstream fields(line);
    std::string field;
    for (int c = 0; c < 4 && std::getline(fields, field, ','); ++c)
      (c < 3 ? p.q[c] : p.height) = std::strtold(field.c_str(), nullptr);
    list.push_back(p);
  }
  const auto result = reference::rrf_calibration::calibrate(cd::Geometry{}, list, factors, iterations, 1e-10);
  if (!result.ok) return std::cerr << "delta_probe_tool: a probe is out of reach\n", 1;
  const auto& f = result.factors;
  std::printf("RepRapFirmware %d-factor method (numeric derivatives): %d iterations\n", factors, result.iterations);
  std::printf("  residual RMS before %.3e m, after %.3e m\n", result.rms_before, result.rms_after);
  std::printf("  endstops %.9f %.9f %.9f mm, radius %.9f mm, angles X %.9f Y %.9f deg, diagonal %.9f mm\n",
              f.endstop[0], f.endstop[1], f.endstop[2], f.radius, f.angle_x, f.angle_y, f.diagonal);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) return std::cerr << "delta_probe_tool probes|rrf ...\n", 2;
  const std::string command = args.front();
  args.erase(args.begin());
  if (command == "probes") return probes(args);
  if (command == "rrf") return rrf(args);
  return std::cerr << "delta_probe_tool: unknown command " << command << "\n", 2;
}

// Paper 001 (Colombo & Lentini), §§4–5, reproduced with the emitted kernels: the actuator
// forces along the Lissajous path (eq. 18) at constant speed (eq. 19) — Fig. 4 —, the energy
// balance of eq. 20 — Fig. 5 —, the static identities of eqs. 16–17, and beyond the paper the
// rod tensions and the difference uniform rods make. Uniform rods change the mass matrix (each
// rod's rotational inertia), so that is a model of its own: reproduce/prismatic_delta_uniform.yaml,
// the model file with `link_model: uniform`, emitted into reproduce/generated/. No GiNaC here.
//
//   reproduce_prismatic_delta MODEL_FILE OUTPUT_DIR
// checks that MODEL_FILE is the file generated/prismatic_delta/ and (with uniform rods)
// reproduce/generated/prismatic_delta_uniform/ were generated from, writes CSV files, a gnuplot
// script and (when gnuplot is installed) PNG plots into OUTPUT_DIR, and prints a summary that it
// also writes to OUTPUT_DIR/summary.txt. docs/reproduce.md describes every file and column.
#include <prismatic_delta/mechgen_prismatic_delta.h>
#include <prismatic_delta/prismatic_delta.hpp>
#include <prismatic_delta_uniform/mechgen_prismatic_delta_uniform.h>
#include <prismatic_delta_uniform/prismatic_delta_uniform.hpp>

#include <mechgen/trajectory.hpp>

#include "report.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace delta = mechgen::prismatic_delta;
namespace uniform = mechgen::prismatic_delta_uniform;
using mechgen::Status;
using mechgen::reproduce::Report;

namespace {

/// The FNV-1a 64-bit hash of a file's bytes, as the generated tables record it (model_hash).
std::string content_hash(const std::string& bytes) {
  unsigned long long hash = 1469598103934665603ULL;
  for (unsigned char c : bytes) {
    hash ^= c;
    hash *= 1099511628211ULL;
  }
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", hash);
  return buffer;
}

/// reproduce/prismatic_delta_uniform.yaml as it must be for the model file `yaml`: a first
/// comment line, then the file with its name and link model replaced. Empty when `yaml` has
/// not exactly one line of each to replace.
std::string uniform_variant(std::string yaml) {
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"\nname: prismatic_delta\n",
                                                                     "\nname: prismatic_delta_uniform\n"},
                                 {"\nlink_model: lumped\n", "\nlink_model: uniform\n"}}) {
    const auto at = yaml.find(from);
    if (at == std::string::npos || yaml.find(from, at + 1) != std::string::npos) return "";
    yaml.replace(at, from.size(), to);
  }
  return "# models/prismatic_delta.yaml with uniform rods (link_model: uniform), for reproduce/prismatic_delta.cpp.\n" +
         yaml;
}

/// The path of the example: the paper's eq. 18 with its ω and φ; it gives no amplitudes, so
/// ±60 mm (inside the Kossel's 85 mm print radius), and z = PQ so that the nozzle is on z = 0.
mechgen::LissajousPath<double> paper_path(const delta::Params<double>& p) { return {0.06, 0.06, p.PQ}; }

struct Sample {
  double t, u;
  std::array<double, 9> task;  // x y z, rates, accelerations
  std::array<double, 6> forces;  // Q1..Q3, λ1..λ3
  std::array<double, 3> q_d, tension;
  double energy, power;
};

/// One pass over the path at speed v [m/s] with sample period Ts [s] (u advanced by eq. 19).
std::vector<Sample> run(const delta::Params<double>& p, double v, double Ts) {
  const mechgen::LissajousPath<double> path = paper_path(p);
  std::vector<Sample> samples;
  double u = 0;
  for (double t = 0; u < 1.0; t += Ts) {
    mechgen::TaskSample<double> m{};
    if (!mechgen::constant_speed_sample(path, u, v, m)) break;
    Sample s{};
    s.t = t;
    s.u = u;
    for (int i = 0; i < 3; ++i)
      s.task[i] = m.position[i], s.task[3 + i] = m.velocity[i], s.task[6 + i] = m.acceleration[i];
    std::array<double, 6> rates_in{};
    for (int i = 0; i < 6; ++i) rates_in[i] = s.task[i];
    std::array<double, 3> q{};
    if (delta::inverse_dynamics_task(p, s.task, s.forces) != Status::ok ||
        delta::inverse_velocity(p, rates_in, s.q_d) != Status::ok ||
        delta::rod_tension(p, s.task, s.tension) != Status::ok ||
        delta::inverse_kinematics(p, {s.task[0], s.task[1], s.task[2]}, q) != Status::ok) {
      std::fprintf(stderr, "reproduce: a kernel failed at u = %g\n", u);
      std::exit(1);
    }
    std::array<double, 12> e_in{q[0], q[1], q[2], s.task[0], s.task[1], s.task[2],
                                s.q_d[0], s.q_d[1], s.q_d[2], s.task[3], s.task[4], s.task[5]};
    std::array<double, 2> TU{};
    if (delta::energy(p, e_in, TU) != Status::ok) std::exit(1);
    s.energy = TU[0] + TU[1];
    s.power = s.forces[0] * s.q_d[0] + s.forces[1] * s.q_d[1] + s.forces[2] * s.q_d[2];
    samples.push_back(s);
    if (!mechgen::constant_speed_step(path, v, Ts, u)) break;
  }
  return samples;
}

/// d(T+U)/dt from the sampled energy alone (independent of Q): central differences inside,
/// the second-order one-sided differences at both ends, so that every sample has a value.
std::vector<double> energy_rate(const std::vector<Sample>& s) {
  const size_t n = s.size();
  std::vector<double> dEdt(n, 0.0);
  if (n < 3) return dEdt;
  for (size_t k = 1; k + 1 < n; ++k) dEdt[k] = (s[k + 1].energy - s[k - 1].energy) / (s[k + 1].t - s[k - 1].t);
  dEdt[0] = (-3 * s[0].energy + 4 * s[1].energy - s[2].energy) / (s[2].t - s[0].t);
  dEdt[n - 1] = (3 * s[n - 1].energy - 4 * s[n - 2].energy + s[n - 3].energy) / (s[n - 1].t - s[n - 3].t);
  return dEdt;
}

/// The columns of v010.csv, v050.csv, v200.csv (docs/reproduce.md describes each).
const char* const path_csv_header =
    "t [s],u [1],x [m],y [m],z [m],Q1 [N],Q2 [N],Q3 [N],Q_sum [N],lambda1 [N/m],lambda2 [N/m],lambda3 [N/m],"
    "tension1 [N],tension2 [N],tension3 [N],q1_d [m/s],q2_d [m/s],q3_d [m/s],energy [J],power [W],dEdt [W]\n";

/// Writes the samples, every `stride`-th one and the last (stride 1: all of them).
void write_csv(const std::filesystem::path& file, const std::vector<Sample>& samples, const std::vector<double>& dEdt,
               size_t stride) {
  std::ofstream out(file);
  out << path_csv_header;
  for (size_t k = 0; k < samples.size(); ++k) {
    if (k % stride != 0 && k + 1 != samples.size()) continue;
    const Sample& s = samples[k];
    mechgen::reproduce::write_row(
        out, {s.t, s.u, s.task[0], s.task[1], s.task[2], s.forces[0], s.forces[1], s.forces[2],
              s.forces[0] + s.forces[1] + s.forces[2], s.forces[3], s.forces[4], s.forces[5], s.tension[0],
              s.tension[1], s.tension[2], s.q_d[0], s.q_d[1], s.q_d[2], s.energy, s.power, dEdt[k]});
  }
}

/// Above this many rows a run also gets a decimated copy for the plots, of about plot_rows rows.
constexpr size_t decimate_above = 10000, plot_rows = 5000;

/// The plots; the program writes the variables they need first (file names, the static load).
const char* const gnuplot_script = R"gp(# Paper 001, Figs. 4 and 5, from the emitted kernels (reproduce/prismatic_delta.cpp); the
# columns are described in docs/reproduce.md
set terminal pngcairo size 1000,650 font ",10" noenhanced
set datafile separator ","
set grid
set key box opaque
speeds = "10 50 200"
file(i) = word(files, i)
set linetype 11 lc rgb "#1f77b4" lw 1.5 dt 1
set linetype 12 lc rgb "#2ca02c" lw 1.5 dt 2
set linetype 13 lc rgb "#d62728" lw 2 dt 1
set xlabel "position along the path: u (eq. 18; one closed Lissajous loop from 0 to 1) [1]"
set xrange [0:1]

set output "fig4_Q1.png"
set title "Fig. 4 top: force of actuator 1 along the Lissajous path at three speeds (lumped rods, Kossel geometry)"
set ylabel "actuator force Q₁ [N]"
plot for [i=1:3] file(i) using 2:6 with lines lt 10 + i title sprintf("v = %s mm/s", word(speeds, i))

set output "fig4_sum.png"
set title "Fig. 4 bottom: sum of the three actuator forces; the dotted line is the static load (eq. 17)"
set ylabel "Q₁ + Q₂ + Q₃ [N]"
set key top center
set offsets 0, 0, graph 0.15, 0
plot file(1) using 2:9 with lines lt 11 title sum_title_10, file(2) using 2:9 with lines lt 12 title sum_title_50, \
     file(3) using 2:9 with lines lt 13 title sum_title_200, \
     static_load with lines lc rgb "black" lw 1.5 dt 3 title static_label
set offsets 0, 0, 0, 0
set key default
set key box opaque

unset xrange
set xlabel "time t [s]"
set output "fig5_energy.png"
set multiplot layout 2,1 title "Fig. 5: energy balance at v = 200 mm/s (eq. 20): the power the actuators put in is the rate of change of T + U"
set title ""
set key top left
set offsets 0, 0, graph 0.3, 0
set ylabel "power [W]"
plot file(3) using 1:21 with lines lc rgb "#ff7f0e" lw 4 title "d(T+U)/dt: central differences of the kinetic + potential energy", \
     "" using 1:20 with lines lc rgb "black" lw 1 dt 2 title "Q₁ q̇₁ + Q₂ q̇₂ + Q₃ q̇₃: actuator forces × carriage speeds"
set offsets 0, 0, 0, 0
unset key
set ylabel "difference [mW]"
set title "residual (Q₁ q̇₁ + Q₂ q̇₂ + Q₃ q̇₃) − d(T+U)/dt: the O(Ts²) error of the central difference, Ts = 1 ms"
plot file(3) using 1:(1e3*($20 - $21)) with lines lc rgb "black" notitle
unset multiplot
set title ""
set key default
set key box opaque

set output "rod_tension.png"
set title "Beyond the paper: axial force in each leg's pair of rods, v = 200 mm/s (positive: tension; negative: compression)"
set ylabel "rod force [N]   (> 0 tension, < 0 compression)"
set style rect fc rgb "#f2e6e6" fs solid 1 noborder
set obj 1 rect from graph 0, first -100 to graph 1, first 0 behind
set label 1 "compression: the rods push the platform (also at rest, away from the leg's tower; docs/reproduce.md)" at graph 0.01, graph 0.03 front
set offsets 0, 0, 0, graph 0.12
plot file(3) using 1:13 with lines lc rgb "#1f77b4" lw 1.5 title "leg 1", \
     "" using 1:14 with lines lc rgb "#2ca02c" lw 1.5 dt 2 title "leg 2", \
     "" using 1:15 with lines lc rgb "#d62728" lw 1.5 dt 4 title "leg 3", \
     0 with lines lc rgb "black" lw 1 notitle
unset obj 1
unset label 1
set offsets 0, 0, 0, 0

set output "uniform_rods.png"
set title "Beyond the paper: what uniform rods (their rotational inertia) change in actuator 1's force, v = 200 mm/s"
set ylabel "Q₁ (uniform rods) − Q₁ (lumped rods) [N]"
plot "uniform_v200.csv" using 1:5 with lines lc rgb "#1f77b4" lw 1.5 title "uniform − lumped"
)gp";

/// Checks that `model_file` is the file the compiled kernels (and the uniform-rod variant's)
/// were generated from; says why not on stderr.
bool kernels_match(const char* model_file, const std::filesystem::path& out) {
  std::ifstream in(model_file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) {
    std::fprintf(stderr, "reproduce: cannot read %s\n", model_file);
    return false;
  }
  if (content_hash(text.str()) != mechgen_prismatic_delta_model.model_hash) {
    std::fprintf(stderr, "reproduce: generated/prismatic_delta was not generated from %s: regenerate it and rebuild\n",
                 model_file);
    return false;
  }
  const std::string variant = uniform_variant(text.str());
  if (variant.empty()) {
    std::fprintf(stderr, "reproduce: %s has not one 'name: prismatic_delta' and one 'link_model: lumped' line\n",
                 model_file);
    return false;
  }
  if (content_hash(variant) != mechgen_prismatic_delta_uniform_model.model_hash) {
    std::ofstream(out / "prismatic_delta_uniform.yaml", std::ios::binary) << variant;
    std::fprintf(stderr,
                 "reproduce: reproduce/generated/prismatic_delta_uniform was not generated from the uniform-rod "
                 "variant of %s; wrote it to %s: copy it to reproduce/, run `mechgen generate "
                 "reproduce/prismatic_delta_uniform.yaml -o reproduce/generated` and rebuild\n",
                 model_file, (out / "prismatic_delta_uniform.yaml").string().c_str());
    return false;
  }
  return true;
}

/// The static load the three actuators carry at rest anywhere (eq. 17), from the parameters.
double static_load(const delta::Params<double>& p) { return p.g * (3 * p.m_cart + 6 * p.m_link + p.m_plat); }

/// Eqs. 16 and 17 at rest.
void report_statics(const delta::Params<double>& p, Report& report) {
  std::array<double, 3> Q{};
  delta::static_forces(p, {0, 0, p.PQ}, Q);
  report.say("eq. 16, at rest in the centre: Q = %.4f %.4f %.4f N (g(2 m_link + m_cart + m_plat/3) = %.4f N)\n", Q[0],
             Q[1], Q[2], p.g * (2 * p.m_link + p.m_cart + p.m_plat / 3));
  double lo = 1e9, hi = -1e9;
  for (int k = 0; k < 100; ++k) {
    const double a = 2 * M_PI * k / 100, r = 0.08 * ((k * 37) % 100) / 100.0;
    delta::static_forces(p, {r * std::cos(a), r * std::sin(a), p.PQ + 0.001 * (k % 50)}, Q);
    lo = std::min(lo, Q[0] + Q[1] + Q[2]);
    hi = std::max(hi, Q[0] + Q[1] + Q[2]);
  }
  report.say("eq. 17, at rest at 100 poses: Q1 + Q2 + Q3 in [%.6f, %.6f] N (g(3 m_cart + 6 m_link + m_plat) = %.4f N)\n\n",
             lo, hi, static_load(p));
}

/// Fig. 4 and 5: the path at the paper's three speeds, their CSV files (and decimated plot
/// files for the long ones) and a line of the summary each. Returns the plots' variables: the
/// files they read, and per speed the range of Q1 + Q2 + Q3 for its key.
std::string report_paths(const delta::Params<double>& p, double Ts, const std::filesystem::path& out, Report& report) {
  std::string plot_files, sum_titles;
  report.say("%10s %10s %12s %12s %12s %14s %14s\n", "v [mm/s]", "samples", "Q1 min [N]", "Q1 max [N]",
             "ΣQ range [N]", "peak P [W]", "max |P−dE/dt|");
  for (const double v : {0.010, 0.050, 0.200}) {
    const std::vector<Sample> samples = run(p, v, Ts);
    const std::vector<double> dEdt = energy_rate(samples);
    char name[32];
    const int mm_per_s = static_cast<int>(std::lround(v * 1e3));
    std::snprintf(name, sizeof name, "v%03d.csv", mm_per_s);
    write_csv(out / name, samples, dEdt, 1);
    if (samples.size() > decimate_above) {
      std::snprintf(name, sizeof name, "v%03d_plot.csv", mm_per_s);
      write_csv(out / name, samples, dEdt, (samples.size() + plot_rows - 1) / plot_rows);
    }
    plot_files += std::string(plot_files.empty() ? "" : " ") + name;
    double qmin = 1e9, qmax = -1e9, smin = 1e9, smax = -1e9, peak = 0, worst = 0;
    for (size_t k = 0; k < samples.size(); ++k) {
      const Sample& s = samples[k];
      const double sum = s.forces[0] + s.forces[1] + s.forces[2];
      qmin = std::min(qmin, s.forces[0]), qmax = std::max(qmax, s.forces[0]);
      smin = std::min(smin, sum), smax = std::max(smax, sum);
      peak = std::max(peak, std::fabs(s.power));
      if (k > 0 && k + 1 < samples.size()) worst = std::max(worst, std::fabs(s.power - dEdt[k]));
    }
    report.say("%10.0f %10zu %12.4f %12.4f %5.3f–%-6.3f %14.4g %14.3g\n", v * 1e3, samples.size(), qmin, qmax, smin,
               smax, peak, worst);
    char title[128];
    std::snprintf(title, sizeof title, "sum_title_%d = \"v = %d mm/s: %.3f to %.3f N\"\n", mm_per_s, mm_per_s, smin, smax);
    sum_titles += title;
  }
  report.say("(d(T+U)/dt by central differences over 2 Ts: the difference is the O(Ts²) truncation of that estimate)\n\n");
  return "files = \"" + plot_files + "\"\n" + sum_titles;
}

/// Beyond the paper: the leg tensions, and uniform rods through the emitted kernels of the
/// uniform-rod variant (uniform_v200.csv). False when a kernel fails.
bool report_uniform_rods(const delta::Params<double>& p, double Ts, const std::filesystem::path& out, Report& report) {
  const uniform::Params<double> pu = uniform::Params<double>::from_array(
      std::array<double, 8>{p.s_B, p.s_P, p.l, p.PQ, p.m_cart, p.m_link, p.m_plat, p.g}.data());
  const std::vector<Sample> samples = run(p, 0.200, Ts);
  std::ofstream csv(out / "uniform_v200.csv");
  csv << "t [s],Q1_lumped [N],Q1_uniform [N],Q_sum_uniform [N],dQ1 [N]\n";
  double largest = 0;
  for (size_t k = 0; k < samples.size(); k += 10) {
    std::array<double, 6> f{};
    if (uniform::inverse_dynamics_task(pu, samples[k].task, f) != Status::ok) {
      std::fprintf(stderr, "reproduce: the uniform-rod inverse_dynamics_task failed at t = %g\n", samples[k].t);
      return false;
    }
    const double dQ = f[0] - samples[k].forces[0];
    largest = std::max(largest, std::fabs(dQ));
    mechgen::reproduce::write_row(csv, {samples[k].t, samples[k].forces[0], f[0], f[0] + f[1] + f[2], dQ});
  }
  double most = -1e9, least = 1e9;
  for (const Sample& s : samples)
    for (double t : s.tension) most = std::max(most, t), least = std::min(least, t);
  report.say("beyond the paper, v = 200 mm/s: leg forces from %.4f N to %.4f N (tension > 0, compression < 0); "
             "uniform rods change Q1 by up to %.4f N\n",
             least, most, largest);
  return true;
}

/// Writes plots.gnuplot (its variables first) and runs gnuplot when it is installed.
void write_plots(const delta::Params<double>& p, const std::string& plot_variables, const std::filesystem::path& out,
                 Report& report) {
  {
    std::ofstream script(out / "plots.gnuplot");
    char prelude[1024];
    std::snprintf(prelude, sizeof prelude,
                  "%sstatic_load = %.17g\n"
                  "static_label = \"static load (eq. 17): the weight of 3 carriages, 6 rods and the platform, %.2f N\"\n",
                  plot_variables.c_str(), static_load(p), static_load(p));
    script << prelude << gnuplot_script;
  }
  const std::string command = "cd '" + out.string() + "' && gnuplot plots.gnuplot";
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0 && std::system(command.c_str()) == 0)
    report.say("\nwrote CSV files, summary.txt and fig4_Q1.png fig4_sum.png fig5_energy.png rod_tension.png "
               "uniform_rods.png to %s\n",
               out.string().c_str());
  else
    report.say("\nwrote CSV files, summary.txt and plots.gnuplot to %s (install gnuplot for the PNG plots)\n",
               out.string().c_str());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: reproduce_prismatic_delta MODEL_FILE OUTPUT_DIR\n");
    return 2;
  }
  const std::filesystem::path out = argv[2];
  std::filesystem::create_directories(out);
  if (!kernels_match(argv[1], out)) return 1;
  Report report(out / "summary.txt");
  if (!report.ok()) return 1;
  const delta::Params<double> p;
  const double Ts = 1e-3;
  report.say("Paper 001 (prismatic delta), §§4–5, with the emitted kernels\n");
  report.say("geometry (the paper gives none; Anycubic Kossel): s_B %.3f m, s_P %.3f m, l %.3f m, PQ %.3f m\n", p.s_B,
             p.s_P, p.l, p.PQ);
  report.say("masses (paper §5): m_cart %.3f kg, m_link %.3f kg, m_plat %.3f kg, g %.2f m/s²; lumped rods (Fig. 2)\n",
             p.m_cart, p.m_link, p.m_plat, p.g);
  report.say("path: eq. 18 with x0 = y0 = 60 mm (the paper gives none), z = PQ; eq. 19 with Ts = %.0f ms\n\n", Ts * 1e3);
  report_statics(p, report);
  const std::string plot_variables = report_paths(p, Ts, out, report);
  if (!report_uniform_rods(p, Ts, out, report)) return 1;
  write_plots(p, plot_variables, out, report);
  return 0;
}

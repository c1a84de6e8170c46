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
// script and (when gnuplot is installed) PNG plots into OUTPUT_DIR, and prints a summary.
#include <prismatic_delta/mechgen_prismatic_delta.h>
#include <prismatic_delta/prismatic_delta.hpp>
#include <prismatic_delta_uniform/mechgen_prismatic_delta_uniform.h>
#include <prismatic_delta_uniform/prismatic_delta_uniform.hpp>

#include <mechgen/trajectory.hpp>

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

void write_csv(const std::filesystem::path& file, const std::vector<Sample>& samples) {
  std::ofstream out(file);
  out << "t,u,x,y,z,Q1,Q2,Q3,Q_sum,lambda1,lambda2,lambda3,tension1,tension2,tension3,"
         "energy,power,dEdt\n";
  for (size_t k = 0; k < samples.size(); ++k) {
    const Sample& s = samples[k];
    // d(T+U)/dt by central differences of the sampled energy: independent of Q
    const double dEdt = k == 0 || k + 1 == samples.size()
                            ? NAN
                            : (samples[k + 1].energy - samples[k - 1].energy) / (samples[k + 1].t - samples[k - 1].t);
    char line[512];
    std::snprintf(line, sizeof line,
                  "%.6f,%.8f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.12g,%.9g,",
                  s.t, s.u, s.task[0], s.task[1], s.task[2], s.forces[0], s.forces[1], s.forces[2],
                  s.forces[0] + s.forces[1] + s.forces[2], s.forces[3], s.forces[4], s.forces[5],
                  s.tension[0], s.tension[1], s.tension[2], s.energy, s.power);
    out << line;
    if (std::isfinite(dEdt)) {
      std::snprintf(line, sizeof line, "%.9g", dEdt);
      out << line;
    }
    out << '\n';
  }
}

const char* const gnuplot_script = R"gp(# Paper 001, Figs. 4 and 5, from the emitted kernels (reproduce/prismatic_delta.cpp)
set terminal pngcairo size 900,600 font ",10" noenhanced
set datafile separator ","
set key autotitle columnhead
set grid
set xlabel "t [s]"
set output "fig4_Q1.png"
set multiplot layout 3,1 title "Fig. 4 top: actuator force Q1 along the Lissajous path (lumped masses, Kossel geometry)"
set ylabel "Q1 [N]"
plot "v010.csv" using 1:6 with lines title "v = 10 mm/s"
plot "v050.csv" using 1:6 with lines title "v = 50 mm/s"
plot "v200.csv" using 1:6 with lines title "v = 200 mm/s"
unset multiplot
set output "fig4_sum.png"
set multiplot layout 3,1 title "Fig. 4 bottom: Q1 + Q2 + Q3 (13.44 N at rest: the suspended weight)"
set ylabel "ΣQ [N]"
plot "v010.csv" using 1:9 with lines title "v = 10 mm/s"
plot "v050.csv" using 1:9 with lines title "v = 50 mm/s"
plot "v200.csv" using 1:9 with lines title "v = 200 mm/s"
unset multiplot
set output "fig5_energy.png"
set title "Fig. 5: d(T+U)/dt (central differences of the energy) and Q1 q1_d + Q2 q2_d + Q3 q3_d, v = 200 mm/s"
set ylabel "power [W]"
plot "v200.csv" using 1:18 with lines lw 3 title "d(T+U)/dt", "" using 1:17 with lines dt 2 lc rgb "black" title "Q1 q1_d + Q2 q2_d + Q3 q3_d"
set output "rod_tension.png"
set title "Beyond the paper: axial tension of each leg (both rods), v = 200 mm/s"
set ylabel "tension [N]"
plot "v200.csv" using 1:13 with lines title "leg 1", "" using 1:14 with lines title "leg 2", "" using 1:15 with lines title "leg 3"
set output "uniform_rods.png"
set title "Beyond the paper: Q1 with uniform rods minus Q1 with lumped rods, v = 200 mm/s"
set ylabel "ΔQ1 [N]"
plot "uniform_v200.csv" using 1:5 with lines title "uniform − lumped"
)gp";

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: reproduce_prismatic_delta MODEL_FILE OUTPUT_DIR\n");
    return 2;
  }
  const std::filesystem::path out = argv[2];
  std::filesystem::create_directories(out);
  {
    std::ifstream in(argv[1], std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    if (!in) {
      std::fprintf(stderr, "reproduce: cannot read %s\n", argv[1]);
      return 1;
    }
    if (content_hash(text.str()) != mechgen_prismatic_delta_model.model_hash) {
      std::fprintf(stderr, "reproduce: generated/prismatic_delta was not generated from %s: regenerate it and rebuild\n",
                   argv[1]);
      return 1;
    }
    const std::string variant = uniform_variant(text.str());
    if (variant.empty()) {
      std::fprintf(stderr, "reproduce: %s has not one 'name: prismatic_delta' and one 'link_model: lumped' line\n",
                   argv[1]);
      return 1;
    }
    if (content_hash(variant) != mechgen_prismatic_delta_uniform_model.model_hash) {
      std::ofstream(out / "prismatic_delta_uniform.yaml", std::ios::binary) << variant;
      std::fprintf(stderr,
                   "reproduce: reproduce/generated/prismatic_delta_uniform was not generated from the uniform-rod "
                   "variant of %s; wrote it to %s: copy it to reproduce/, run `mechgen generate "
                   "reproduce/prismatic_delta_uniform.yaml -o reproduce/generated` and rebuild\n",
                   argv[1], (out / "prismatic_delta_uniform.yaml").string().c_str());
      return 1;
    }
  }
  const delta::Params<double> p;
  const double Ts = 1e-3;
  std::printf("Paper 001 (prismatic delta), §§4–5, with the emitted kernels\n");
  std::printf("geometry (the paper gives none; Anycubic Kossel): s_B %.3f m, s_P %.3f m, l %.3f m, PQ %.3f m\n",
              p.s_B, p.s_P, p.l, p.PQ);
  std::printf("masses (paper §5): m_cart %.3f kg, m_link %.3f kg, m_plat %.3f kg, g %.2f m/s²; lumped rods (Fig. 2)\n",
              p.m_cart, p.m_link, p.m_plat, p.g);
  std::printf("path: eq. 18 with x0 = y0 = 60 mm (the paper gives none), z = PQ; eq. 19 with Ts = %.0f ms\n\n", Ts * 1e3);

  // eq. 16 and eq. 17
  std::array<double, 3> Q{};
  delta::static_forces(p, {0, 0, p.PQ}, Q);
  std::printf("eq. 16, at rest in the centre: Q = %.4f %.4f %.4f N (g(2 m_link + m_cart + m_plat/3) = %.4f N)\n", Q[0],
              Q[1], Q[2], p.g * (2 * p.m_link + p.m_cart + p.m_plat / 3));
  double lo = 1e9, hi = -1e9;
  for (int k = 0; k < 100; ++k) {
    const double a = 2 * M_PI * k / 100, r = 0.08 * ((k * 37) % 100) / 100.0;
    delta::static_forces(p, {r * std::cos(a), r * std::sin(a), p.PQ + 0.001 * (k % 50)}, Q);
    lo = std::min(lo, Q[0] + Q[1] + Q[2]);
    hi = std::max(hi, Q[0] + Q[1] + Q[2]);
  }
  std::printf("eq. 17, at rest at 100 poses: Q1 + Q2 + Q3 in [%.6f, %.6f] N ((6 m_link + m_plat + 3 m_cart) g = %.4f N)\n\n",
              lo, hi, (6 * p.m_link + p.m_plat + 3 * p.m_cart) * p.g);

  std::printf("%10s %10s %12s %12s %12s %14s %14s\n", "v [mm/s]", "samples", "Q1 min [N]", "Q1 max [N]",
              "ΣQ range [N]", "peak P [W]", "max |P−dE/dt|");
  for (const double v : {0.010, 0.050, 0.200}) {
    const std::vector<Sample> samples = run(p, v, Ts);
    char name[32];
    std::snprintf(name, sizeof name, "v%03d.csv", static_cast<int>(std::lround(v * 1e3)));
    write_csv(out / name, samples);
    double qmin = 1e9, qmax = -1e9, smin = 1e9, smax = -1e9, peak = 0, worst = 0;
    for (size_t k = 0; k < samples.size(); ++k) {
      const Sample& s = samples[k];
      const double sum = s.forces[0] + s.forces[1] + s.forces[2];
      qmin = std::min(qmin, s.forces[0]), qmax = std::max(qmax, s.forces[0]);
      smin = std::min(smin, sum), smax = std::max(smax, sum);
      peak = std::max(peak, std::fabs(s.power));
      if (k > 0 && k + 1 < samples.size())
        worst = std::max(worst, std::fabs(s.power - (samples[k + 1].energy - samples[k - 1].energy) /
                                                        (samples[k + 1].t - samples[k - 1].t)));
    }
    std::printf("%10.0f %10zu %12.4f %12.4f %5.3f–%-6.3f %14.4g %14.3g\n", v * 1e3, samples.size(), qmin, qmax, smin,
                smax, peak, worst);
  }
  std::printf("(d(T+U)/dt by central differences over 2 Ts: the difference is the O(Ts²) truncation of that estimate)\n\n");

  // Beyond the paper: uniform rods, through the emitted kernels of the uniform-rod variant.
  {
    const uniform::Params<double> pu = uniform::Params<double>::from_array(
        std::array<double, 8>{p.s_B, p.s_P, p.l, p.PQ, p.m_cart, p.m_link, p.m_plat, p.g}.data());
    const std::vector<Sample> samples = run(p, 0.200, Ts);
    std::ofstream csv(out / "uniform_v200.csv");
    csv << "t,Q1_lumped,Q1_uniform,Q_sum_uniform,dQ1\n";
    double largest = 0;
    for (size_t k = 0; k < samples.size(); k += 10) {
      std::array<double, 6> f{};
      if (uniform::inverse_dynamics_task(pu, samples[k].task, f) != Status::ok) {
        std::fprintf(stderr, "reproduce: the uniform-rod inverse_dynamics_task failed at t = %g\n", samples[k].t);
        return 1;
      }
      const double dQ = f[0] - samples[k].forces[0];
      largest = std::max(largest, std::fabs(dQ));
      char line[160];
      std::snprintf(line, sizeof line, "%.6f,%.9g,%.9g,%.9g,%.9g\n", samples[k].t, samples[k].forces[0], f[0],
                    f[0] + f[1] + f[2], dQ);
      csv << line;
    }
    double tmax = 0;
    for (const Sample& s : samples)
      for (double t : s.tension) tmax = std::max(tmax, std::fabs(t));
    std::printf("beyond the paper, v = 200 mm/s: largest leg tension %.4f N; uniform rods change Q1 by up to %.4f N\n",
                tmax, largest);
  }
  { std::ofstream(out / "plots.gnuplot") << gnuplot_script; }
  const std::string command = "cd '" + out.string() + "' && gnuplot plots.gnuplot";
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0 && std::system(command.c_str()) == 0)
    std::printf("\nwrote CSV files and fig4_Q1.png fig4_sum.png fig5_energy.png rod_tension.png uniform_rods.png to %s\n",
                out.string().c_str());
  else
    std::printf("\nwrote CSV files and plots.gnuplot to %s (install gnuplot for the PNG plots)\n", out.string().c_str());
  return 0;
}

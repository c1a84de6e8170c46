// Paper 002 (Carvalho & Ceccarelli), §4, reproduced with the emitted kernels: all three cranks
// follow the cubic law (eq. 2) from 60° to 120° in 0.5 s and back in 0.5 s — the panels of
// Fig. 4a–h: crank angle, H position, rotation about Z, their rates and accelerations, and the
// crank torques split into the platform's share and the legs' share —, plus an asymmetric
// motion that tilts the platform. The platform's inertia is not in the paper: a thin uniform
// disc of radius r_p is assumed (I_xx = I_yy = m r_p²/4, I_zz = m r_p²/2).
//
//   reproduce_capaman OUTPUT_DIR
// writes symmetric.csv and asymmetric.csv, a gnuplot script and (when gnuplot is installed) a PNG
// of the panels for each, and the summary it prints also to OUTPUT_DIR/summary.txt;
// docs/reproduce.md describes every file and column.
#include <capaman/capaman.hpp>

#include <mechgen/trajectory.hpp>

#include "report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace capaman = mechgen::capaman;
using mechgen::Status;
using mechgen::reproduce::Report;

namespace {

constexpr double degree = M_PI / 180;

/// A crank motion: per leg, the cubic law out (t in [0, T/2]) and back (t in [T/2, T]).
struct Motion {
  double from[3], to[3];
  double period = 1.0;
  void at(double t, double a[3], double a_d[3], double a_dd[3]) const {
    for (int k = 0; k < 3; ++k) {
      const mechgen::CubicLaw<double> out{from[k], to[k], 0, period / 2};
      const mechgen::CubicLaw<double> back{to[k], from[k], period / 2, period};
      const mechgen::CubicSample<double> s = mechgen::cubic_law(t <= period / 2 ? out : back, t);
      a[k] = s.alpha, a_d[k] = s.alpha_d, a_dd[k] = s.alpha_dd;
    }
  }
};

struct Summary {
  double z_min = 1e9, z_max = -1e9, yaw_min = 1e9, yaw_max = -1e9, tilt_max = 0;
  double torque_peak[3] = {0, 0, 0}, platform_peak = 0, legs_peak = 0, worst_balance = 0, power_peak = 0;
  double legs_differ = 0;  ///< largest difference between legs 1 and 2 or 3 (crank angle [rad], torque [N m])
  bool legs_coincide() const { return legs_differ < 1e-12; }
};

Summary run(const capaman::Params<double>& p, const Motion& m, const std::filesystem::path& file) {
  std::ofstream csv(file);
  csv << "t [s],alpha1 [deg],alpha2 [deg],alpha3 [deg],x [mm],y [mm],z [mm],yaw [deg],pitch [deg],roll [deg],"
         "x_d [mm/s],y_d [mm/s],z_d [mm/s],yaw_d [deg/s],x_dd [mm/s^2],y_dd [mm/s^2],z_dd [mm/s^2],yaw_dd [deg/s^2],"
         "Q1 [N m],Q2 [N m],Q3 [N m],Q1_platform [N m],Q2_platform [N m],Q3_platform [N m],Q1_legs [N m],"
         "Q2_legs [N m],Q3_legs [N m],power [W],energy [J]\n";
  Summary s;
  const int steps = 1000;
  std::array<double, 9> pose{};
  bool have_pose = false;
  double previous_energy = 0, previous_power = 0;
  const double dt = m.period / steps;
  for (int i = 0; i <= steps; ++i) {
    const double t = i * dt;
    double a[3], a_d[3], a_dd[3];
    m.at(t, a, a_d, a_dd);
    // direct kinematics, warm-started from the previous sample as firmware does
    std::array<double, 9> next{};
    const Status fk = have_pose ? capaman::forward_kinematics(p, {a[0], a[1], a[2]}, pose, next)
                                : capaman::forward_kinematics(p, {a[0], a[1], a[2]}, next);
    if (fk != Status::ok) {
      std::fprintf(stderr, "reproduce: forward_kinematics failed (%s) at t = %g\n", mechgen::to_string(fk), t);
      std::exit(1);
    }
    pose = next;
    have_pose = true;
    std::array<double, 15> v_in{};
    std::array<double, 18> a_in{};
    for (int k = 0; k < 3; ++k) v_in[k] = a_in[k] = a[k], v_in[12 + k] = a_in[12 + k] = a_d[k], a_in[15 + k] = a_dd[k];
    for (int k = 0; k < 9; ++k) v_in[3 + k] = a_in[3 + k] = pose[k];
    std::array<double, 9> rates{}, accelerations{};
    std::array<double, 18> forces{};
    std::array<double, 2> TU{};
    if (capaman::forward_velocity(p, v_in, rates) != Status::ok ||
        capaman::forward_acceleration(p, a_in, accelerations) != Status::ok ||
        capaman::inverse_dynamics_joint(p, {a[0], a[1], a[2], a_d[0], a_d[1], a_d[2], a_dd[0], a_dd[1], a_dd[2]},
                                        forces) != Status::ok) {
      std::fprintf(stderr, "reproduce: a kernel failed at t = %g\n", t);
      std::exit(1);
    }
    std::array<double, 24> e_in{};
    for (int k = 0; k < 12; ++k) e_in[k] = v_in[k];
    for (int k = 0; k < 3; ++k) e_in[12 + k] = a_d[k];
    for (int k = 0; k < 9; ++k) e_in[15 + k] = rates[k];
    if (capaman::energy(p, e_in, TU) != Status::ok) std::exit(1);
    const double power = forces[0] * a_d[0] + forces[1] * a_d[1] + forces[2] * a_d[2];
    const double energy = TU[0] + TU[1];
    mechgen::reproduce::write_row(csv, {t, a[0] / degree, a[1] / degree, a[2] / degree, pose[0] * 1e3, pose[1] * 1e3,
                             pose[2] * 1e3, pose[3] / degree, pose[4] / degree, pose[5] / degree,
                             rates[0] * 1e3, rates[1] * 1e3, rates[2] * 1e3, rates[3] / degree,
                             accelerations[0] * 1e3, accelerations[1] * 1e3, accelerations[2] * 1e3,
                             accelerations[3] / degree, forces[0], forces[1], forces[2], forces[3], forces[4],
                             forces[5], forces[6], forces[7], forces[8], power, energy});
    // the legs move alike when their crank angles and torques agree to round-off
    for (int k = 1; k < 3; ++k)
      s.legs_differ = std::max({s.legs_differ, std::fabs(a[k] - a[0]), std::fabs(forces[k] - forces[0])});
    s.z_min = std::min(s.z_min, pose[2]), s.z_max = std::max(s.z_max, pose[2]);
    s.yaw_min = std::min(s.yaw_min, pose[3]), s.yaw_max = std::max(s.yaw_max, pose[3]);
    s.tilt_max = std::max(s.tilt_max, std::max(std::fabs(pose[4]), std::fabs(pose[5])));
    for (int k = 0; k < 3; ++k) s.torque_peak[k] = std::max(s.torque_peak[k], std::fabs(forces[k]));
    s.platform_peak = std::max(s.platform_peak, std::fabs(forces[3]));
    s.legs_peak = std::max(s.legs_peak, std::fabs(forces[6]));
    s.power_peak = std::max(s.power_peak, std::fabs(power));
    // energy balance: (E_k − E_{k−1}) against the trapezoidal integral of the power
    if (i > 0) s.worst_balance = std::max(s.worst_balance, std::fabs((energy - previous_energy) - 0.5 * dt * (power + previous_power)));
    previous_energy = energy;
    previous_power = power;
  }
  return s;
}

/// The panels of Fig. 4a-h for one motion, each scaled to its data; the program writes the
/// variables first (motion, note). Traces of one panel differ in colour, dash and marker, so that
/// traces that coincide (the three legs of the symmetric motion) stay visible.
const char* const gnuplot_script = R"gp(# Paper 002, Fig. 4a-h, from the emitted kernels (reproduce/capaman.cpp); the columns are
# described in docs/reproduce.md
set terminal pngcairo size 1100,1500 font ",9" noenhanced
set datafile separator ","
set grid
set key box opaque
set xlabel "time t [s]"
set linetype 11 lc rgb "#1f77b4" lw 2.5 dt 1 pt 6 ps 1.2
set linetype 12 lc rgb "#2ca02c" lw 1.5 dt 2 pt 8 ps 1.2
set linetype 13 lc rgb "#d62728" lw 1 dt 4 pt 4 ps 1.2
data = motion.".csv"
set output motion."_fig4.png"
set multiplot layout 5,2 title "CaPaMan, ".motion." motion (cubic law, eq. 2)".note."\nplatform inertia assumed: thin uniform disc of radius r_p (not given in the paper)"
# room above the traces for the key
set offsets 0, 0, graph 0.3, 0
# the panels whose traces may be zero to round-off are drawn on at least ±0.01 (near_zero), the
# others on their data's range (data_range)
near_zero = "set yrange [*<-0.01:0.01<*]"
data_range = "set yrange [*:*]"
set ylabel "crank angle [deg]"
plot data using 1:2 w lp lt 11 pi 97 t "α₁ (leg 1)", "" using 1:3 w lp lt 12 pi 89 t "α₂ (leg 2)", "" using 1:4 w lp lt 13 pi 83 t "α₃ (leg 3)"
set ylabel "rotation about Z [deg]"
plot data using 1:8 w l lt 11 t "platform rotation about Z (Fig. 4b)"
@near_zero
set ylabel "tilt [deg]"
plot data using 1:9 w lp lt 11 pi 97 t "pitch (about Y)", "" using 1:10 w lp lt 12 pi 89 t "roll (about X)"
@data_range
set ylabel "height of H, z [mm]"
plot data using 1:7 w l lt 11 t "z of H, the platform centre"
@near_zero
set ylabel "horizontal position of H [mm]"
plot data using 1:5 w lp lt 11 pi 97 t "x of H", "" using 1:6 w lp lt 12 pi 89 t "y of H"
@data_range
set ylabel "velocity of H [mm/s]"
plot data using 1:11 w lp lt 11 pi 97 t "dx/dt", "" using 1:12 w lp lt 12 pi 89 t "dy/dt", "" using 1:13 w lp lt 13 pi 83 t "dz/dt"
set ylabel "acceleration of H [mm/s²]"
plot data using 1:15 w lp lt 11 pi 97 t "d²x/dt²", "" using 1:16 w lp lt 12 pi 89 t "d²y/dt²", "" using 1:17 w lp lt 13 pi 83 t "d²z/dt²"
set ylabel "rotation rate about Z [deg/s]"
set y2label "rotation acceleration about Z [deg/s²]"
set y2tics
set key top left
plot data using 1:14 w l lt 11 t "rate (left axis)", "" using 1:18 w l lt 12 axes x1y2 t "acceleration (right axis)"
set key top right
unset y2tics
unset y2label
# no trace on the right axis from here on
set y2range [-1:1]
set ylabel "crank torque, leg 1 [N m]"
plot data using 1:19 w l lt 11 t "total Q₁", "" using 1:22 w l lt 12 t "platform's share", "" using 1:25 w l lt 13 t "legs' share"
set ylabel "crank torque [N m]"
plot data using 1:19 w lp lt 11 pi 97 t "Q₁ (leg 1)", "" using 1:20 w lp lt 12 pi 89 t "Q₂ (leg 2)", "" using 1:21 w lp lt 13 pi 83 t "Q₃ (leg 3)"
unset multiplot
)gp";

/// Writes MOTION.gnuplot (its variables, then the panels) and runs it when gnuplot is installed.
bool plot(const std::filesystem::path& out, const std::string& motion, const Summary& s) {
  const std::string note = s.legs_coincide() ? ": the three legs move alike, so their traces coincide" : "";
  std::ofstream(out / (motion + ".gnuplot")) << "motion = \"" << motion << "\"\nnote = \"" << note << "\"\n"
                                             << gnuplot_script;
  const std::string command = "cd '" + out.string() + "' && gnuplot " + motion + ".gnuplot";
  return std::system("command -v gnuplot >/dev/null 2>&1") == 0 && std::system(command.c_str()) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: reproduce_capaman OUTPUT_DIR\n");
    return 2;
  }
  const std::filesystem::path out = argv[1];
  std::filesystem::create_directories(out);
  Report report(out / "summary.txt");
  if (!report.ok()) return 1;
  const capaman::Params<double> p;
  report.say("Paper 002 (CaPaMan), §4, with the emitted kernels\n");
  report.say("data (§4): b %.0f mm, h %.0f mm, c %.0f mm, r_p = r_b %.1f mm, m %.3f kg, m_b = m_d %.3f kg, m_c %.3f kg\n",
             p.b * 1e3, p.h * 1e3, p.c * 1e3, p.r_p * 1e3, p.m, p.m_b, p.m_c);
  report.say("platform inertia assumed (not in the paper): thin uniform disc, I_xx = I_yy = m r_p²/4, I_zz = m r_p²/2\n\n");
  std::array<double, 9> pose{};
  for (const double angle : {60.0, 90.0}) {
    capaman::forward_kinematics(p, {angle * degree, angle * degree, angle * degree}, pose);
    report.say("all cranks at %3.0f°: H = (%.3f, %.3f, %.3f) mm, rotation about Z %.3f°\n", angle, pose[0] * 1e3,
               pose[1] * 1e3, pose[2] * 1e3, pose[3] / degree);
  }
  const Motion symmetric{{60 * degree, 60 * degree, 60 * degree}, {120 * degree, 120 * degree, 120 * degree}};
  const Motion asymmetric{{60 * degree, 75 * degree, 90 * degree}, {110 * degree, 80 * degree, 100 * degree}};
  report.say("\n%-11s %15s %14s %10s %26s %12s %12s %12s\n", "motion", "z [mm]", "yaw [deg]", "tilt [deg]",
             "peak |Q1| |Q2| |Q3| [N m]", "platform Q1", "legs Q1", "energy err");
  bool plotted = true;
  for (const auto& [name, motion] : {std::pair{"symmetric", symmetric}, std::pair{"asymmetric", asymmetric}}) {
    const Summary s = run(p, motion, out / (std::string(name) + ".csv"));
    report.say("%-11s %6.2f–%-7.2f %6.2f–%-6.2f %10.2f %8.4f %8.4f %8.4f %12.4f %12.4f %12.2e\n", name,
               s.z_min * 1e3, s.z_max * 1e3, s.yaw_min / degree, s.yaw_max / degree, s.tilt_max / degree,
               s.torque_peak[0], s.torque_peak[1], s.torque_peak[2], s.platform_peak, s.legs_peak,
               s.worst_balance / (s.power_peak * 1e-3));
    plotted = plot(out, name, s) && plotted;
  }
  report.say("(energy err: largest |ΔE − ∫P dt| per 1 ms step, relative to the peak power × step)\n");
  if (plotted)
    report.say("\nwrote symmetric.csv asymmetric.csv, summary.txt and symmetric_fig4.png asymmetric_fig4.png to %s\n",
               out.string().c_str());
  else
    report.say("\nwrote CSV files, summary.txt and symmetric.gnuplot asymmetric.gnuplot to %s (install gnuplot for the "
               "PNG plots)\n",
               out.string().c_str());
  return 0;
}

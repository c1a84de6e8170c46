// Paper 002 (Carvalho & Ceccarelli), §4, reproduced with the emitted kernels: all three cranks
// follow the cubic law (eq. 2) from 60° to 120° in 0.5 s and back in 0.5 s — the panels of
// Fig. 4a–h: crank angle, H position, rotation about Z, their rates and accelerations, and the
// crank torques split into the platform's share and the legs' share —, plus an asymmetric
// motion that tilts the platform. The platform's inertia is not in the paper: a thin uniform
// disc of radius r_p is assumed (I_xx = I_yy = m r_p²/4, I_zz = m r_p²/2).
//
//   reproduce_capaman OUTPUT_DIR
#include <capaman/capaman.hpp>

#include <mechgen/trajectory.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace capaman = mechgen::capaman;
using mechgen::Status;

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
};

Summary run(const capaman::Params<double>& p, const Motion& m, const std::filesystem::path& file) {
  std::ofstream csv(file);
  csv << "t,alpha1,alpha2,alpha3,x,y,z,yaw,pitch,roll,x_d,y_d,z_d,yaw_d,x_dd,y_dd,z_dd,yaw_dd,"
         "Q1,Q2,Q3,Q1_platform,Q2_platform,Q3_platform,Q1_legs,Q2_legs,Q3_legs,power,energy\n";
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
    char line[1024];
    int n = std::snprintf(line, sizeof line, "%.5f", t);
    const double values[] = {a[0] / degree, a[1] / degree, a[2] / degree, pose[0] * 1e3, pose[1] * 1e3,
                             pose[2] * 1e3, pose[3] / degree, pose[4] / degree, pose[5] / degree,
                             rates[0] * 1e3, rates[1] * 1e3, rates[2] * 1e3, rates[3] / degree,
                             accelerations[0] * 1e3, accelerations[1] * 1e3, accelerations[2] * 1e3,
                             accelerations[3] / degree, forces[0], forces[1], forces[2], forces[3], forces[4],
                             forces[5], forces[6], forces[7], forces[8], power, energy};
    for (double v : values) n += std::snprintf(line + n, sizeof line - static_cast<size_t>(n), ",%.9g", v);
    csv << line << '\n';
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

const char* const gnuplot_script = R"gp(# Paper 002, Fig. 4a-h, from the emitted kernels (reproduce/capaman.cpp)
set terminal pngcairo size 1000,1300 font ",9" noenhanced
set datafile separator ","
set key autotitle columnhead
set grid
set xlabel "t [s]"
note = "platform inertia assumed: thin uniform disc of radius r_p (not given in the paper)"
do for [motion in "symmetric asymmetric"] {
  set output motion."_fig4.png"
  set multiplot layout 4,2 title "CaPaMan, ".motion." motion (cubic law, eq. 2)\n".note
  set ylabel "crank angle [deg]"
  plot motion.".csv" using 1:2 w l t "alpha1", "" using 1:3 w l t "alpha2", "" using 1:4 w l t "alpha3"
  set ylabel "rotation [deg]"
  plot motion.".csv" using 1:8 w l t "yaw (about Z)", "" using 1:9 w l t "pitch", "" using 1:10 w l t "roll"
  set ylabel "H [mm]"
  plot motion.".csv" using 1:5 w l t "x", "" using 1:6 w l t "y", "" using 1:7 w l t "z"
  set ylabel "H rate [mm/s]"
  plot motion.".csv" using 1:11 w l t "x_d", "" using 1:12 w l t "y_d", "" using 1:13 w l t "z_d"
  set ylabel "H acceleration [mm/s^2]"
  plot motion.".csv" using 1:15 w l t "x_dd", "" using 1:16 w l t "y_dd", "" using 1:17 w l t "z_dd"
  set ylabel "yaw rate [deg/s]"
  set y2label "yaw acceleration [deg/s^2]"
  set y2tics
  plot motion.".csv" using 1:14 w l t "yaw_d", "" using 1:18 w l axes x1y2 t "yaw_dd (right)"
  unset y2tics
  unset y2label
  set ylabel "torque, leg 1 [N m]"
  plot motion.".csv" using 1:19 w l lw 2 t "total Q1", "" using 1:22 w l t "platform share", "" using 1:25 w l t "legs' share"
  set ylabel "total torque [N m]"
  plot motion.".csv" using 1:19 w l t "Q1", "" using 1:20 w l t "Q2", "" using 1:21 w l t "Q3"
  unset multiplot
}
)gp";

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: reproduce_capaman OUTPUT_DIR\n");
    return 2;
  }
  const std::filesystem::path out = argv[1];
  std::filesystem::create_directories(out);
  const capaman::Params<double> p;
  std::printf("Paper 002 (CaPaMan), §4, with the emitted kernels\n");
  std::printf("data (§4): b %.0f mm, h %.0f mm, c %.0f mm, r_p = r_b %.1f mm, m %.3f kg, m_b = m_d %.3f kg, m_c %.3f kg\n",
              p.b * 1e3, p.h * 1e3, p.c * 1e3, p.r_p * 1e3, p.m, p.m_b, p.m_c);
  std::printf("platform inertia assumed (not in the paper): thin uniform disc, I_xx = I_yy = m r_p²/4, I_zz = m r_p²/2\n\n");
  std::array<double, 9> pose{};
  for (const double angle : {60.0, 90.0}) {
    capaman::forward_kinematics(p, {angle * degree, angle * degree, angle * degree}, pose);
    std::printf("all cranks at %3.0f°: H = (%.3f, %.3f, %.3f) mm, rotation about Z %.3f°\n", angle, pose[0] * 1e3,
                pose[1] * 1e3, pose[2] * 1e3, pose[3] / degree);
  }
  const Motion symmetric{{60 * degree, 60 * degree, 60 * degree}, {120 * degree, 120 * degree, 120 * degree}};
  const Motion asymmetric{{60 * degree, 75 * degree, 90 * degree}, {110 * degree, 80 * degree, 100 * degree}};
  std::printf("\n%-11s %15s %14s %10s %26s %12s %12s %12s\n", "motion", "z [mm]", "yaw [deg]", "tilt [deg]",
              "peak |Q1| |Q2| |Q3| [N m]", "platform Q1", "legs Q1", "energy err");
  for (const auto& [name, motion] : {std::pair{"symmetric", symmetric}, std::pair{"asymmetric", asymmetric}}) {
    const Summary s = run(p, motion, out / (std::string(name) + ".csv"));
    std::printf("%-11s %6.2f–%-7.2f %6.2f–%-6.2f %10.2f %8.4f %8.4f %8.4f %12.4f %12.4f %12.2e\n", name,
                s.z_min * 1e3, s.z_max * 1e3, s.yaw_min / degree, s.yaw_max / degree, s.tilt_max / degree,
                s.torque_peak[0], s.torque_peak[1], s.torque_peak[2], s.platform_peak, s.legs_peak,
                s.worst_balance / (s.power_peak * 1e-3));
  }
  std::printf("(energy err: largest |ΔE − ∫P dt| per 1 ms step, relative to the peak power × step)\n");
  { std::ofstream(out / "plots.gnuplot") << gnuplot_script; }
  const std::string command = "cd '" + out.string() + "' && gnuplot plots.gnuplot";
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0 && std::system(command.c_str()) == 0)
    std::printf("\nwrote symmetric.csv asymmetric.csv and symmetric_fig4.png asymmetric_fig4.png to %s\n", out.string().c_str());
  else
    std::printf("\nwrote CSV files and plots.gnuplot to %s (install gnuplot for the PNG plots)\n", out.string().c_str());
  return 0;
}

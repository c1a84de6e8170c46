#include "job_report.hpp"

#include <cmath>
#include <cstdio>

namespace mechgen::gcode {

void Extreme::add(double value, double time, int line) {
  if (std::abs(value) > peak || count == 0) peak = std::abs(value), peak_value = value, peak_time = time, peak_line = line;
  sum_of_squares += value * value;
  ++count;
}

double Extreme::rms() const { return count ? std::sqrt(sum_of_squares / static_cast<double>(count)) : 0.0; }

void JobReport::add_failure(double time, int line, Status status) {
  ++failed;
  if (first_failures.size() < 5) first_failures.push_back({time, line, status});
}

namespace {

std::string format(const char* pattern, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

void write_table(std::ostream& out, const std::string& title, const std::vector<Extreme>& rows) {
  if (rows.empty()) return;
  char line[160];
  std::snprintf(line, sizeof line, "  %-22s %12s %10s %7s %12s\n", title.c_str(), "peak", "at t (s)", "line", "RMS");
  out << line;
  for (const Extreme& e : rows) {
    const std::string name = e.name + (e.unit.empty() ? "" : " (" + e.unit + ")");
    std::snprintf(line, sizeof line, "  %-22s %12.6g %10.4f %7d %12.6g\n", name.c_str(), e.peak_value, e.peak_time,
                  e.peak_line, e.rms());
    out << line;
  }
}

}  // namespace

void write_summary(std::ostream& out, const JobReport& r) {
  out << "mechgen gcode: " << r.job << " on " << r.model << ": " << r.lines << " lines, " << r.moves
      << " moves and stops, " << format("%.3f", r.duration) << " s of motion, " << r.samples << " samples at "
      << format("%g", r.rate) << " Hz\n";
  for (const std::string& s : r.settings) out << "  " << s << '\n';
  if (!r.warnings.empty()) {
    out << "  G-code lines ignored: " << r.warnings.size() << " (";
    for (size_t i = 0; i < r.warnings.size() && i < 3; ++i) out << (i ? "; " : "") << "line " << r.warnings[i];
    out << (r.warnings.size() > 3 ? "; ...)\n" : ")\n");
  }
  if (r.failed == 0) {
    out << "  every sample ok\n";
  } else {
    out << "  " << r.failed << " of " << r.samples << " samples not ok (their rows have no outputs), the first at";
    for (size_t i = 0; i < r.first_failures.size(); ++i) {
      const FailedSample& f = r.first_failures[i];
      out << (i ? ";" : "") << " line " << f.line << " (t " << format("%.4f", f.time) << " s, " << to_string(f.status) << ")";
    }
    out << '\n';
  }
  write_table(out, "actuator forces", r.forces);
  write_table(out, "actuator power", r.powers);
  write_table(out, "tensions", r.tensions);
  write_table(out, "motor torque", r.torques);
  write_table(out, "motor speed", r.speeds);
}

namespace {

/// A single-quoted gnuplot string.
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

}  // namespace

void write_plot_script(std::ostream& out, const JobReport& r, const std::string& csv, const std::string& png) {
  const std::string unit = r.forces.empty() || r.forces.front().unit.empty() ? "" : " (" + r.forces.front().unit + ")";
  out << "# written by mechgen gcode: the actuator forces of " << r.job << " over time\n"
      << "set terminal pngcairo size 1400,700 font 'Sans,11'\n"
      << "set output " << quoted(png) << '\n'
      << "set termoption noenhanced\n"  // names with underscores as they are
      << "set datafile separator ','\n"
      << "set title " << quoted(r.model + ": actuator forces along " + r.job + " (peaks labelled with their G-code line)") << '\n'
      << "set xlabel 'time t (s)'\nset ylabel " << quoted("actuator force" + unit) << '\n'
      << "set grid\nset key outside right top\n"
      << "set xrange [0:" << format("%.17g", r.duration) << "]\n"
      << "set offsets 0, 0, graph " << format("%.2f", 0.08 * static_cast<double>(r.forces.size() + 1)) << ", graph 0.05\n";
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
  for (size_t i = 0; i < r.forces.size(); ++i) {
    const Extreme& e = r.forces[i];
    // each label a line higher than the previous one (peaks of a symmetric machine are close),
    // on the side of its point that faces the middle of the plot
    const bool late = e.peak_time > 0.6 * r.duration;
    const double rise = (e.peak_value >= 0 ? 1.0 : -1.0) * (1.0 + 1.3 * static_cast<double>(i));
    out << "set label " << i + 1 << ' '
        << quoted(e.name + " peak " + format("%.4g", e.peak_value) + (e.unit.empty() ? "" : " " + e.unit) + " at t " + format("%.3f", e.peak_time) +
                  " s, G-code line " + std::to_string(e.peak_line))
        << " at " << format("%.17g", e.peak_time) << ',' << format("%.17g", e.peak_value) << (late ? " right" : " left")
        << " point pt 7 ps 1.5 lc rgb '" << colours[i % 6] << "' tc rgb '" << colours[i % 6] << "' offset "
        << (late ? "-1," : "1,") << format("%.1f", rise) << " front\n";
  }
  out << "plot ";
  for (size_t i = 0; i < r.forces.size(); ++i)
    out << (i ? ", \\\n     " : "") << quoted(csv) << " using 1:" << r.forces[i].column << " every ::1 with lines lw 1 lc rgb '"
        << colours[i % 6] << "' title " << quoted(r.forces[i].name);
  out << '\n';
}

}  // namespace mechgen::gcode

// What `mechgen gcode` reports about a job: peak and RMS of each output column with the time
// and the G-code line of the peak, the samples that failed, the summary text and the gnuplot
// script of the forces over time.
#pragma once

#include <mechgen/status.hpp>

#include <ostream>
#include <string>
#include <vector>

namespace mechgen::gcode {

/// The peak |value| (with its sign, time and G-code line) and the RMS of one quantity.
struct Extreme {
  std::string name, unit;
  int column = 0;  ///< 1-based column in the CSV (for the plot)
  double peak = 0, peak_value = 0, peak_time = 0;
  int peak_line = 0;
  double sum_of_squares = 0;
  long count = 0;
  void add(double value, double time, int line);
  double rms() const;
};

struct FailedSample {
  double time = 0;
  int line = 0;
  Status status = Status::ok;
};

struct JobReport {
  std::string model, job;
  int lines = 0, moves = 0;
  double duration = 0, rate = 0;
  long samples = 0;
  std::vector<std::string> settings;  ///< lines of "what was assumed": planner, frame, transmission
  std::vector<std::string> warnings;  ///< the G-code reader's
  std::vector<Extreme> forces, powers, tensions, torques, speeds;
  long failed = 0;
  std::vector<FailedSample> first_failures;  ///< the first few
  void add_failure(double time, int line, Status status);
};

void write_summary(std::ostream& out, const JobReport& report);

/// A gnuplot script that plots report.forces over time from `csv` into `png`, each force's peak
/// marked and labelled with its G-code line.
void write_plot_script(std::ostream& out, const JobReport& report, const std::string& csv, const std::string& png);

}  // namespace mechgen::gcode

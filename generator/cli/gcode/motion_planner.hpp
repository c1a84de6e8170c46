// The moves of a G-code program → a velocity profile, planned as 3D-printer firmware plans it:
// each move a trapezoid (constant acceleration, cruise, constant deceleration), the speed at
// each corner capped by junction deviation, and look-ahead over the whole program (a backward
// pass from the final stop, then a forward pass from the first). See docs/gcode.md.
#pragma once

#include "gcode_parser.hpp"

#include <array>
#include <limits>
#include <vector>

namespace mechgen::gcode {

struct PlannerSettings {
  /// mm: the corner's deviation δ from the path (Grbl, Marlin): the corner speed is
  /// v² = a δ sin(θ/2) / (1 − sin(θ/2)), θ the angle between the two moves' directions.
  double junction_deviation = 0.013;
  /// mm/s; when > 0 it replaces δ as Klipper does: δ = V² (√2 − 1) / a at each corner's a, so
  /// that every 90° corner is taken at V whatever the acceleration (klippy/toolhead.py).
  double square_corner_velocity = 0;
  double max_velocity = std::numeric_limits<double>::infinity();  ///< mm/s, caps every F
};

/// δ for Klipper's square_corner_velocity V at acceleration a: the δ whose 90° corner speed is V,
/// δ = V² (√2 − 1) / a (Klipper, klippy/toolhead.py).
double junction_deviation_for_square_corner(double square_corner_velocity, double acceleration);

/// The speed allowed at the corner from a move along `from` into one along `to` (unit vectors),
/// before the moves' own speed caps: 0 for a reversal, infinity for a straight continuation.
double junction_speed(const std::array<double, 3>& from, const std::array<double, 3>& to,
                      double acceleration, double junction_deviation);

/// One planned move: its trapezoid, or a stop.
struct Segment {
  int line = 0;
  std::array<double, 3> start{}, direction{};  ///< mm, unit vector
  double length = 0;                           ///< mm
  double acceleration = 0;                     ///< mm/s²
  double v_entry = 0, v_cruise = 0, v_exit = 0;     ///< mm/s
  double t_accel = 0, t_cruise = 0, t_decel = 0;   ///< s (a stop: its length is t_cruise)
  double t_start = 0;                              ///< s from the start of the program
  double duration() const { return t_accel + t_cruise + t_decel; }
};

struct Plan {
  std::vector<Segment> segments;
  double duration = 0;  ///< s
};

/// Plans the moves (starting and ending at rest; a stop brings the tool to rest).
Plan plan_motion(const std::vector<Move>& moves, const PlannerSettings& settings);

/// The tool point at one instant, in mm, mm/s, mm/s².
struct ToolState {
  std::array<double, 3> position{}, velocity{}, acceleration{};
  int line = 0;  ///< the G-code line of the move being executed
};

/// Walks a plan at increasing times (each query at a time ≥ the previous one).
class PlanSampler {
 public:
  explicit PlanSampler(const Plan& plan) : plan_(plan) {}
  ToolState at(double t);

 private:
  const Plan& plan_;
  size_t current_ = 0;
};

}  // namespace mechgen::gcode

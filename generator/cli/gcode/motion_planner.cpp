// The look-ahead trapezoid planner. The junction speed follows Grbl's planner.c and Marlin's
// module/planner.cpp (junction deviation), with the corner capped by both moves' accelerations as
// Klipper's klippy/toolhead.py (Move.calc_junction) does; the passes are Klipper's
// LookAheadQueue.flush (backward from a stop, forward with v² ≤ v_entry² + 2 a L).
#include "motion_planner.hpp"

#include <algorithm>
#include <cmath>

namespace mechgen::gcode {

double junction_deviation_for_square_corner(double square_corner_velocity, double acceleration) {
  return square_corner_velocity * square_corner_velocity * (std::sqrt(2.0) - 1.0) / acceleration;
}

double junction_speed(const std::array<double, 3>& from, const std::array<double, 3>& to,
                      double acceleration, double junction_deviation) {
  // θ here is the angle between the reversed first direction and the second one (Grbl's
  // junction_cos_theta): 180° for a straight line, 0° for a reversal
  const double cos_theta = -(from[0] * to[0] + from[1] * to[1] + from[2] * to[2]);
  if (cos_theta > 0.999999) return 0;                                        // reversal
  if (cos_theta < -0.999999) return std::numeric_limits<double>::infinity();  // straight on
  const double sin_half = std::sqrt(std::max(0.5 * (1.0 - cos_theta), 0.0));
  return std::sqrt(acceleration * junction_deviation * sin_half / (1.0 - sin_half));
}

namespace {

/// Fills in the trapezoid of a move with known entry and exit speeds (reachable ones).
void shape(Segment& s, double v_max) {
  const double a = s.acceleration;
  // the highest speed with which the move can still start at v_entry and end at v_exit
  const double peak = std::sqrt((2 * a * s.length + s.v_entry * s.v_entry + s.v_exit * s.v_exit) / 2);
  s.v_cruise = std::max({std::min(v_max, peak), s.v_entry, s.v_exit});
  const double d_accel = (s.v_cruise * s.v_cruise - s.v_entry * s.v_entry) / (2 * a);
  const double d_decel = (s.v_cruise * s.v_cruise - s.v_exit * s.v_exit) / (2 * a);
  s.t_accel = (s.v_cruise - s.v_entry) / a;
  s.t_decel = (s.v_cruise - s.v_exit) / a;
  s.t_cruise = std::max(s.length - d_accel - d_decel, 0.0) / s.v_cruise;
}

}  // namespace

Plan plan_motion(const std::vector<Move>& moves, const PlannerSettings& settings) {
  Plan plan;
  std::vector<double> v_max;  // per segment: its cruise cap
  std::vector<double> entry_cap;  // per segment: the junction's cap at its start
  for (const Move& m : moves) {
    Segment s;
    s.line = m.line;
    s.start = m.start;
    if (m.dwell > 0) {
      s.t_cruise = m.dwell;
      plan.segments.push_back(s);
      v_max.push_back(0);
      entry_cap.push_back(0);
      continue;
    }
    double length2 = 0;
    for (int k = 0; k < 3; ++k) length2 += (m.end[k] - m.start[k]) * (m.end[k] - m.start[k]);
    s.length = std::sqrt(length2);
    for (int k = 0; k < 3; ++k) s.direction[k] = (m.end[k] - m.start[k]) / s.length;
    s.acceleration = m.acceleration;
    const double cap = std::min(m.feed, settings.max_velocity);
    double junction = 0;  // after a stop or at the start: from rest
    if (!plan.segments.empty() && plan.segments.back().length > 0) {
      const Segment& p = plan.segments.back();
      const double a = std::min(p.acceleration, s.acceleration);
      const double deviation = settings.square_corner_velocity > 0
                                   ? junction_deviation_for_square_corner(settings.square_corner_velocity, a)
                                   : settings.junction_deviation;
      junction = junction_speed(p.direction, s.direction, a, deviation);
      junction = std::min({junction, cap, v_max.back()});
    }
    plan.segments.push_back(s);
    v_max.push_back(cap);
    entry_cap.push_back(junction);
  }
  const size_t n = plan.segments.size();
  // backward pass: each move's entry no faster than it can brake to the next entry
  std::vector<double> entry(n + 1, 0.0);  // entry[n]: the final stop
  for (size_t i = n; i-- > 0;) {
    const Segment& s = plan.segments[i];
    entry[i] = s.length > 0 ? std::min(entry_cap[i], std::sqrt(entry[i + 1] * entry[i + 1] + 2 * s.acceleration * s.length)) : 0;
  }
  // forward pass: each exit no faster than the move can accelerate to from its entry
  double t = 0;
  for (size_t i = 0; i < n; ++i) {
    Segment& s = plan.segments[i];
    if (s.length > 0) {
      s.v_entry = entry[i];
      s.v_exit = std::min(entry[i + 1], std::sqrt(s.v_entry * s.v_entry + 2 * s.acceleration * s.length));
      entry[i + 1] = s.v_exit;
      shape(s, v_max[i]);
    }
    s.t_start = t;
    t += s.duration();
  }
  plan.duration = t;
  return plan;
}

ToolState PlanSampler::at(double t) {
  const std::vector<Segment>& segments = plan_.segments;
  ToolState out;
  if (segments.empty()) return out;
  while (current_ + 1 < segments.size() && t >= segments[current_].t_start + segments[current_].duration()) ++current_;
  const Segment& s = segments[current_];
  const double tau = std::clamp(t - s.t_start, 0.0, s.duration());
  double distance = 0, speed = 0, accel = 0;
  if (s.length > 0) {
    const double a = s.acceleration;
    if (tau < s.t_accel) {
      speed = s.v_entry + a * tau, accel = a;
      distance = s.v_entry * tau + a * tau * tau / 2;
    } else if (tau < s.t_accel + s.t_cruise) {
      const double c = tau - s.t_accel;
      speed = s.v_cruise;
      distance = (s.v_entry + s.v_cruise) / 2 * s.t_accel + s.v_cruise * c;
    } else {
      const double d = std::min(tau - s.t_accel - s.t_cruise, s.t_decel);
      // the last instant of the last move is at rest
      const bool ended = tau >= s.duration() && current_ + 1 == segments.size();
      speed = s.v_cruise - a * d, accel = ended ? 0 : -a;
      distance = (s.v_entry + s.v_cruise) / 2 * s.t_accel + s.v_cruise * s.t_cruise + s.v_cruise * d - a * d * d / 2;
    }
    distance = std::min(distance, s.length);
  }
  for (int k = 0; k < 3; ++k) {
    out.position[k] = s.start[k] + s.direction[k] * distance;
    out.velocity[k] = s.direction[k] * speed;
    out.acceleration[k] = s.direction[k] * accel;
  }
  out.line = s.line;
  return out;
}

}  // namespace mechgen::gcode

// The G-code reader and the look-ahead planner of `mechgen gcode` against profiles computed by
// hand from v, a and L (trapezoid, triangle, a 90° corner by junction deviation and by Klipper's
// square corner velocity), and the reader's modal state (G90/G91, G92, F, M204, M201, G4).
#include "gcode/gcode_parser.hpp"
#include "gcode/motion_planner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

namespace {

using mechgen::gcode::Move;
using mechgen::gcode::Plan;
using mechgen::gcode::PlannerSettings;

Move move(std::array<double, 3> from, std::array<double, 3> to, double feed, double acceleration, int line = 1) {
  Move m;
  m.line = line;
  m.start = from;
  m.end = to;
  m.feed = feed;
  m.acceleration = acceleration;
  return m;
}

mechgen::gcode::Program read(const std::string& text, double acceleration = 1000) {
  std::istringstream in(text);
  mechgen::gcode::ParserSettings settings;
  settings.acceleration = acceleration;
  return mechgen::gcode::parse(in, "job.gcode", settings);
}

TEST(MotionPlanner, ASingleMoveIsATrapezoidFromRestToRest) {
  // L = 100 mm at v = 50 mm/s, a = 1000 mm/s²: 0.05 s and 1.25 mm to speed up, as long to stop,
  // 97.5 mm of cruise in 1.95 s; 2.05 s in all
  const double L = 100, v = 50, a = 1000;
  const Plan plan = plan_motion({move({0, 0, 0}, {L, 0, 0}, v, a)}, PlannerSettings{});
  ASSERT_EQ(plan.segments.size(), 1u);
  const auto& s = plan.segments[0];
  const double t_ramp = v / a, d_ramp = v * v / (2 * a), t_cruise = (L - 2 * d_ramp) / v;
  EXPECT_DOUBLE_EQ(s.v_entry, 0);
  EXPECT_DOUBLE_EQ(s.v_exit, 0);
  EXPECT_DOUBLE_EQ(s.v_cruise, v);
  EXPECT_NEAR(s.t_accel, t_ramp, 1e-15);
  EXPECT_NEAR(s.t_decel, t_ramp, 1e-15);
  EXPECT_NEAR(s.t_cruise, t_cruise, 1e-12);
  EXPECT_NEAR(plan.duration, 2.05, 1e-12);
  mechgen::gcode::PlanSampler at(plan);
  const auto ramp = at.at(0.025);  // half way up the ramp: a t²/2, a t, a
  EXPECT_NEAR(ramp.position[0], a * 0.025 * 0.025 / 2, 1e-12);
  EXPECT_NEAR(ramp.velocity[0], 25, 1e-12);
  EXPECT_NEAR(ramp.acceleration[0], a, 1e-12);
  const auto cruise = at.at(1.0);
  EXPECT_NEAR(cruise.position[0], d_ramp + v * (1.0 - t_ramp), 1e-12);
  EXPECT_NEAR(cruise.velocity[0], v, 1e-12);
  EXPECT_EQ(cruise.acceleration[0], 0);
  const auto braking = at.at(2.05 - 0.01);  // 0.01 s before the end: L − a t²/2, a t, −a
  EXPECT_NEAR(braking.position[0], L - a * 0.01 * 0.01 / 2, 1e-9);
  EXPECT_NEAR(braking.velocity[0], a * 0.01, 1e-9);
  EXPECT_NEAR(braking.acceleration[0], -a, 1e-12);
  const auto end = at.at(plan.duration);
  EXPECT_NEAR(end.position[0], L, 1e-9);
  EXPECT_NEAR(end.velocity[0], 0, 1e-9);
}

TEST(MotionPlanner, AMoveTooShortToCruiseIsATriangleWithPeakSqrtAL) {
  // L = 1 mm, a = 1000 mm/s² asked for 50 mm/s: half the move to speed up, v_peak² = 2 a (L/2)
  const double L = 1, a = 1000;
  const Plan plan = plan_motion({move({0, 0, 0}, {0, 0, L}, 50, a)}, PlannerSettings{});
  const auto& s = plan.segments.at(0);
  EXPECT_NEAR(s.v_cruise, std::sqrt(a * L), 1e-12);  // 31.62 mm/s < 50
  EXPECT_NEAR(s.t_cruise, 0, 1e-12);
  EXPECT_NEAR(plan.duration, 2 * std::sqrt(L / a), 1e-12);
  mechgen::gcode::PlanSampler at(plan);
  EXPECT_NEAR(at.at(std::sqrt(L / a)).position[2], L / 2, 1e-9);
}

TEST(MotionPlanner, ARightAngleCornerIsTakenAtTheJunctionDeviationSpeed) {
  // θ between the reversed first direction and the second is 90°: v² = a δ sin 45° / (1 − sin 45°)
  const double a = 1000, delta = 0.05, v = 100;
  PlannerSettings settings;
  settings.junction_deviation = delta;
  const Plan plan = plan_motion({move({0, 0, 0}, {50, 0, 0}, v, a), move({50, 0, 0}, {50, 50, 0}, v, a, 2)}, settings);
  const double s45 = std::sqrt(2.0) / 2;
  const double corner = std::sqrt(a * delta * s45 / (1 - s45));  // 8.74 mm/s
  ASSERT_EQ(plan.segments.size(), 2u);
  EXPECT_NEAR(plan.segments[0].v_exit, corner, 1e-12);
  EXPECT_NEAR(plan.segments[1].v_entry, corner, 1e-12);
  // each leg: from rest (or the corner) up to 100 mm/s and down again
  const double leg = (v - corner) / a + v / a + (50 - (v * v - corner * corner) / (2 * a) - v * v / (2 * a)) / v;
  EXPECT_NEAR(plan.duration, 2 * leg, 1e-12);
  mechgen::gcode::PlanSampler at(plan);
  const auto at_corner = at.at(plan.segments[1].t_start);
  EXPECT_NEAR(at_corner.position[0], 50, 1e-9);
  EXPECT_NEAR(at_corner.velocity[1], corner, 1e-9);
  EXPECT_EQ(at_corner.line, 2);
}

TEST(MotionPlanner, SquareCornerVelocityTakesEveryRightAngleAtThatSpeed) {
  PlannerSettings settings;
  settings.square_corner_velocity = 5;
  for (double a : {500.0, 3000.0}) {
    const Plan plan = plan_motion({move({0, 0, 0}, {50, 0, 0}, 100, a), move({50, 0, 0}, {50, 0, 50}, 100, a)}, settings);
    EXPECT_NEAR(plan.segments[0].v_exit, 5, 1e-12) << a;
  }
}

TEST(MotionPlanner, StraightOnKeepsTheSpeedAndAReversalStops) {
  // ten collinear 1 mm moves plan as one 10 mm move (look-ahead through all of them)
  std::vector<Move> pieces;
  for (int i = 0; i < 10; ++i) pieces.push_back(move({double(i), 0, 0}, {double(i + 1), 0, 0}, 50, 1000));
  const Plan pieced = plan_motion(pieces, PlannerSettings{});
  const Plan whole = plan_motion({move({0, 0, 0}, {10, 0, 0}, 50, 1000)}, PlannerSettings{});
  EXPECT_NEAR(pieced.duration, whole.duration, 1e-12);
  // 0.05 s up to 50 mm/s (1.25 mm), 7.5 mm of cruise, 0.05 s down
  EXPECT_NEAR(whole.duration, 0.1 + 7.5 / 50, 1e-12);
  const Plan back = plan_motion({move({0, 0, 0}, {10, 0, 0}, 50, 1000), move({10, 0, 0}, {0, 0, 0}, 50, 1000)}, PlannerSettings{});
  EXPECT_EQ(back.segments[0].v_exit, 0);
  EXPECT_NEAR(back.duration, 2 * whole.duration, 1e-12);
}

TEST(MotionPlanner, AFasterSecondMoveIsEnteredAtTheFirstMovesSpeed) {
  // straight on from a 20 mm/s move into a 60 mm/s one: the junction is capped by the slower
  const Plan plan = plan_motion({move({0, 0, 0}, {20, 0, 0}, 20, 1000), move({20, 0, 0}, {80, 0, 0}, 60, 1000)}, PlannerSettings{});
  EXPECT_NEAR(plan.segments[0].v_exit, 20, 1e-12);
  EXPECT_NEAR(plan.segments[1].v_cruise, 60, 1e-12);
}

TEST(GcodeReader, ModalCoordinatesFeedAndSetPosition) {
  const auto program = read(
      "; a comment\n"
      "G21\nG90\nG1 X10 Y5 F1200 ; 20 mm/s\n"
      "G91\nG1 X1 Z2\n"
      "G92 X0 Y0 (the tool is now the origin)\n"
      "G90\nG0 X3\n"
      "N12 G1 Y4 F600*57\n");
  ASSERT_EQ(program.moves.size(), 4u);
  EXPECT_EQ(program.moves[0].line, 4);
  EXPECT_DOUBLE_EQ(program.moves[0].feed, 20);
  EXPECT_EQ(program.moves[0].end, (std::array<double, 3>{10, 5, 0}));
  EXPECT_EQ(program.moves[1].end, (std::array<double, 3>{11, 5, 2}));
  EXPECT_EQ(program.moves[2].start, (std::array<double, 3>{0, 0, 2}));  // after G92 X0 Y0
  EXPECT_EQ(program.moves[2].end, (std::array<double, 3>{3, 0, 2}));
  EXPECT_EQ(program.moves[3].end, (std::array<double, 3>{3, 4, 2}));
  EXPECT_DOUBLE_EQ(program.moves[3].feed, 10);
  EXPECT_EQ(program.moves[3].line, 10);
  EXPECT_TRUE(program.warnings.empty());
}

TEST(GcodeReader, AccelerationLimitsDwellsAndRetractions) {
  const auto program = read(
      "M204 P1500 T4000\n"
      "G1 X10 E1 F3000\n"          // printing: P
      "G0 X20\n"                   // travel: T
      "M201 X1000\n"
      "G0 X30 Y10\n"               // along (1, 1)/√2: X caps a at 1000 √2
      "G1 E0.2 F1200\n"            // extruder only: 0.8 mm at 20 mm/s is a 0.04 s stop
      "G4 P250\n"
      "G4 S1.5\n"
      "G28\n");
  ASSERT_EQ(program.moves.size(), 6u);
  EXPECT_DOUBLE_EQ(program.moves[0].acceleration, 1500);
  EXPECT_DOUBLE_EQ(program.moves[1].acceleration, 4000);
  EXPECT_NEAR(program.moves[2].acceleration, 1000 * std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(program.moves[3].dwell, 0.8 / 20, 1e-15);
  EXPECT_DOUBLE_EQ(program.moves[4].dwell, 0.25);
  EXPECT_DOUBLE_EQ(program.moves[5].dwell, 1.5);
  ASSERT_EQ(program.warnings.size(), 1u);
  EXPECT_NE(program.warnings[0].find("9: G28 ignored"), std::string::npos) << program.warnings[0];
}

TEST(GcodeReader, MalformedLinesNameTheirLine) {
  for (const auto& [text, message] : std::vector<std::pair<std::string, std::string>>{
           {"G1 X1\nG1 Xabc\n", "job.gcode:2: X needs a number, got 'abc'"},
           {"G2 X1 Y1 I1 J0\n", "job.gcode:1: arcs (G2/G3) are not supported"},
           {"\n\nG20\n", "job.gcode:3: G20 (inches) is not supported"},
           {"G1 X1 F0\n", "job.gcode:1: F must be positive"},
           {"M204 S-5\n", "job.gcode:1: M204 S must be positive"}}) {
    try {
      read(text);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const mechgen::gcode::GcodeError& error) {
      EXPECT_EQ(std::string(error.what()), message);
    }
  }
}

}  // namespace

// G-code → straight moves of the tool point, as a 3D printer's firmware reads it: G0/G1 with
// G90/G91 (and M82/M83 for E), G92, F, G4 dwells, M204 (S, P, T) and M201 (X, Y, Z) limits.
// Units are the G-code's: mm, mm/s (F is read in mm/min), mm/s². See docs/gcode.md.
#pragma once

#include <array>
#include <istream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace mechgen::gcode {

/// One straight move of the tool point, or a stop (dwell > 0: start == end).
struct Move {
  int line = 0;                          ///< 1-based line of the G-code file
  std::array<double, 3> start{}, end{};  ///< mm, in the G-code's (bed) frame
  double feed = 0;                       ///< mm/s requested (F / 60)
  double acceleration = 0;               ///< mm/s² allowed along the move (M204, M201)
  double dwell = 0;                      ///< s; a stop of that length at `start`
};

/// What the G-code does not set itself: the firmware's defaults.
struct ParserSettings {
  double feed = 50;           ///< mm/s until the first F
  double acceleration = 3000; ///< mm/s² for printing and travel moves until an M204
  std::array<double, 3> axis_acceleration{std::numeric_limits<double>::infinity(),
                                          std::numeric_limits<double>::infinity(),
                                          std::numeric_limits<double>::infinity()};  ///< mm/s², M201
  std::array<double, 3> start{};  ///< mm: where the tool is before the first line
};

struct Program {
  std::vector<Move> moves;            ///< in file order; zero-length moves are dropped
  std::vector<std::string> warnings;  ///< "LINE: what was ignored" (unknown codes, G28, ...)
  int lines = 0;                      ///< lines read
};

/// A malformed line: "NAME:LINE: what" (a number that is not one, G20, an arc).
struct GcodeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Reads a whole G-code file (`name` is used in messages only).
Program parse(std::istream& in, const std::string& name, const ParserSettings& settings);

}  // namespace mechgen::gcode

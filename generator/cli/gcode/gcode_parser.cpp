// The G-code reader: one line at a time, modal state as Marlin keeps it (Marlin's
// gcode/motion/G0_G1.cpp, G92.cpp, config/M200-M205.cpp): G90/G91 switch X Y Z and E,
// M82/M83 switch E only; M204 S sets the printing and the travel acceleration, P the
// printing, T the travel one; M201 caps each Cartesian axis.
#include "gcode_parser.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

namespace mechgen::gcode {

namespace {

struct Word {
  char letter;
  double value;
  std::string text;  ///< the number as written (for G and M codes)
};

/// The line without comments (`;` to the end, `( … )`) and without a checksum (`*NN`).
std::string strip_comments(const std::string& line) {
  std::string out;
  bool in_paren = false;
  for (char c : line) {
    if (in_paren) {
      in_paren = c != ')';
      continue;
    }
    if (c == ';' || c == '*') break;
    if (c == '(') in_paren = true;
    else out += c;
  }
  return out;
}

std::vector<Word> words_of(const std::string& text, const std::string& where) {
  std::vector<Word> words;
  size_t i = 0;
  while (i < text.size()) {
    if (std::isspace(static_cast<unsigned char>(text[i]))) {
      ++i;
      continue;
    }
    const char letter = static_cast<char>(std::toupper(static_cast<unsigned char>(text[i])));
    if (!std::isalpha(static_cast<unsigned char>(letter)))
      throw GcodeError(where + ": expected a letter, got '" + std::string(1, text[i]) + "'");
    size_t j = ++i;  // a number: digits, sign and point (G-code has no exponents)
    while (j < text.size() && (std::isdigit(static_cast<unsigned char>(text[j])) || text[j] == '.' ||
                               text[j] == '-' || text[j] == '+'))
      ++j;
    const std::string number = text.substr(i, j - i);
    char* end = nullptr;
    const double value = std::strtod(number.c_str(), &end);
    if (number.empty() || *end != '\0' || !std::isfinite(value)) {
      size_t token_end = i;
      while (token_end < text.size() && !std::isspace(static_cast<unsigned char>(text[token_end]))) ++token_end;
      throw GcodeError(where + ": " + std::string(1, letter) + " needs a number, got '" + text.substr(i, token_end - i) + "'");
    }
    words.push_back({letter, value, number});
    i = j;
  }
  return words;
}

const Word* find(const std::vector<Word>& words, char letter) {
  for (const Word& w : words)
    if (w.letter == letter) return &w;
  return nullptr;
}

/// The modal state of the reader between lines.
struct State {
  std::array<double, 3> position{};
  double e = 0;
  bool relative = false, relative_e = false;
  double feed = 0, print_acceleration = 0, travel_acceleration = 0;
  std::array<double, 3> axis_acceleration{};
};

/// The acceleration along `direction` (a unit vector) that keeps every axis within its M201 cap.
double capped_acceleration(double acceleration, const std::array<double, 3>& axis_cap,
                           const std::array<double, 3>& direction) {
  for (int k = 0; k < 3; ++k)
    if (std::abs(direction[k]) > 1e-12) acceleration = std::min(acceleration, axis_cap[k] / std::abs(direction[k]));
  return acceleration;
}

void linear_move(State& s, const std::vector<Word>& words, int line, Program& program) {
  if (const Word* f = find(words, 'F')) {
    if (f->value <= 0) throw GcodeError(std::to_string(line) + ": F must be positive");
    s.feed = f->value / 60.0;  // mm/min → mm/s
  }
  std::array<double, 3> target = s.position;
  const char axes[3] = {'X', 'Y', 'Z'};
  for (int k = 0; k < 3; ++k)
    if (const Word* w = find(words, axes[k])) target[k] = s.relative ? s.position[k] + w->value : w->value;
  double e_change = 0;
  if (const Word* e = find(words, 'E')) {
    e_change = s.relative_e ? e->value : e->value - s.e;
    s.e = s.relative_e ? s.e + e->value : e->value;
  }
  std::array<double, 3> step{};
  double length2 = 0;
  for (int k = 0; k < 3; ++k) step[k] = target[k] - s.position[k], length2 += step[k] * step[k];
  const double length = std::sqrt(length2);
  Move m;
  m.line = line;
  m.start = s.position;
  m.end = target;
  m.feed = s.feed;
  if (length < 1e-9) {
    // an extruder-only move (a retraction): the tool point stands still while the filament
    // moves |ΔE| at F, so it is a stop of that length
    if (e_change != 0) {
      m.end = m.start;
      m.dwell = std::abs(e_change) / s.feed;
      program.moves.push_back(m);
    }
    return;
  }
  std::array<double, 3> direction{};
  for (int k = 0; k < 3; ++k) direction[k] = step[k] / length;
  const double acceleration = e_change > 0 ? s.print_acceleration : s.travel_acceleration;
  m.acceleration = capped_acceleration(acceleration, s.axis_acceleration, direction);
  s.position = target;
  program.moves.push_back(m);
}

void dwell(const State& s, const std::vector<Word>& words, int line, Program& program) {
  double seconds = 0;
  if (const Word* p = find(words, 'P')) seconds = p->value / 1000.0;  // P in ms (Marlin)
  if (const Word* w = find(words, 'S')) seconds = w->value;           // S in s
  if (seconds < 0) throw GcodeError(std::to_string(line) + ": G4 needs a time ≥ 0");
  if (seconds == 0) return;
  Move m;
  m.line = line;
  m.start = m.end = s.position;
  m.feed = s.feed;
  m.dwell = seconds;
  program.moves.push_back(m);
}

void set_position(State& s, const std::vector<Word>& words) {
  const char axes[3] = {'X', 'Y', 'Z'};
  const bool any = find(words, 'X') || find(words, 'Y') || find(words, 'Z') || find(words, 'E');
  for (int k = 0; k < 3; ++k)
    if (const Word* w = find(words, axes[k])) s.position[k] = w->value;
    else if (!any) s.position[k] = 0;
  if (const Word* e = find(words, 'E')) s.e = e->value;
  else if (!any) s.e = 0;
}

void acceleration_limits(State& s, const std::vector<Word>& words, int code, int line) {
  auto positive = [&](const Word& w) {
    if (w.value <= 0) throw GcodeError(std::to_string(line) + ": M" + std::to_string(code) + " " + w.letter + " must be positive");
    return w.value;
  };
  if (code == 204) {
    if (const Word* w = find(words, 'S')) s.print_acceleration = s.travel_acceleration = positive(*w);
    if (const Word* w = find(words, 'P')) s.print_acceleration = positive(*w);
    if (const Word* w = find(words, 'T')) s.travel_acceleration = positive(*w);
  } else {  // M201: per axis
    const char axes[3] = {'X', 'Y', 'Z'};
    for (int k = 0; k < 3; ++k)
      if (const Word* w = find(words, axes[k])) s.axis_acceleration[k] = positive(*w);
  }
}

/// Executes one line's command; returns false for a G code it does not know (a warning).
bool execute(State& s, const std::vector<Word>& words, int line, Program& program) {
  const Word& command = words.front();
  const std::string at = std::to_string(line);
  if (command.letter == 'G') {
    const std::string& g = command.text;
    if (g == "0" || g == "1" || g == "00" || g == "01") linear_move(s, words, line, program);
    else if (g == "4" || g == "04") dwell(s, words, line, program);
    else if (g == "90") s.relative = s.relative_e = false;
    else if (g == "91") s.relative = s.relative_e = true;
    else if (g == "92") set_position(s, words);
    else if (g == "21") {}  // millimetres: the only unit there is here
    else if (g == "20") throw GcodeError(at + ": G20 (inches) is not supported");
    else if (g == "2" || g == "3" || g == "02" || g == "03") throw GcodeError(at + ": arcs (G2/G3) are not supported");
    else return false;
    return true;
  }
  if (command.letter == 'M') {
    const int code = static_cast<int>(command.value);
    if (code == 82) s.relative_e = false;
    else if (code == 83) s.relative_e = true;
    else if (code == 201 || code == 204) acceleration_limits(s, words, code, line);
    return true;  // other M codes (temperatures, fans, motors off) do not move the tool
  }
  if (command.letter == 'T') return true;  // tool change: same tool point here
  // a line that starts with a coordinate repeats the last motion mode; firmware like Marlin
  // does not, and neither does this reader
  return false;
}

}  // namespace

Program parse(std::istream& in, const std::string& name, const ParserSettings& settings) {
  Program program;
  State s;
  s.position = settings.start;
  s.feed = settings.feed;
  s.print_acceleration = s.travel_acceleration = settings.acceleration;
  s.axis_acceleration = settings.axis_acceleration;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    program.lines = line;
    const std::string where = name + ":" + std::to_string(line);
    std::vector<Word> words = words_of(strip_comments(text), where);
    if (!words.empty() && words.front().letter == 'N') words.erase(words.begin());  // line number
    if (words.empty()) continue;
    try {
      if (!execute(s, words, line, program))
        program.warnings.push_back(std::to_string(line) + ": " + words.front().letter + words.front().text +
                                   " ignored (the tool stays where it is)");
    } catch (const GcodeError& error) {
      throw GcodeError(name + ":" + error.what());
    }
  }
  return program;
}

}  // namespace mechgen::gcode

#include "cli.hpp"

#include <cerrno>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace mechgen::cli {

std::string option_value(const std::vector<std::string>& args, std::size_t& i) {
  if (i + 1 >= args.size()) throw UsageError(args[i] + " needs a value");
  return args[++i];
}

namespace {

/// Whether the whole text is one number as strtod reads it (no blank, no trailing "x").
bool parses_as_number(const std::string& text, double& value) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text.front()))) return false;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return *end == '\0';
}

}  // namespace

long long integer_value(const std::string& option, const std::string& text, long long min, long long max) {
  double real = 0;
  if (!parses_as_number(text, real)) throw UsageError(option + ": not a number: '" + text + "'");
  errno = 0;
  char* end = nullptr;
  const long long value = std::strtoll(text.c_str(), &end, 10);
  if (*end != '\0' || errno == ERANGE) throw UsageError(option + ": not a whole number: '" + text + "'");
  if (value < min || value > max)
    throw UsageError(option + " must be from " + std::to_string(min) + " to " + std::to_string(max) + ", got " + text);
  return value;
}

double real_value(const std::string& option, const std::string& text) {
  double value = 0;
  if (!parses_as_number(text, value)) throw UsageError(option + ": not a number: '" + text + "'");
  if (!std::isfinite(value)) throw UsageError(option + ": not a finite number: '" + text + "'");
  return value;
}

double positive_value(const std::string& option, const std::string& text) {
  const double value = real_value(option, text);
  if (!(value > 0)) throw UsageError(option + " must be positive, got " + text);
  return value;
}

std::string csv_number(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) {
    const auto first = field.find_first_not_of(" \t\r");
    const auto last = field.find_last_not_of(" \t\r");
    fields.push_back(first == std::string::npos ? "" : field.substr(first, last - first + 1));
  }
  if (!line.empty() && line.back() == ',') fields.push_back("");
  return fields;
}

std::vector<std::string> split_names(const std::string& text) {
  std::vector<std::string> names;
  std::string name;
  std::istringstream in(text);
  while (std::getline(in, name, ','))
    if (!name.empty()) names.push_back(name);
  return names;
}

}  // namespace mechgen::cli

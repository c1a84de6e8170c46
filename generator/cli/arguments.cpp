#include "cli.hpp"

#include <cerrno>
#include <cstdlib>

namespace mechgen::cli {

std::string option_value(const std::vector<std::string>& args, std::size_t& i) {
  if (i + 1 >= args.size()) throw UsageError(args[i] + " needs a value");
  return args[++i];
}

long long integer_value(const std::string& option, const std::string& text, long long min, long long max) {
  errno = 0;
  char* end = nullptr;
  const long long value = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE)
    throw UsageError(option + ": not a whole number: '" + text + "'");
  if (value < min || value > max)
    throw UsageError(option + " must be from " + std::to_string(min) + " to " + std::to_string(max) + ", got " + text);
  return value;
}

}  // namespace mechgen::cli

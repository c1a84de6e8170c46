#include "model/hash.hpp"

#include <cstdio>

namespace mechgen {

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t hash = 1469598103934665603ULL;
  for (unsigned char c : bytes) hash = (hash ^ c) * 1099511628211ULL;
  return hash;
}

std::string content_hash(std::string_view bytes) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(fnv1a64(bytes)));
  return buffer;
}

// MECHGEN_VERSION comes from project(mechgen VERSION ...) in CMakeLists.txt.
const char* generator_version() { return MECHGEN_VERSION; }

}  // namespace mechgen

// The one text hash of the generator: FNV-1a 64. It names a model file's version in every
// generated header (content_hash) and keys the optimiser's structural hashes, so that both
// are the same on every platform and in every run.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace mechgen {

/// FNV-1a 64 of the bytes.
std::uint64_t fnv1a64(std::string_view bytes);

/// fnv1a64 of a model file's bytes as 16 lower-case hex digits, as generated files record it.
std::string content_hash(std::string_view bytes);

/// The generator's version (the CMake project's), as recorded in generated files.
const char* generator_version();

}  // namespace mechgen

// Positions of named inputs and outputs in a kernel's arrays, found at compile time from the
// `<kernel>_input_names` / `<kernel>_output_names` the emitted headers declare, so that every
// variant of a benchmark unpacks the same array the same way the emitted kernel does, and a
// reordering in generated/ becomes a compile error instead of a silent mismatch.
#pragma once

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string_view>
#include <type_traits>

namespace bench {

/// Index of `name` in `names`; used in a constant expression, a missing name fails to compile.
template <std::size_t N>
constexpr std::size_t index_of(const char* const (&names)[N], std::string_view name) {
  for (std::size_t i = 0; i < N; ++i)
    if (std::string_view(names[i]) == name) return i;
  throw std::invalid_argument("no such name in the kernel's input or output names");
}

}  // namespace bench

/// Position of a name in a kernel's array, always evaluated at compile time (a template argument),
/// so that no variant pays for a look-up at run time.
#define IDX(names, a) (std::integral_constant<std::size_t, ::bench::index_of(names, a)>::value)
/// Three positions at once, as a std::array<std::size_t, 3>.
#define IDX3(names, a, b, c) (std::array<std::size_t, 3>{IDX(names, a), IDX(names, b), IDX(names, c)})

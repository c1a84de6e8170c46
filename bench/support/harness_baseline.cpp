// The harness's own cost per call: the batch loop, the DoNotOptimize barrier on a 64-byte
// context, loading 9 inputs and storing 6 outputs, the status count — around an empty kernel
// (outputs = the first inputs). The report subtracts nothing; it prints this for scale.
#include "support/harness.hpp"

#include <array>
#include <vector>

namespace bench {
namespace {

struct Context {
  double values[8] = {1, 2, 3, 4, 5, 6, 7, 8};  // the size of a model's Params<double>
};

const bool registered = [] {
  add_benchmark("harness", "copy", "double", "9 inputs to 6 outputs, no arithmetic", [](benchmark::State& state) {
    std::vector<std::array<double, 9>> in(batch_size);
    std::vector<std::array<double, 6>> expected(batch_size);
    for (std::size_t i = 0; i < batch_size; ++i)
      for (std::size_t j = 0; j < 9; ++j) {
        in[i][j] = static_cast<double>(i) + 0.1 * static_cast<double>(j);
        if (j < 6) expected[i][j] = in[i][j];
      }
    time_batch<double>(state, Context{}, in, expected, 0.0,
                       [](const Context&, const std::array<double, 9>& a, std::array<double, 6>& b) {
                         for (std::size_t j = 0; j < 6; ++j) b[j] = a[j];
                         return true;
                       });
  });
  return true;
}();

}  // namespace
}  // namespace bench

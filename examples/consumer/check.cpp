// No generated header in here: a model edit must not recompile this file (tests/consumer.cmake).
#include "check.hpp"

#include <cmath>
#include <cstdio>

bool close(double got, double want, const char* what) {
  const bool ok = std::fabs(got - want) <= 1e-12;
  std::printf("%s: %.17g (expected %.17g)%s\n", what, got, want, ok ? "" : "  MISMATCH");
  return ok;
}

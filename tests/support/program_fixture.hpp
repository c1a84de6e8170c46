// A small optimiser fixture for the tests of the compile stage: parameters a, b (spelled p.a,
// p.b) and inputs x, y (read from in[0], in[1]), and the optimised Program of outputs over them.
#pragma once

#include "compile/optimiser.hpp"

#include <vector>

namespace mechgen::testing {

struct ProgramFixture {
  GiNaC::symbol a{"a"}, b{"b"}, x{"x"}, y{"y"};
  std::vector<mechgen::Leaf> leaves{{a, "p.a", true, "", 0}, {b, "p.b", true, "", 0},
                                    {x, "x", false, "in", 0}, {y, "y", false, "in", 1}};
  mechgen::Program program(const std::vector<GiNaC::ex>& outputs) const {
    mechgen::Kernel k;
    for (const GiNaC::ex& e : outputs) k.outputs.push_back({"out", e, ""});
    return mechgen::optimise(k, leaves);
  }
  /// The same with an intermediate `s` bound first (which GiNaC does not see through).
  mechgen::Program program_with(const GiNaC::symbol& s, const GiNaC::ex& value, const std::vector<GiNaC::ex>& outputs) const {
    mechgen::Kernel k;
    k.bindings.push_back({s, value, nullptr});
    for (const GiNaC::ex& e : outputs) k.outputs.push_back({"out", e, ""});
    return mechgen::optimise(k, leaves);
  }
};

}  // namespace mechgen::testing

// split_at_parameters (generator/compile/parameter_split.hpp): the prepare program and the
// kernel together compute what the original program computes, bit for bit; the kernel reads no
// parameter and repeats none of the parameter-only work; the checks on parameters alone move
// to the preparation, and what was known of a prepared value's sign stays known.
#include "compile/optimiser.hpp"
#include "compile/parameter_split.hpp"
#include "emit/program_printer.hpp"
#include "../support/program_fixture.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace {

using GiNaC::ex;
using GiNaC::symbol;

using Fixture = mechgen::testing::ProgramFixture;

std::string printed(const mechgen::Program& program, const std::vector<std::string>& arrays, bool parameters) {
  mechgen::Printer out;
  mechgen::ProgramPrinter printer(out, program);
  printer.declare_arrays(arrays, parameters);
  printer.print("out");
  return out.text();
}

bool same_bits(double u, double v) { return std::memcmp(&u, &v, sizeof u) == 0; }

/// Evaluates the split: the preparation from the parameters, then the kernel from the
/// parameters' slots (unread), the inputs and the prepared values.
std::vector<double> evaluate_split(const mechgen::ParameterSplit& split, const std::vector<double>& leaf_values) {
  std::vector<double> kernel_leaves = leaf_values;
  const std::vector<double> prepared = split.prepare.evaluate(leaf_values);
  for (size_t i = 0; i < prepared.size(); ++i) kernel_leaves.push_back(prepared[i]);
  return split.kernel.evaluate(kernel_leaves);
}

std::vector<ex> sample_outputs(const Fixture& f) {
  return {GiNaC::sqrt(f.a * f.a - GiNaC::pow(f.x - f.b / 2, 2)) + f.y,  // a root of a parameter-only part and x
          f.a / (f.b - 1) * f.x,                                        // a division by parameters alone
          GiNaC::pow(f.a + f.b, 2),                                     // an output of parameters alone
          f.x * f.y / (1 + f.a * f.a + f.x * f.x),                      // a divisor partly on parameters
          f.b * f.y - f.x};                                             // a parameter read as it is
}

TEST(ParameterSplit, PreparedValuesAndTheKernelComputeWhatTheProgramDoes) {
  Fixture f;
  const mechgen::Program program = f.program(sample_outputs(f));
  const mechgen::ParameterSplit split = mechgen::split_at_parameters(program, "prepared", 0);
  ASSERT_FALSE(split.prepare.outputs.empty());
  for (const std::vector<double>& at : std::vector<std::vector<double>>{
           {0.9, 0.3, 0.1, -0.2}, {1.7, -2.5, 0.4, 0.8}, {0.21, 0.05, -0.11, 3.0}, {2.0, 1.0, 0.5, 0.5}}) {
    const std::vector<double> expected = program.evaluate(at), got = evaluate_split(split, at);
    ASSERT_EQ(got.size(), expected.size());
    for (size_t i = 0; i < got.size(); ++i)
      EXPECT_TRUE(same_bits(got[i], expected[i])) << "output " << i << ": " << got[i] << " against " << expected[i];
  }
}

TEST(ParameterSplit, TheKernelReadsNoParameterAndRepeatsNoParameterOnlyWork) {
  Fixture f;
  const mechgen::Program program = f.program(sample_outputs(f));
  ASSERT_GT(program.parameter_only_count().total(), 0);
  const mechgen::ParameterSplit split = mechgen::split_at_parameters(program, "prepared", 3);
  for (const mechgen::Node& n : split.kernel.nodes)
    if (n.op == mechgen::Node::Op::input) {
      const mechgen::Leaf& leaf = split.kernel.leaves[n.input_slot()];
      EXPECT_FALSE(leaf.array.empty()) << "the kernel reads the parameter " << leaf.spelling;
      if (leaf.array == "prepared") {
        EXPECT_GE(leaf.index, 3) << "numbered from `first`";
      }
    }
  mechgen::OpCount remaining = program.count();
  remaining -= program.parameter_only_count();
  EXPECT_EQ(split.kernel.count().total(), remaining.total()) << "the kernel does the rest, all of it";
  EXPECT_EQ(split.prepare.count().total(), program.parameter_only_count().total());
  const std::string kernel = printed(split.kernel, {"in", "prepared"}, false);
  EXPECT_EQ(kernel.find("p."), std::string::npos) << kernel;
  EXPECT_NE(kernel.find("const T prepared3 = prepared[3];"), std::string::npos) << kernel;
}

TEST(ParameterSplit, ChecksOnParametersAloneMoveToThePreparation) {
  Fixture f;
  // a/(b − 1) is checked for zero once, in the preparation; x/(y + a) still in the kernel
  const mechgen::Program program = f.program({f.x + f.a / (f.b - 1), f.x / (f.y + f.a)});
  const mechgen::ParameterSplit split = mechgen::split_at_parameters(program, "prepared", 0);
  const std::string prepare = printed(split.prepare, {}, true), kernel = printed(split.kernel, {"in", "prepared"}, false);
  EXPECT_NE(prepare.find("== T(0)"), std::string::npos) << prepare;
  EXPECT_NE(kernel.find("== T(0)"), std::string::npos) << kernel;
  EXPECT_EQ(kernel.find("p.b"), std::string::npos) << kernel;
  // a division of parameters alone leaves no check at all in the kernel (a division of x by
  // them keeps its check there: the divisor is prepared, the division is not)
  const mechgen::Program one = f.program({f.x + f.a / (f.b - 1)});
  const std::string kernel_one = printed(mechgen::split_at_parameters(one, "prepared", 0).kernel, {"in", "prepared"}, false);
  EXPECT_EQ(kernel_one.find("== T(0)"), std::string::npos) << "no check left in the kernel:\n" << kernel_one;
}

TEST(ParameterSplit, APreparedValueKeepsWhatWasKnownOfItsSign) {
  // 1 + a² + x²: the sum's parameter-only part 1 + a² is prepared; it is still ≥ 1, so the
  // kernel's division by prepared + x² needs no zero check, as before the split
  Fixture f;
  const mechgen::Program program = f.program({f.y / (1 + f.a * f.a + f.x * f.x)});
  const std::string before = printed(program, {"in"}, true);
  ASSERT_EQ(before.find("== T(0)"), std::string::npos) << before;
  const mechgen::ParameterSplit split = mechgen::split_at_parameters(program, "prepared", 0);
  ASSERT_FALSE(split.prepare.outputs.empty());
  const std::string kernel = printed(split.kernel, {"in", "prepared"}, false);
  EXPECT_EQ(kernel.find("== T(0)"), std::string::npos) << kernel;
}

}  // namespace

// mechgen check: what was derived, what it costs, and whether the optimised programs (and
// the compiled kernels, when their shared library is found) agree with the symbolic expressions.
#include "emit/emitter.hpp"
#include "evaluate/evaluate.hpp"
#include "load/loader.hpp"
#include "plan/plan.hpp"
#include "compile/optimiser.hpp"
#include "evaluate/sampling.hpp"
#include <mechgen/newton.hpp>
#include "cli.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>

namespace mechgen::cli {

namespace {

/// How closely the optimised programs and the compiled kernels must agree with the symbolic
/// expressions (relative to the largest output), for `check` to pass.
constexpr double agreement = 1e-10;

/// Runs the optimised programs of a kernel as the emitted code would (Newton included).
Status run_programs(const CompiledKernel& c, const Kernel& k, const std::vector<double>& parameters,
                    const std::vector<double>& inputs, std::vector<double>& outputs) {
  std::vector<double> leaves = parameters;
  leaves.insert(leaves.end(), inputs.begin(), inputs.end());
  auto finite = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
  };
  if (!c.newton) {
    outputs = c.body.evaluate(leaves);
    return finite(outputs) ? Status::ok : Status::non_finite;
  }
  std::vector<double> u = c.guess.evaluate(leaves);
  if (!k.newton->guess_is_exact) {  // a closed form: no iteration without a warm start
    // the emitted kernels' loop, so that both stop on the same rule (runtime/mechgen/newton.hpp)
    std::vector<double> delta(u.size());
    const Status solved = newton_iterate(u.data(), delta.data(), u.size(), k.newton->max_iterations,
                                         k.newton->tolerance, [&]() {
                                           std::vector<double> at = leaves;
                                           at.insert(at.end(), u.begin(), u.end());
                                           const std::vector<double> step = c.step.evaluate(at);
                                           std::copy(step.begin(), step.end(), delta.begin());
                                           return Status::ok;
                                         });
    if (solved != Status::ok) return solved;
  }
  std::vector<double> at = leaves;
  at.insert(at.end(), u.begin(), u.end());
  outputs = c.body.evaluate(at);
  return finite(outputs) ? Status::ok : Status::non_finite;
}

/// max_i |a_i − b_i| / max(max_i |b_i|, tiny): the norm-wise relative difference.
double relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double scale = 1e-300, worst = 0;
  for (double v : b) scale = std::max(scale, std::fabs(v));
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::fabs(a[i] - b[i]));
  return worst / scale;
}

std::string ops(const OpCount& c) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "%4d %4d %3d %4d %4d", c.add, c.mul, c.div, c.sqrt, c.trig);
  return buffer;
}

}  // namespace

int check(const std::vector<std::string>& args) {
  std::vector<std::string> models;
  std::string kernels_dir;
  int samples = 200;
  unsigned long long seed = 1;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--samples") samples = static_cast<int>(integer_value(a, option_value(args, i), 1, 1000000));
    else if (a == "--kernels") kernels_dir = option_value(args, i);
    else if (a == "--seed") seed = static_cast<unsigned long long>(integer_value(a, option_value(args, i), 0, 1LL << 62));
    else if (!args[i].empty() && args[i][0] == '-') throw UsageError("unknown option " + args[i]);
    else models.push_back(args[i]);
  }
  if (models.empty()) throw UsageError("check needs at least one model file");
  bool all_good = true;
  for (const std::string& path : models) {
    const Model model = load_model(path);
    const Derivation d = plan(derive(model));
    const std::vector<double> parameters = default_parameters(model);
    const std::string hash = content_hash(model.file_content);
    const CompiledModel library = find_compiled_model(model, kernels_dir);
    std::printf("%s  (%s, FNV-1a %s)\n", model.name.c_str(), path.c_str(), hash.c_str());
    std::printf("  %zu parameters, %zu actuated and %zu dependent coordinates, %zu constraints (%zu closure "
                "equations), %zu bodies\n",
                model.parameters.size(), model.actuated.size(), model.dependent.size(),
                model.constraints.size(), model.closure_equations(), model.bodies.size());
    std::printf("  inverse kinematics: %s\n",
                d.inverse_kinematics.empty() ? ("by Newton only (" + d.inverse_kinematics_note + ")").c_str()
                                             : "explicit (closed form)");
    if (library.info)
      std::printf("  compiled kernels: %s, same model file: checked too\n", library.library.c_str());
    else if (!library.library.empty())
      std::printf("  compiled kernels: %s: not checked (regenerate and rebuild)\n", library.why_not.c_str());
    else
      std::printf("  compiled kernels: none: %s\n", library.why_not.c_str());
    std::mt19937_64 rng(seed);
    const std::vector<State> states = sample_states(d, parameters, rng, samples);
    std::printf("  %zu random consistent states (seed %llu)\n\n", states.size(), seed);
    if (states.empty()) {
      // nothing to compare: a check that compared nothing must not pass
      std::printf("  no drawn actuated coordinates near the home pose assemble (%d draws): the model is not checked\n\n",
                  sampling_attempts_per_state * samples);
      all_good = false;
      continue;
    }
    std::printf("  %-24s %3s %4s  %15s  %-24s %12s %12s\n", "kernel", "in", "out", "ops before→after",
                "add  mul div sqrt trig", "vs symbolic", "compiled");
    for (const Kernel& k : d.kernels) {
      const CompiledKernel programs = located(model, "compile", [&] { return compile_kernel(model, k, true); });
      const OpCount before = count_unoptimised_call(k);
      const OpCount after = programs.count();
      double worst_program = 0, worst_compiled = 0;
      int mismatched_status = 0;
      const mechgen_kernel_info* info = compiled_kernel(library, k);
      std::mt19937_64 noise(seed + 1);
      std::uniform_real_distribution<double> offset(-1e-3, 1e-3);
      const SymbolicEvaluator symbolic(model, k);
      for (const State& s : states) {
        std::vector<double> in = kernel_inputs(d, k, s);
        // The closure vanishes on consistent states: off them, its relative error means something.
        if (k.id == KernelId::closure)
          for (double& v : in) v += offset(noise);
        std::vector<double> expected, got, native(k.outputs.size());
        const Status reference = symbolic(parameters, in, expected);
        const Status status = run_programs(programs, k, parameters, in, got);
        if (reference != status) ++mismatched_status;
        if (reference != Status::ok || status != Status::ok) continue;
        worst_program = std::max(worst_program, relative_difference(got, expected));
        if (info) {
          const Status c = static_cast<Status>(info->run_d(parameters.data(), in.data(), native.data()));
          if (c != Status::ok) ++mismatched_status;
          else worst_compiled = std::max(worst_compiled, relative_difference(native, expected));
        }
      }
      const bool good = worst_program <= agreement && worst_compiled <= agreement && mismatched_status == 0;
      all_good = all_good && good;
      char compiled_text[32] = "-";
      if (info) std::snprintf(compiled_text, sizeof compiled_text, "%.1e", worst_compiled);
      std::printf("  %-24s %3zu %4zu  %6d → %-6d  %-24s %12.1e %12s%s\n", k.name.c_str(), k.inputs.size(),
                  k.outputs.size(), before.total(), after.total(), ops(after).c_str(), worst_program,
                  compiled_text, good ? "" : "  FAILED");
      if (mismatched_status)
        std::printf("    %d states where the statuses disagree\n", mismatched_status);
    }
    std::printf("\n");
  }
  if (all_good) std::printf("check: every kernel agrees with its symbolic expressions (≤ %.0e relative)\n", agreement);
  else std::printf("check: FAILED\n");
  return all_good ? success : failure;
}

}  // namespace mechgen::cli

// mechgen sample: seeded random consistent states of a model as CSV — test vectors for a
// kernel (its inputs, in its order) or whole states (every coordinate, rate, acceleration).
#include "load/loader.hpp"
#include "evaluate/sampling.hpp"
#include "cli.hpp"

#include <cstdio>
#include <cstdlib>
#include <iostream>

namespace mechgen::cli {

int sample(const std::vector<std::string>& args) {
  std::vector<std::string> positional, assignments;
  std::string kernel_name;
  int count = 10;
  unsigned long long seed = 1;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--kernel") kernel_name = option_value(args, i);
    else if (a == "--count") count = static_cast<int>(integer_value(a, option_value(args, i), 1, 100000000));
    else if (a == "--seed") seed = static_cast<unsigned long long>(integer_value(a, option_value(args, i), 0, 1LL << 62));
    else if (a == "--set") assignments.push_back(option_value(args, i));
    else if (!args[i].empty() && args[i][0] == '-') throw UsageError("unknown option " + args[i]);
    else positional.push_back(args[i]);
  }
  if (positional.size() != 1) throw UsageError("sample needs one MODEL");
  const Model model = load_model(positional[0]);
  const Derivation d = derive(model);
  const std::vector<double> parameters = parameters_with(model, assignments);
  const Kernel* kernel = nullptr;
  if (!kernel_name.empty() && !(kernel = find_kernel(d, kernel_name)))
    throw UsageError("the model has no kernel '" + kernel_name + "'");
  const std::vector<GiNaC::symbol> q = all_coordinates(d);
  std::vector<std::string> header;
  if (kernel) {
    for (const Variable& in : kernel->inputs) header.push_back(in.name);
  } else {
    for (const char* suffix : {"", "_d", "_dd"})
      for (const GiNaC::symbol& s : q) header.push_back(s.get_name() + suffix);
  }
  for (size_t i = 0; i < header.size(); ++i) std::cout << (i ? "," : "") << header[i];
  std::cout << '\n';
  std::mt19937_64 rng(seed);
  int written = 0;
  for (const State& s : sample_states(d, parameters, rng, count)) {
    std::vector<double> row;
    if (kernel) {
      row = kernel_inputs(d, *kernel, s);
    } else {
      row = s.q;
      row.insert(row.end(), s.q_d.begin(), s.q_d.end());
      row.insert(row.end(), s.q_dd.begin(), s.q_dd.end());
    }
    for (size_t i = 0; i < row.size(); ++i) std::cout << (i ? "," : "") << csv_number(row[i]);
    std::cout << '\n';
    ++written;
  }
  if (written < count) {
    std::cerr << "mechgen: only " << written << " of " << count << " drawn states assemble\n";
    return failure;
  }
  return success;
}

}  // namespace mechgen::cli

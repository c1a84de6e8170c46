// Float-versus-double error of every kernel of every model of the build, over a dense set of
// consistent states, in the kernels' own (SI) units: what a float firmware build loses against the
// double kernels. Runs on the host (IEEE single arithmetic, as on the Cortex-M4F's FPv4-SP; the
// QEMU test checks that the target's float results agree with the host's).
//
//   mechgen_float_sweep --model M --states FILE.csv            states from `mechgen sample M`
//   mechgen_float_sweep --model M --grid SPEC [--disc a,b,R] [--rates V] [--accelerations A]
//                       [--seed S]                              states from a task-space grid
//
// States. A CSV with a header line of state names (coordinates q1.. x.., their rates *_d and
// accelerations *_dd; `mechgen sample M --count N` writes one), or a grid over named dependent
// coordinates, SPEC = "x=lo:hi:step,y=lo:hi:step,...", optionally cut to the disc a² + b² <= R²
// (a, b: two of the grid's names). A grid point becomes a consistent state through the model's own
// double kernels, by name: inverse_kinematics (the actuated coordinates), then, for rates drawn
// uniformly in a ball of radius V (acceleration A; seeded), inverse_velocity and
// inverse_acceleration. Points where a kernel returns a status are dropped and counted.
//
// Error. Each kernel gets its inputs from the state by name. The float kernel runs on the inputs
// rounded to float, with the model's default parameters as float; the reference is the double
// kernel on the same rounded inputs with the double parameters, so the error is what the float
// arithmetic (and the float parameters) adds. Per output: the largest and the RMS absolute error,
// and the largest |reference|, over the states where both succeeded; states where only one
// succeeded are counted.
//
// Output (tab-separated, stdout):
//   S <model> <n_states> <n_dropped> <source>
//   E <model> <kernel> <output> <n> <max_abs> <rms_abs> <max_ref> <status_mismatch> <worst_state>
// Nothing here names a model or a kernel except the three standard kernel names the grid needs.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <mechgen/c_api.h>

extern "C" const mechgen_model_info* const mechgen_sweep_models[];
extern "C" const unsigned mechgen_sweep_n_models;

namespace {

using State = std::map<std::string, double>;

[[noreturn]] void die(const std::string& what) {
  std::cerr << "mechgen_float_sweep: " << what << "\n";
  std::exit(2);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep))
    if (!item.empty()) parts.push_back(item);
  return parts;
}

const mechgen_kernel_info* find_kernel(const mechgen_model_info& m, const char* name) {
  for (int i = 0; i < m.n_kernels; ++i)
    if (std::strcmp(m.kernels[i].name, name) == 0) return &m.kernels[i];
  return nullptr;
}

// Runs double kernel k on the state (inputs by name) and adds its outputs to the state.
bool complete(const mechgen_kernel_info& k, State& s) {
  std::vector<double> in(static_cast<size_t>(k.n_in)), out(static_cast<size_t>(k.n_out));
  for (int i = 0; i < k.n_in; ++i) {
    auto it = s.find(k.input_names[i]);
    if (it == s.end()) die(std::string("grid: kernel ") + k.name + " needs '" + k.input_names[i] + "'");
    in[static_cast<size_t>(i)] = it->second;
  }
  if (k.run_d(nullptr, in.data(), out.data()) != 0) return false;
  for (int i = 0; i < k.n_out; ++i) s[k.output_names[i]] = out[static_cast<size_t>(i)];
  return true;
}

std::vector<State> read_csv(const std::string& path) {
  std::ifstream f(path);
  if (!f) die("cannot read " + path);
  std::string line;
  std::vector<std::string> names;
  std::vector<State> states;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (names.empty()) {
      names = split(line, ',');
      continue;
    }
    const auto cells = split(line, ',');
    if (cells.size() != names.size()) die(path + ": a row with " + std::to_string(cells.size()) + " cells");
    State s;
    for (size_t i = 0; i < names.size(); ++i) s[names[i]] = std::strtod(cells[i].c_str(), nullptr);
    states.push_back(s);
  }
  return states;
}

struct Axis {
  std::string name;
  double lo, hi, step;
};

std::vector<State> grid_states(const mechgen_model_info& m, const std::string& spec, const std::string& disc,
                               double v_max, double a_max, unsigned seed, size_t& dropped) {
  std::vector<Axis> axes;
  for (const auto& a : split(spec, ',')) {
    const auto eq = a.find('=');
    const auto r = split(a.substr(eq + 1), ':');
    if (eq == std::string::npos || r.size() != 3) die("--grid: '" + a + "' is not name=lo:hi:step");
    axes.push_back({a.substr(0, eq), std::atof(r[0].c_str()), std::atof(r[1].c_str()), std::atof(r[2].c_str())});
    if (!(axes.back().step > 0)) die("--grid: step must be positive");
  }
  std::string da, db;
  double radius = 0;
  if (!disc.empty()) {
    const auto d = split(disc, ',');
    if (d.size() != 3) die("--disc needs a,b,R");
    da = d[0], db = d[1], radius = std::atof(d[2].c_str());
  }
  const mechgen_kernel_info* ik = find_kernel(m, "inverse_kinematics");
  const mechgen_kernel_info* iv = find_kernel(m, "inverse_velocity");
  const mechgen_kernel_info* ia = find_kernel(m, "inverse_acceleration");
  if (!ik || !iv || !ia) die(std::string("--grid: model ") + m.name + " lacks an inverse kernel");
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // a point uniformly in the ball of radius r in as many dimensions as there are axes
  auto ball = [&](double r) {
    std::vector<double> v(axes.size());
    double n2 = 0;
    for (auto& c : v) c = normal(rng), n2 += c * c;
    const double scale = r * std::pow(unit(rng), 1.0 / static_cast<double>(axes.size())) / std::sqrt(n2);
    for (auto& c : v) c *= scale;
    return v;
  };
  std::vector<State> states;
  std::vector<size_t> idx(axes.size(), 0);
  std::vector<size_t> count(axes.size());
  for (size_t i = 0; i < axes.size(); ++i)
    count[i] = static_cast<size_t>(std::floor((axes[i].hi - axes[i].lo) / axes[i].step + 1e-9)) + 1;
  while (true) {
    State s;
    for (size_t i = 0; i < axes.size(); ++i) s[axes[i].name] = axes[i].lo + static_cast<double>(idx[i]) * axes[i].step;
    const bool inside = da.empty() || s[da] * s[da] + s[db] * s[db] <= radius * radius * (1 + 1e-12);
    if (inside) {
      const auto v = ball(v_max), a = ball(a_max);
      for (size_t i = 0; i < axes.size(); ++i) s[axes[i].name + "_d"] = v[i], s[axes[i].name + "_dd"] = a[i];
      if (complete(*ik, s) && complete(*iv, s) && complete(*ia, s)) states.push_back(s);
      else ++dropped;
    }
    size_t d = 0;
    while (d < axes.size() && ++idx[d] == count[d]) idx[d++] = 0;
    if (d == axes.size()) break;
  }
  return states;
}

std::string describe(const mechgen_kernel_info& k, const State& s) {
  std::string t;
  for (int i = 0; i < k.n_in; ++i) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s%s=%.6g", i ? " " : "", k.input_names[i], s.at(k.input_names[i]));
    t += buf;
  }
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  std::string model, states_path, grid, disc;
  double v_max = 0, a_max = 0;
  unsigned seed = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) die(a + " needs a value");
      return argv[++i];
    };
    if (a == "--model") model = value();
    else if (a == "--states") states_path = value();
    else if (a == "--grid") grid = value();
    else if (a == "--disc") disc = value();
    else if (a == "--rates") v_max = std::atof(value().c_str());
    else if (a == "--accelerations") a_max = std::atof(value().c_str());
    else if (a == "--seed") seed = static_cast<unsigned>(std::atoi(value().c_str()));
    else die("unknown argument '" + a + "' (see the comment at the top of float_error_sweep.cpp)");
  }
  const mechgen_model_info* m = nullptr;
  for (unsigned i = 0; i < mechgen_sweep_n_models; ++i)
    if (model == mechgen_sweep_models[i]->name) m = mechgen_sweep_models[i];
  if (!m) die("no model '" + model + "' in this build");
  if (states_path.empty() == grid.empty()) die("give exactly one of --states and --grid");

  size_t dropped = 0;
  const std::vector<State> states =
      grid.empty() ? read_csv(states_path) : grid_states(*m, grid, disc, v_max, a_max, seed, dropped);
  std::printf("S\t%s\t%zu\t%zu\t%s\n", m->name, states.size(), dropped,
              grid.empty() ? states_path.c_str() : (grid + (disc.empty() ? "" : " disc " + disc)).c_str());

  std::vector<float> param_f(static_cast<size_t>(m->n_params));
  for (int i = 0; i < m->n_params; ++i) param_f[static_cast<size_t>(i)] = static_cast<float>(m->param_defaults[i]);
  for (int ki = 0; ki < m->n_kernels; ++ki) {
    const mechgen_kernel_info& k = m->kernels[ki];
    const size_t n_in = static_cast<size_t>(k.n_in), n_out = static_cast<size_t>(k.n_out);
    bool have_inputs = !states.empty();
    for (int i = 0; i < k.n_in && have_inputs; ++i) have_inputs = states.front().count(k.input_names[i]) > 0;
    if (!have_inputs) {
      std::fprintf(stderr, "mechgen_float_sweep: %s/%s: the states lack its inputs; skipped\n", m->name, k.name);
      continue;
    }
    std::vector<double> in_d(n_in), out_d(n_out);
    std::vector<float> in_f(n_in), out_f(n_out);
    std::vector<double> max_abs(n_out, 0), sum2(n_out, 0), max_ref(n_out, 0);
    std::vector<size_t> worst(n_out, 0);
    size_t n = 0, mismatch = 0;
    for (size_t r = 0; r < states.size(); ++r) {
      for (size_t i = 0; i < n_in; ++i) {
        // through a volatile: GCC 12.2's SLP vectorizer was seen to drop such a round trip
        volatile float rounded = static_cast<float>(states[r].at(k.input_names[i]));
        in_f[i] = rounded;
        in_d[i] = static_cast<double>(in_f[i]);
      }
      const int sd = k.run_d(nullptr, in_d.data(), out_d.data());
      const int sf = k.run_f(param_f.data(), in_f.data(), out_f.data());
      if ((sd == 0) != (sf == 0)) ++mismatch;
      if (sd != 0 || sf != 0) continue;
      ++n;
      for (size_t o = 0; o < n_out; ++o) {
        const double e = std::fabs(static_cast<double>(out_f[o]) - out_d[o]);
        if (e > max_abs[o]) max_abs[o] = e, worst[o] = r;
        sum2[o] += e * e;
        max_ref[o] = std::fmax(max_ref[o], std::fabs(out_d[o]));
      }
    }
    for (size_t o = 0; o < n_out; ++o)
      std::printf("E\t%s\t%s\t%s\t%zu\t%.6g\t%.6g\t%.6g\t%zu\t%s\n", m->name, k.name, k.output_names[o], n,
                  max_abs[o], n ? std::sqrt(sum2[o] / static_cast<double>(n)) : 0.0, max_ref[o], mismatch,
                  n ? describe(k, states[worst[o]]).c_str() : "-");
  }
  return 0;
}

// Host side of the embedded test: turns the state tables into the QEMU image's input tables and
// computes the reference results on the host, with the same generated kernels (double).
//
//   mechgen_embedded_host --states-dir DIR --out-inputs inputs.c --out-expected host_results.txt
//                         [--allow-missing-states] [--max-rows N]
//
// For every model of the build (the registry, from MECHGEN_MODELS) and every kernel of its
// X-macro, reads DIR/<model>/<kernel>.csv: a header line with the kernel's input names (their
// number must be MECHGEN_<MODEL>_<KERNEL>_N_IN), then one row of inputs a line, decimal or C99 hex
// floats; blank lines and lines starting with '#' are skipped. The parameters are the model's
// defaults (mechgen_<model>_param_defaults).
//
// Writes inputs.c (C99: the rows as exact hex-float literals, linked into the QEMU image) and
// host_results.txt in the runner's line format (see target/runner.c) plus the inputs, for the
// comparison (scripts/embedded/compare_results.py):
//   I <model> <kernel> <name0> <name1> ...       input names (CSV header)
//   X <model> <kernel> <row> <in0> <in1> ...     inputs, %.17g
//   R <model> <kernel> d <row> <status> <hex>... host double results
// Exit status 0 on success, 1 on a missing/malformed table (every problem is listed first).
#include <cctype>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <dirent.h>

#include "mechgen_embedded.h"

namespace {

// Same patterns as target/runner.c: an output still holding the poison was not written.
constexpr std::uint64_t kPoisonD = 0x7FF40000DEADBEEFull;
constexpr std::uint64_t kGuardD = 0x7FF40000600D600Dull;
constexpr unsigned kGuard = 4;

double from_bits(std::uint64_t u) {
  double d;
  std::memcpy(&d, &u, sizeof d);
  return d;
}
std::uint64_t to_bits(double d) {
  std::uint64_t u;
  std::memcpy(&u, &d, sizeof u);
  return u;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream is(line);
  while (std::getline(is, cell, ',')) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

struct Table {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
};

// Reads one state table; returns false with a message naming file and line on any problem.
bool read_table(const std::string& path, unsigned n_in, std::size_t max_rows, Table& t, std::string& err) {
  std::ifstream f(path);
  if (!f) {
    err = path + ": cannot open";
    return false;
  }
  std::string line;
  unsigned lineno = 0;
  bool have_header = false;
  while (std::getline(f, line)) {
    ++lineno;
    const std::string s = trim(line);
    if (s.empty() || s[0] == '#') continue;
    const auto cells = split_csv(s);
    const std::string where = path + ":" + std::to_string(lineno) + ": ";
    if (!have_header) {
      have_header = true;
      t.names = cells;
      if (cells.size() != n_in) {
        err = where + "header has " + std::to_string(cells.size()) + " columns, the kernel has " +
              std::to_string(n_in) + " inputs (_N_IN)";
        return false;
      }
      continue;
    }
    if (cells.size() != n_in) {
      err = where + "row has " + std::to_string(cells.size()) + " values, expected " + std::to_string(n_in);
      return false;
    }
    std::vector<double> row;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const char* c = cells[i].c_str();
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(c, &end);
      if (cells[i].empty() || end == c || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
        err = where + "column " + t.names[i] + ": '" + cells[i] + "' is not a finite number";
        return false;
      }
      row.push_back(v);
    }
    if (t.rows.size() < max_rows) t.rows.push_back(row);
  }
  if (!have_header) {
    err = path + ": empty (no header line)";
    return false;
  }
  return true;
}

std::string c_ident(const std::string& s) {
  std::string r;
  for (char c : s) r += (std::isalnum(static_cast<unsigned char>(c)) ? c : '_');
  return r;
}

std::string hexfloat(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

std::string g17(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

int usage() {
  std::cerr << "usage: mechgen_embedded_host --states-dir DIR --out-inputs FILE.c --out-expected FILE.txt\n"
               "                             [--allow-missing-states] [--max-rows N]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string states_dir, out_inputs, out_expected;
  bool allow_missing = false;
  std::size_t max_rows = static_cast<std::size_t>(-1);
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&](std::string& dst) {
      if (i + 1 >= argc) return false;
      dst = argv[++i];
      return true;
    };
    std::string v;
    if (a == "--states-dir" && next(states_dir)) continue;
    if (a == "--out-inputs" && next(out_inputs)) continue;
    if (a == "--out-expected" && next(out_expected)) continue;
    if (a == "--allow-missing-states") {
      allow_missing = true;
      continue;
    }
    if (a == "--max-rows" && next(v)) {
      max_rows = static_cast<std::size_t>(std::strtoul(v.c_str(), nullptr, 10));
      continue;
    }
    return usage();
  }
  if (states_dir.empty() || out_inputs.empty() || out_expected.empty()) return usage();

  std::vector<std::string> problems;
  std::ostringstream c_src, c_tables, expected;
  unsigned n_tables = 0;
  c_src << "/* Input rows for the mechgen embedded test image. Written by mechgen_embedded_host from\n"
           " * "
        << states_dir
        << "/<model>/<kernel>.csv; do not edit. Values are C99 hex-float literals (exact). */\n"
           "#include \"mechgen_embedded.h\"\n\n";
  expected << "MECHGEN_EMBEDDED BEGIN models=" << mechgen_embedded_n_models << "\n";

  for (unsigned mi = 0; mi < mechgen_embedded_n_models; ++mi) {
    const mechgen_embedded_model& m = *mechgen_embedded_models[mi];
    expected << "M " << m.name << " n_params=" << m.n_params << " n_kernels=" << m.n_kernels << "\n";
    std::set<std::string> kernel_files;
    for (unsigned ki = 0; ki < m.n_kernels; ++ki) {
      const mechgen_embedded_kernel& k = m.kernels[ki];
      kernel_files.insert(std::string(k.name) + ".csv");
      const std::string path = states_dir + "/" + m.name + "/" + k.name + ".csv";
      Table t;
      std::string err;
      std::ifstream probe(path);
      if (!probe) {
        if (!allow_missing) problems.push_back(path + ": missing (no input states for kernel " + m.name + "/" + k.name + ")");
        else std::cerr << "mechgen_embedded_host: warning: " << path << " missing; kernel not run\n";
        expected << "K " << m.name << " " << k.name << " n_in=" << k.n_in << " n_out=" << k.n_out << " rows=0\n";
        continue;
      }
      if (!read_table(path, k.n_in, max_rows, t, err)) {
        problems.push_back(err);
        continue;
      }
      const unsigned rows = static_cast<unsigned>(t.rows.size());
      expected << "K " << m.name << " " << k.name << " n_in=" << k.n_in << " n_out=" << k.n_out << " rows=" << rows << "\n";
      expected << "I " << m.name << " " << k.name;
      for (const auto& n : t.names) expected << " " << (n.empty() ? "-" : n);
      expected << "\n";
      if (rows == 0) continue;

      const std::string id = "mechgen_embedded_in_" + c_ident(m.name) + "__" + c_ident(k.name);
      c_src << "/* " << m.name << "/" << k.name << ": " << rows << " rows x " << k.n_in << " inputs:";
      for (const auto& n : t.names) c_src << " " << n;
      c_src << " */\nstatic const double " << id << "[" << rows * k.n_in << "] = {\n";
      for (unsigned r = 0; r < rows; ++r) {
        c_src << "   ";
        expected << "X " << m.name << " " << k.name << " " << r;
        for (double v : t.rows[r]) {
          c_src << " " << hexfloat(v) << ",";
          expected << " " << g17(v);
        }
        c_src << "\n";
        expected << "\n";
      }
      c_src << "};\n";
      c_tables << "    {\"" << m.name << "\", \"" << k.name << "\", " << rows << "u, " << k.n_in << "u, " << id << "},\n";
      ++n_tables;

      std::vector<double> in(k.n_in), out(k.n_out + kGuard);
      for (unsigned r = 0; r < rows; ++r) {
        for (unsigned i = 0; i < k.n_in; ++i) in[i] = t.rows[r][i];
        for (unsigned i = 0; i < k.n_out + kGuard; ++i) out[i] = from_bits(i < k.n_out ? kPoisonD : kGuardD);
        const int status = k.fn_d(m.param_defaults, in.data(), out.data());
        expected << "R " << m.name << " " << k.name << " d " << r << " " << status;
        for (unsigned i = 0; i < k.n_out; ++i) {
          char buf[24];
          std::snprintf(buf, sizeof buf, " %016" PRIx64, to_bits(out[i]));
          expected << buf;
        }
        expected << "\n";
        for (unsigned i = k.n_out; i < k.n_out + kGuard; ++i)
          if (to_bits(out[i]) != kGuardD)
            problems.push_back(std::string(m.name) + "/" + k.name + " row " + std::to_string(r) +
                               ": host double kernel wrote past out[N_OUT-1]");
      }
    }
    // A table that matches no kernel is a typo or a renamed kernel: say so rather than skip it.
    const std::string dir = states_dir + "/" + m.name;
    if (DIR* d = opendir(dir.c_str())) {
      while (dirent* e = readdir(d)) {
        const std::string f = e->d_name;
        if (f.size() > 4 && f.compare(f.size() - 4, 4, ".csv") == 0 && !kernel_files.count(f))
          problems.push_back(dir + "/" + f + ": matches no kernel of model " + m.name);
      }
      closedir(d);
    }
  }
  expected << "MECHGEN_EMBEDDED END\n";

  if (!problems.empty()) {
    for (const auto& p : problems) std::cerr << "mechgen_embedded_host: error: " << p << "\n";
    return 1;
  }
  if (n_tables == 0) c_tables << "    {\"\", \"\", 0u, 0u, 0},\n";
  c_src << "\nconst mechgen_embedded_input_table mechgen_embedded_inputs[] = {\n"
        << c_tables.str() << "};\nconst unsigned mechgen_embedded_n_inputs = " << n_tables << "u;\n";

  // Write only when the content changed, so that an unchanged table does not relink the image.
  auto write_if_changed = [](const std::string& path, const std::string& text) {
    std::ifstream old(path, std::ios::binary);
    std::ostringstream cur;
    if (old) cur << old.rdbuf();
    if (old && cur.str() == text) return true;
    std::ofstream f(path, std::ios::binary);
    f << text;
    return static_cast<bool>(f);
  };
  if (!write_if_changed(out_inputs, c_src.str()) || !write_if_changed(out_expected, expected.str())) {
    std::cerr << "mechgen_embedded_host: error: cannot write " << out_inputs << " / " << out_expected << "\n";
    return 1;
  }
  return 0;
}

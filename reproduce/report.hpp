// What the reproduction programs share: the summary, printed and written to OUTPUT_DIR/summary.txt
// alike, and CSV rows at 17 significant digits (every double round-trips). The columns of each
// file are described in docs/reproduce.md.
#pragma once

#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace mechgen::reproduce {

/// The summary: every line goes to stdout and to the summary file.
class Report {
 public:
  explicit Report(const std::filesystem::path& file) : file_(std::fopen(file.string().c_str(), "w")) {
    if (!file_) std::fprintf(stderr, "reproduce: cannot write %s\n", file.string().c_str());
  }
  ~Report() {
    if (file_) std::fclose(file_);
  }
  Report(const Report&) = delete;
  Report& operator=(const Report&) = delete;
  bool ok() const { return file_ != nullptr; }

  __attribute__((format(printf, 2, 3))) void say(const char* format, ...) {
    std::va_list to_stdout, to_file;
    va_start(to_stdout, format);
    va_copy(to_file, to_stdout);
    std::vprintf(format, to_stdout);
    if (file_) std::vfprintf(file_, format, to_file);
    va_end(to_file);
    va_end(to_stdout);
  }

 private:
  std::FILE* file_;
};

/// One CSV row: the values at 17 significant digits (the shortest width that round-trips every
/// double), comma-separated, no empty cells.
inline void write_row(std::ostream& out, const std::vector<double>& values) {
  char cell[32];
  for (size_t k = 0; k < values.size(); ++k) {
    std::snprintf(cell, sizeof cell, "%s%.17g", k == 0 ? "" : ",", values[k]);
    out << cell;
  }
  out << '\n';
}

}  // namespace mechgen::reproduce

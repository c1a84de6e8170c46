// Where a command writes its main output: stdout ("-"), or a file that appears whole or not at
// all — written to a temporary file beside it and renamed over it only when complete.
#pragma once

#include <fstream>
#include <ostream>
#include <string>

namespace mechgen::cli {

class OutputFile {
 public:
  /// "-": stdout; anything else: PATH, written as PATH.tmp.<pid> until commit().
  explicit OutputFile(const std::string& path);
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  /// Removes the temporary file when commit() was not reached (an error on the way).
  ~OutputFile();

  std::ostream& stream() { return to_stdout_ ? static_cast<std::ostream&>(std_out()) : file_; }

  /// Flushes and, for a file, closes it and renames it into place; throws IoError
  /// ("cannot write PATH: reason") when any of that fails.
  void commit();

 private:
  static std::ostream& std_out();
  std::string path_, temporary_;
  std::ofstream file_;
  bool to_stdout_ = true, committed_ = false;
};

}  // namespace mechgen::cli

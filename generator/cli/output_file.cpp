#include "output_file.hpp"

#include "cli.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <unistd.h>

namespace mechgen::cli {

OutputFile::OutputFile(const std::string& path) : path_(path), to_stdout_(path == "-") {
  if (to_stdout_) return;
  temporary_ = path + ".tmp." + std::to_string(::getpid());
  file_.open(temporary_, std::ios::binary | std::ios::trunc);
  if (!file_) throw IoError("cannot write " + path + ": " + std::strerror(errno));
}

OutputFile::~OutputFile() {
  if (to_stdout_ || committed_) return;
  file_.close();
  std::remove(temporary_.c_str());
}

std::ostream& OutputFile::std_out() { return std::cout; }

void OutputFile::commit() {
  if (to_stdout_) {
    std::cout.flush();
    if (!std::cout) throw IoError("cannot write to stdout");
    return;
  }
  file_.close();  // flushes; a full disk shows here
  if (!file_) throw IoError("cannot write " + path_ + ": " + std::strerror(errno));
  if (std::rename(temporary_.c_str(), path_.c_str()) != 0)
    throw IoError("cannot write " + path_ + ": " + std::strerror(errno));
  committed_ = true;
}

}  // namespace mechgen::cli

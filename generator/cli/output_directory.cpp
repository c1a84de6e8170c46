// A model's output folder is replaced as a whole: the new generation is written into
// OUT/.<model>.staging.<pid>, synced, and exchanged with OUT/<model> by one rename, so a kill -9
// or a full disk never leaves a folder that mixes old and new files, nor stray temporary files
// in it. Files whose content did not change are hard-linked from the previous generation, so
// that their timestamps stay and downstream builds do not recompile them.
#include "output_directory.hpp"

#include "cli.hpp"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <optional>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

namespace mechgen::cli {

namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const fs::path& path, int error, const char* what = "write") {
  throw IoError(std::string("cannot ") + what + " " + path.string() + ": " + std::strerror(error));
}

// Test hook (tests/generator/test_generate_atomic.cpp): with MECHGEN_TEST_PAUSE_AT=POINT the
// process stops itself (SIGSTOP) at that point, so that the test can kill -9 it exactly there;
// unset, or naming another point, it does nothing. The points: "writing" (the first file is in
// the staging folder), "swap" (every file staged and synced), "swapped" (the new generation is
// in place, the old one not yet removed).
void pause_at(const char* point) {
  const char* wanted = std::getenv("MECHGEN_TEST_PAUSE_AT");
  if (wanted != nullptr && std::strcmp(wanted, point) == 0) std::raise(SIGSTOP);
}

/// The bytes of a regular file, or nothing if there is none to read.
std::optional<std::string> read_file(const fs::path& path) {
  struct stat entry {};
  if (::lstat(path.c_str(), &entry) != 0 || !S_ISREG(entry.st_mode)) return std::nullopt;
  std::ifstream file(path, std::ios::binary);
  std::stringstream bytes;
  bytes << file.rdbuf();
  if (!file) return std::nullopt;
  return bytes.str();
}

/// Writes a new file and syncs it; `times`, when given, become its access and modification times.
void write_file(const fs::path& path, const std::string& content, const struct stat* times = nullptr) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) fail(path, errno);
  auto close_and_fail = [&](int error) {
    ::close(fd);
    fail(path, error);
  };
  for (size_t done = 0; done < content.size();) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) close_and_fail(errno);
    done += static_cast<size_t>(n);
  }
  if (times != nullptr) {
    const timespec both[2] = {times->st_atim, times->st_mtim};
    if (::futimens(fd, both) != 0) close_and_fail(errno);
  }
  if (::fsync(fd) != 0) close_and_fail(errno);
  if (::close(fd) != 0) fail(path, errno);
}

/// Makes a folder's entries (new names, renames) durable.
void sync_directory(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) fail(path, errno);
  // EINVAL: a filesystem that cannot sync folders; there is nothing more to do there.
  if (::fsync(fd) != 0 && errno != EINVAL) {
    const int error = errno;
    ::close(fd);
    fail(path, error);
  }
  ::close(fd);
}

/// Removes the staging folders of runs that were killed (`.<model>.staging.*` in `parent`).
void remove_leftovers(const fs::path& parent, const std::string& model) {
  const std::string prefix = "." + model + ".staging.";
  std::vector<fs::path> leftovers;
  std::error_code ec;
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().filename().string().rfind(prefix, 0) == 0) leftovers.push_back(it->path());
  if (ec) fail(parent, ec.value(), "read");
  for (const fs::path& leftover : leftovers)
    if (fs::remove_all(leftover, ec); ec) fail(leftover, ec.value(), "remove");
}

/// Whether `folder` holds exactly `files` (those marked unchanged) and no other entry.
bool holds_exactly(const fs::path& folder, const std::vector<GeneratedFile>& files, const std::vector<bool>& unchanged) {
  for (bool same : unchanged)
    if (!same) return false;
  std::error_code ec;
  size_t entries = 0;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) ++entries;
  return !ec && entries == files.size();
}

/// Puts a file into the staging folder: a hard link to the previous generation's file when the
/// content is unchanged (a copy with its times if the filesystem cannot link), else new bytes.
void stage(const fs::path& staging, const fs::path& folder, const GeneratedFile& file, bool unchanged) {
  const fs::path path = staging / file.name;
  if (!unchanged) return write_file(path, file.content);
  const fs::path previous = folder / file.name;
  if (::link(previous.c_str(), path.c_str()) == 0) return;
  struct stat times {};
  if (::stat(previous.c_str(), &times) != 0) fail(previous, errno, "read");
  write_file(path, file.content, &times);
}

/// Puts `staging` in place of `folder` by one atomic rename; returns where the previous
/// generation now is (empty if there was none), for the caller to remove.
fs::path swap_in(const fs::path& staging, const fs::path& folder, bool folder_exists) {
  if (!folder_exists) {
    if (std::rename(staging.c_str(), folder.c_str()) != 0) fail(folder, errno);
    return {};
  }
#ifdef RENAME_EXCHANGE
  if (::renameat2(AT_FDCWD, staging.c_str(), AT_FDCWD, folder.c_str(), RENAME_EXCHANGE) == 0) return staging;
  if (errno != EINVAL && errno != ENOSYS) fail(folder, errno);
#endif
  // Fallback for a filesystem (or system) that cannot exchange two names: the old folder moves
  // away first, then the new one moves in. Between these two renames folder does not exist; a
  // kill there leaves the previous generation at `.<model>.staging.<pid>.old`, which the next
  // run removes before generating again.
  const fs::path old = staging.string() + ".old";
  if (std::rename(folder.c_str(), old.c_str()) != 0) fail(folder, errno);
  if (std::rename(staging.c_str(), folder.c_str()) != 0) {
    const int error = errno;
    std::rename(old.c_str(), folder.c_str());  // put the previous generation back
    fail(folder, error);
  }
  return old;
}

}  // namespace

Replacement replace_directory(const fs::path& requested, const std::vector<GeneratedFile>& files) {
  std::error_code ec;
  // A symbolic link to the folder is followed: the folder it names is the one replaced.
  fs::path folder = requested;
  struct stat entry {};
  if (::lstat(requested.c_str(), &entry) == 0 && S_ISLNK(entry.st_mode)) folder = fs::canonical(requested, ec);
  if (ec) fail(requested, ec.value());
  const fs::path parent = folder.parent_path().empty() ? fs::path(".") : folder.parent_path();
  const std::string model = folder.filename().string();
  if (fs::create_directories(parent, ec); ec) fail(parent, ec.value());
  remove_leftovers(parent, model);

  const bool exists = ::lstat(folder.c_str(), &entry) == 0;
  if (!exists && errno != ENOENT) fail(folder, errno, "read");
  if (exists && !S_ISDIR(entry.st_mode)) fail(folder, ENOTDIR);
  Replacement result;
  std::vector<bool> unchanged;
  for (const GeneratedFile& file : files) {
    unchanged.push_back(exists && read_file(folder / file.name) == file.content);
    result.unchanged += unchanged.back();
  }
  if (exists && holds_exactly(folder, files, unchanged)) {
    result.up_to_date = true;
    return result;
  }

  const fs::path staging = parent / ("." + model + ".staging." + std::to_string(::getpid()));
  if (::mkdir(staging.c_str(), 0777) != 0) fail(staging, errno);
  try {
    for (size_t i = 0; i < files.size(); ++i) {
      stage(staging, folder, files[i], unchanged[i]);
      if (i == 0) pause_at("writing");
    }
    sync_directory(staging);
    pause_at("swap");
  } catch (const IoError&) {
    fs::remove_all(staging, ec);  // the previous generation is untouched; leave no half of a new one
    throw;
  }
  fs::path old;
  try {
    old = swap_in(staging, folder, exists);
  } catch (const IoError&) {
    fs::remove_all(staging, ec);  // not swapped: the previous generation is still in place
    throw;
  }
  sync_directory(parent);
  pause_at("swapped");
  if (!old.empty()) {
    fs::remove_all(old, ec);
    if (ec) fail(old, ec.value(), "remove");
  }
  return result;
}

}  // namespace mechgen::cli

// exam_: `mechgen generate` replaces a model's folder as a whole. Killed (kill -9) at any
// moment, the folder is byte for byte the previous generation or the new one, and the next run
// cleans up; an output that cannot be written exits 4 and leaves the previous generation alone;
// files that did not change keep their timestamps.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <utility>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using Listing = std::map<std::string, std::string>;  ///< relative path → content


struct Hooks {
  const char* pause_at = nullptr;  ///< MECHGEN_TEST_PAUSE_AT (generator/cli/output_directory.cpp)
  long file_size_limit = -1;       ///< RLIMIT_FSIZE in bytes: writes beyond it fail like a full disk
};

/// Starts mechgen in the source folder with its output (stdout and stderr) going to `log`.
pid_t start(const std::vector<std::string>& args, const fs::path& log, const Hooks& run = {}) {
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  if (::chdir(MECHGEN_SOURCE_DIR) != 0) ::_exit(126);
  const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ::dup2(out, 1);
  ::dup2(out, 2);
  if (run.pause_at != nullptr) ::setenv("MECHGEN_TEST_PAUSE_AT", run.pause_at, 1);
  else ::unsetenv("MECHGEN_TEST_PAUSE_AT");
  if (run.file_size_limit >= 0) {
    std::signal(SIGXFSZ, SIG_IGN);  // so that the write fails with EFBIG instead of killing
    const rlimit limit{static_cast<rlim_t>(run.file_size_limit), static_cast<rlim_t>(run.file_size_limit)};
    ::setrlimit(RLIMIT_FSIZE, &limit);
  }
  std::vector<char*> argv{const_cast<char*>(MECHGEN_EXECUTABLE)};
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  ::execv(MECHGEN_EXECUTABLE, argv.data());
  ::_exit(127);
}

std::string text_of(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream bytes;
  bytes << file.rdbuf();
  return bytes.str();
}

struct Result {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr
};

Result mechgen(const std::vector<std::string>& args, const fs::path& scratch, const Hooks& run = {}) {
  const fs::path log = scratch / "log";
  const pid_t pid = start(args, log, run);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text_of(log)};
}

/// Every entry below `folder` (relative path → content; folders as "<folder>").
Listing listing(const fs::path& folder) {
  Listing entries;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    const std::string name = fs::relative(entry.path(), folder).string();
    entries[name] = entry.is_directory() ? "<folder>" : text_of(entry.path());
  }
  return entries;
}

/// The names that differ between two listings ("" if none): short messages, not whole files.
std::string differences(const Listing& found, const Listing& wanted) {
  std::string names;
  for (const auto& [name, content] : found)
    if (wanted.count(name) == 0) names += " extra:" + name;
    else if (wanted.at(name) != content) names += " differs:" + name;
  for (const auto& [name, content] : wanted)
    if (found.count(name) == 0) names += " missing:" + name;
  return names;
}

/// The names in `parent` that look like staging folders of `model`.
std::vector<std::string> staging_folders(const fs::path& parent, const std::string& model) {
  std::vector<std::string> found;
  for (const auto& entry : fs::directory_iterator(parent))
    if (entry.path().filename().string().rfind("." + model + ".staging.", 0) == 0)
      found.push_back(entry.path().filename().string());
  return found;
}

/// A scratch folder holding two reference generations of a model: `old` made with --bake and
/// `new` without, so that every file differs between them. The prismatic delta generates fastest;
/// the kill test (GenerateAtomicKilled) takes CaPaMan, the slowest model: the longest window to kill
/// (the delta under the sanitizers, tests/CMakeLists.txt says why).
class GenerateAtomic : public ::testing::Test {
 protected:
  explicit GenerateAtomic(std::string model = "prismatic_delta")
      : name(std::move(model)), model_file("models/" + name + ".yaml") {}

  void SetUp() override {
    scratch = fs::temp_directory_path() / ("mechgen_atomic_" + std::to_string(::getpid()));
    fs::remove_all(scratch);
    fs::create_directories(scratch);
    ASSERT_EQ(mechgen({"generate", model_file, "--bake", "-o", (scratch / "old").string()}, scratch).exit_code, 0);
    const auto begin = std::chrono::steady_clock::now();
    ASSERT_EQ(mechgen({"generate", model_file, "-o", (scratch / "new").string()}, scratch).exit_code, 0);
    run_time = std::chrono::steady_clock::now() - begin;
    old_generation = listing(scratch / "old" / name);
    new_generation = listing(scratch / "new" / name);
    ASSERT_EQ(old_generation.size(), new_generation.size());
    for (const auto& [name, content] : old_generation) ASSERT_NE(content, new_generation[name]) << name;
  }
  void TearDown() override { fs::remove_all(scratch); }

  /// out/<model> := the old generation.
  void put_old_generation() {
    fs::remove_all(out());
    fs::create_directories(out());
    fs::copy(scratch / "old" / name, out() / name, fs::copy_options::recursive);
  }
  fs::path out() const { return scratch / "out"; }
  std::vector<std::string> new_run() const { return {"generate", model_file, "-o", out().string()}; }

  /// After a killed run: out/<model> is one generation exactly; then a normal run succeeds,
  /// makes it the new one and leaves no staging folder. Returns whether it was the new one.
  bool expect_one_generation_then_recover(const std::string& when) {
    const auto found = listing(out() / name);
    EXPECT_TRUE(found == old_generation || found == new_generation)
        << "a mixed folder after a kill " << when << "; vs the old generation:" << differences(found, old_generation)
        << "; vs the new one:" << differences(found, new_generation);
    const Result again = mechgen(new_run(), scratch);
    EXPECT_EQ(again.exit_code, 0) << when << ": " << again.output;
    EXPECT_EQ(differences(listing(out() / name), new_generation), "") << when;
    EXPECT_EQ(staging_folders(out(), name), std::vector<std::string>{}) << when;
    return found == new_generation;
  }

  const std::string name, model_file;
  fs::path scratch;
  std::chrono::steady_clock::duration run_time{};
  Listing old_generation, new_generation;
};

#ifndef MECHGEN_KILL_MOMENTS
#define MECHGEN_KILL_MOMENTS 20
#endif

#ifndef MECHGEN_KILL_MODEL
#define MECHGEN_KILL_MODEL "capaman"
#endif

class GenerateAtomicKilled : public GenerateAtomic {
 protected:
  GenerateAtomicKilled() : GenerateAtomic(MECHGEN_KILL_MODEL) {}  // CaPaMan; the delta under the sanitizers
};

TEST_F(GenerateAtomicKilled, KilledAtTwentyMomentsTheFolderIsTheOldOrTheNewGeneration) {
  const int moments = MECHGEN_KILL_MOMENTS;  // 20; fewer under the sanitizers (tests/CMakeLists.txt)
  int new_ones = 0;
  for (int i = 0; i < moments; ++i) {
    put_old_generation();
    const pid_t pid = start(new_run(), scratch / "log");
    // from 0 to a little past the measured run time, so that the last kills come after the swap
    std::this_thread::sleep_for(run_time * 5 * i / (4 * (moments - 1)));
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    new_ones += expect_one_generation_then_recover("after " + std::to_string(i) + "/" + std::to_string(moments - 1) +
                                                   " of the run time");
  }
  std::cout << "killed " << moments << " times: " << new_ones << " had swapped in the new generation\n";
}

TEST_F(GenerateAtomic, KilledInTheWritePhaseTheFolderIsTheOldOrTheNewGeneration) {
  // The writes take milliseconds of the run; the pause points stop the process right there.
  for (const char* point : {"writing", "swap", "swapped"}) {
    put_old_generation();
    Hooks run;
    run.pause_at = point;
    const pid_t pid = start(new_run(), scratch / "log", run);
    int status = 0;
    ::waitpid(pid, &status, WUNTRACED);
    ASSERT_TRUE(WIFSTOPPED(status)) << point << ": " << text_of(scratch / "log");
    EXPECT_EQ(staging_folders(out(), name).size(), 1u) << point;
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    const bool swapped = expect_one_generation_then_recover(std::string("at ") + point);
    EXPECT_EQ(swapped, std::string(point) == "swapped") << point;
  }
}

TEST_F(GenerateAtomic, AnUnwritableOutputExits4AndLeavesThePreviousGenerationAlone) {
  // Under a regular file: no folder can be made there (chmod would not stop root).
  std::ofstream(scratch / "a_file") << "not a folder\n";
  const fs::path under_a_file = scratch / "a_file/out";
  const Result blocked = mechgen({"generate", model_file, "-o", under_a_file.string()}, scratch);
  EXPECT_EQ(blocked.exit_code, 4) << blocked.output;
  EXPECT_NE(blocked.output.find("mechgen: error: cannot write " + under_a_file.string() + ": "), std::string::npos)
      << blocked.output;
  // A disk that fills up in the middle of the files (RLIMIT_FSIZE: the larger files fail).
  put_old_generation();
  Hooks full;
  full.file_size_limit = 16384;
  const Result failed = mechgen(new_run(), scratch, full);
  EXPECT_EQ(failed.exit_code, 4) << failed.output;
  EXPECT_NE(failed.output.find("mechgen: error: cannot write " + out().string() + "/." + name + ".staging."),
            std::string::npos)
      << failed.output;
  EXPECT_EQ(differences(listing(out() / name), old_generation), "");
  EXPECT_EQ(staging_folders(out(), name), std::vector<std::string>{});
}

TEST_F(GenerateAtomic, ABrokenModelAmongSeveralLeavesThePreviousGenerationAlone) {
  put_old_generation();
  const Result r = mechgen({"generate", model_file, "tests/models/broken/duplicate_name.yaml", "-o", out().string()}, scratch);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_EQ(differences(listing(out()), listing(scratch / "old")), "");
}

TEST_F(GenerateAtomic, UnchangedFilesKeepTheirTimestamps) {
  const fs::path folder = out() / name;
  ASSERT_EQ(mechgen(new_run(), scratch).exit_code, 0);
  const auto an_hour_ago = fs::file_time_type::clock::now() - std::chrono::hours(1);
  auto backdate = [&] {
    for (const auto& entry : fs::directory_iterator(folder)) fs::last_write_time(entry.path(), an_hour_ago);
  };
  auto kept = [&](const std::string& name) { return fs::last_write_time(folder / name) == an_hour_ago; };
  struct stat before {}, after {};

  // The same run again: the folder is left alone, and a leftover staging folder is removed.
  backdate();
  fs::create_directories(out() / ("." + name + ".staging.999999/x"));
  ::stat(folder.c_str(), &before);
  const Result same = mechgen(new_run(), scratch);
  ASSERT_EQ(same.exit_code, 0) << same.output;
  const std::string files = std::to_string(new_generation.size());
  EXPECT_NE(same.output.find("is up to date (" + files + " files)"), std::string::npos) << same.output;
  ::stat(folder.c_str(), &after);
  EXPECT_EQ(before.st_ino, after.st_ino) << "the folder was replaced";
  for (const auto& [name, content] : new_generation) EXPECT_TRUE(kept(name)) << name;
  EXPECT_EQ(staging_folders(out(), name), std::vector<std::string>{});

  // One file edited by hand: only that one is rewritten.
  std::ofstream(folder / "energy.hpp", std::ios::app) << "// edited\n";
  backdate();
  const Result one = mechgen(new_run(), scratch);
  ASSERT_EQ(one.exit_code, 0) << one.output;
  EXPECT_NE(one.output.find("(" + std::to_string(new_generation.size() - 1) + " unchanged, kept)"), std::string::npos)
      << one.output;
  EXPECT_EQ(differences(listing(folder), new_generation), "");
  for (const auto& [name, content] : new_generation) EXPECT_EQ(kept(name), name != "energy.hpp") << name;

  // Another option changes every file: all are rewritten.
  backdate();
  ASSERT_EQ(mechgen({"generate", model_file, "--bake", "-o", out().string()}, scratch).exit_code, 0);
  EXPECT_EQ(differences(listing(folder), old_generation), "");
  for (const auto& [name, content] : old_generation) EXPECT_FALSE(kept(name)) << name;
}

}  // namespace

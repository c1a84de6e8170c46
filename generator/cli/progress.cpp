#include "progress.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <unistd.h>

namespace mechgen::cli {

namespace {

using Clock = std::chrono::steady_clock;

constexpr auto delay = std::chrono::seconds(1);           // work shorter than this shows nothing
constexpr auto interval = std::chrono::milliseconds(200);  // redraws at most 5 times a second
constexpr int width = 30;                                  // characters of the bar

/// Test hook (tests/generator/test_cli.cpp): MECHGEN_PROGRESS=always draws the bar whatever
/// stderr is, at every update, and leaves its last line in place.
bool forced() {
  const char* v = std::getenv("MECHGEN_PROGRESS");
  return v != nullptr && std::strcmp(v, "always") == 0;
}

}  // namespace

Progress::Progress(std::string label, std::size_t total, std::string what)
    : label_(std::move(label)), what_(std::move(what)), total_(total), forced_(forced()),
      start_(Clock::now()), last_draw_(start_) {
  enabled_ = forced_ || ::isatty(STDERR_FILENO) == 1;
}

Progress::~Progress() {
  if (!drawn_) return;
  if (forced_) std::fputc('\n', stderr);
  else std::fputs("\r\033[K", stderr);  // erase the bar: the terminal is left as it was
  std::fflush(stderr);
}

void Progress::draw_if_due(std::size_t done) {
  const Clock::time_point now = Clock::now();
  if (!forced_ && (now - start_ < delay || now - last_draw_ < interval)) return;
  last_draw_ = now;
  draw(done);
}

void Progress::draw(std::size_t done) {
  const double seconds = std::chrono::duration<double>(Clock::now() - start_).count();
  if (total_ > 0) {
    const double fraction = done >= total_ ? 1.0 : static_cast<double>(done) / static_cast<double>(total_);
    const int filled = static_cast<int>(fraction * width);
    char bar[width + 1];
    for (int i = 0; i < width; ++i) bar[i] = i < filled ? '#' : '.';
    bar[width] = '\0';
    std::fprintf(stderr, "\r%s [%s] %3d%%  %.0f s", label_.c_str(), bar, static_cast<int>(fraction * 100), seconds);
  } else {
    std::fprintf(stderr, "\r%s: %zu %s  %.0f s", label_.c_str(), done, what_.c_str(), seconds);
  }
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace mechgen::cli

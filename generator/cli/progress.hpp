// A progress bar on stderr for the commands' long work (sample, eval, simulate): shown only when
// stderr is a terminal and the work has run for over a second, redrawn a few times a second,
// and erased when the work is done, so that short runs and redirected output see nothing.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

namespace mechgen::cli {

class Progress {
 public:
  /// `total`: the amount of work in whatever unit update() counts (rows, bytes, steps); 0 when
  /// unknown (the bar then shows the count only). `what` names it: "rows", "steps".
  Progress(std::string label, std::size_t total, std::string what);
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  ~Progress();

  /// `done` units of `total` are done; cheap enough to call for every row.
  void update(std::size_t done) {
    if (enabled_ && (forced_ || (++calls_ & 63u) == 0)) draw_if_due(done);
  }

 private:
  void draw_if_due(std::size_t done);
  void draw(std::size_t done);

  std::string label_, what_;
  std::size_t total_;
  bool enabled_, forced_, drawn_ = false;
  unsigned calls_ = 0;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace mechgen::cli

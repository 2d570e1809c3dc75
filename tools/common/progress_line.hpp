// One progress line on stderr, rewritten in place ("\r"), at most ten times a second; shown
// when stderr is a terminal or when asked for (DESIGN: quiet otherwise).
#pragma once

#include <unistd.h>

#include <chrono>
#include <cstdio>

namespace quadtune::tools {

class ProgressLine {
 public:
  explicit ProgressLine(bool forced) : enabled_(forced || ::isatty(STDERR_FILENO) == 1) {}

  // evaluations of max_evaluations, best cost (and the start's, for the improvement), elapsed.
  void update(int evaluations, int max_evaluations, double best, double start, double elapsed_s) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (shown_ && now - last_ < std::chrono::milliseconds(100) && evaluations < max_evaluations)
      return;
    last_ = now;
    shown_ = true;
    const double rate = elapsed_s > 0.0 ? evaluations / elapsed_s : 0.0;
    const double eta = rate > 0.0 ? (max_evaluations - evaluations) / rate : 0.0;
    const double gain = start > 0.0 ? 100.0 * (1.0 - best / start) : 0.0;
    std::fprintf(
        stderr,
        "\r  %5d/%d evaluations  best J %.6g (%.1f %% below start)  %.1f eval/s  ETA <= %.0f s   ",
        evaluations, max_evaluations, best, gain, rate, eta);
    std::fflush(stderr);
  }

  // A batch of `total` simulations, `done` finished.
  void update_batch(int done, int total, double elapsed_s) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (shown_ && now - last_ < std::chrono::milliseconds(100) && done < total) return;
    last_ = now;
    shown_ = true;
    const double rate = elapsed_s > 0.0 ? done / elapsed_s : 0.0;
    std::fprintf(stderr, "\r  %5d/%d simulations  %.1f /s  ETA %.0f s   ", done, total, rate,
                 rate > 0.0 ? (total - done) / rate : 0.0);
    std::fflush(stderr);
  }

  void finish() {
    if (enabled_ && shown_) std::fprintf(stderr, "\n");
    shown_ = false;
  }

 private:
  bool enabled_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace quadtune::tools

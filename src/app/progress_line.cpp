#include "app/progress_line.hpp"

#include <algorithm>

namespace afm::app {

ProgressLine::ProgressLine(bool enabled, double max_deformation_m)
    : enabled_(enabled), max_deformation_(max_deformation_m) {}

ProgressLine::~ProgressLine() {
  if (drawn_) std::fprintf(stderr, "\n");
}

void ProgressLine::update(double fraction, double force_N) {
  ++points_;
  if (!enabled_) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double f = std::clamp(fraction, 0.0, 1.0);
  char left[32] = "?";
  if (f > 0.01) std::snprintf(left, sizeof left, "%.0f s", elapsed * (1.0 - f) / f);
  std::fprintf(stderr, "\r  %4d points  %5.1f%%  Delta_C = %8.2f nm  F = %10.4g nN  %6.0f s elapsed, ~%s left   ",
               points_, 100.0 * f, f * max_deformation_ * 1e9, force_N * 1e9, elapsed, left);
  drawn_ = true;
}

void ProgressLine::show(const char* text) {
  if (!enabled_) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "\r  %s  %6.0f s elapsed   ", text, elapsed);
  drawn_ = true;
}

} // namespace afm::app

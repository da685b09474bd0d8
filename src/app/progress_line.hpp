#pragma once
// The progress of a long curve on a terminal: one line on stderr, redrawn in place, with the
// points done, Delta_C reached, the force and an estimate of the time left.
#include <chrono>
#include <cstdio>

namespace afm::app {

class ProgressLine {
 public:
  /// Draws nothing unless `enabled` (stderr is a terminal and the run is not quiet).
  ProgressLine(bool enabled, double max_deformation_m);
  ~ProgressLine();
  /// One more point at `fraction` of max_deformation with force `force_N`.
  void update(double fraction, double force_N);
  /// Redraws the line with `text` and the time elapsed (a run that counts other things, e.g. fit's curves).
  void show(const char* text);

 private:
  bool enabled_;
  double max_deformation_;
  int points_ = 0;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

} // namespace afm::app

#pragma once
// Draws a curve folder with validation/plot_curve.py, started without a shell.
#include <string>

namespace afm::app {

struct PlotOutcome {
  bool ran = false;  ///< the plotter was started and exited 0
  std::string why;   ///< when it did not: what went wrong (not found, exit code, signal)
};

/// Runs `python script dir` from an argument vector (posix_spawn; no shell sees `dir`) and
/// waits for it.
PlotOutcome run_plot(const std::string& python, const std::string& script, const std::string& dir);

} // namespace afm::app

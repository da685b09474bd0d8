#pragma once
// The command line's overrides of a case's [run], read as text and checked by the same rules as
// the case file (io::check_run), so `--points 1` fails as `points = 1` does.
#include <string>
#include "model/case.hpp"

namespace afm::app {

struct RunOverrides {
  std::string solver, integrator, continuation; ///< empty: the case's
  std::string points, tolerance, segments, elements; ///< as typed; empty: the case's
  std::string max_solves, time_limit;                ///< the run's budget, as typed ("90 s", "5 min")
  std::string solve_time_limit;                      ///< the bound of one solve, as typed
};

/// Applies `o` to `c.run`. Throws std::invalid_argument naming the option, the value and what is
/// allowed, e.g. `--points -3: must be in 2..100000`.
void apply_overrides(model::Case& c, const RunOverrides& o);

} // namespace afm::app

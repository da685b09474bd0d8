#pragma once
// The budget of one path-following run: a number of equilibrium solves, a wall time, and a
// cancellation flag another thread may set (a sweep, a fit, Python). It is checked before each
// solve, so a solve in progress finishes (its own bound is `--solve-timeout`); once spent it
// stays spent and the curve ends incomplete with the points solved so far.
#include <atomic>
#include <chrono>
#include <string>

namespace afm::path {

/// What ended a curve early from outside the path following.
enum class BudgetStop { None, MaxSolves, TimeLimit, Cancelled };

/// "max_solves", "time_limit", "cancelled" (metadata.json `budget.stopped_by`), "" for None.
const char* budget_stop_name(BudgetStop b);

struct BudgetLimits {
  int max_solves = 0;        ///< equilibrium solves of the run; 0: no bound
  double time_limit = 0.0;   ///< wall seconds of the run; 0: no bound
  const std::atomic<bool>* cancel = nullptr; ///< stop when it reads true; nullptr: none
  bool any() const { return max_solves > 0 || time_limit > 0 || cancel != nullptr; }
};

class RunBudget {
 public:
  explicit RunBudget(const BudgetLimits& limits);
  /// Takes one solve from the budget: false (and stop() set) when the budget is spent.
  bool take();
  BudgetStop stop() const { return stop_; }
  int taken() const { return taken_; }
  /// Why the run ended, naming the budget and its value, e.g. "stopped by the solve budget
  /// (max_solves = 20) after 20 solves"; "" while within it.
  std::string reason() const;

 private:
  BudgetLimits limits_;
  std::chrono::steady_clock::time_point start_;
  int taken_ = 0;
  BudgetStop stop_ = BudgetStop::None;
};

} // namespace afm::path

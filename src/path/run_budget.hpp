#pragma once
// The budget of one path-following run: a number of equilibrium solves, a wall time, a wall time
// per solve, and a cancellation flag another thread may set (a sweep, a fit, Python). The solve
// count is checked before each solve; the clocks and the flag also inside the solve in progress
// (SolveInterrupt, which the solvers poll at every residual and Jacobian evaluation), so that a
// Newton solve on slow integrations cannot hold a fit or a sweep for minutes. Once spent the
// budget stays spent and the curve ends incomplete with the points solved so far.
#include <atomic>
#include <chrono>
#include <string>

namespace afm::path {

/// What ended a curve early from outside the path following.
enum class BudgetStop { None, MaxSolves, TimeLimit, SolveTimeLimit, Cancelled };

/// "max_solves", "time_limit", "solve_time_limit", "cancelled" (metadata.json
/// `budget.stopped_by`), "" for None.
const char* budget_stop_name(BudgetStop b);

struct BudgetLimits {
  int max_solves = 0;            ///< equilibrium solves of the run; 0: no bound
  double time_limit = 0.0;       ///< wall seconds of the run; 0: no bound
  double solve_time_limit = 0.0; ///< wall seconds of any one solve; 0: no bound
  const std::atomic<bool>* cancel = nullptr; ///< stop when it reads true; nullptr: none
  bool any() const { return max_solves > 0 || time_limit > 0 || solve_time_limit > 0 || cancel != nullptr; }
};

/// The bound on the solve in progress: armed by RunBudget::take() before each solve, polled by
/// the solvers (multiple shooting at every residual or Jacobian pass, the FEM at every Newton
/// iteration), which then fail the solve at once with message(). Disarmed, it never trips.
class SolveInterrupt {
 public:
  /// True once the solve's deadline, the run's deadline or the cancel flag is reached; it
  /// stays true until the next arm(). A clock read and an atomic load.
  bool tripped() const;
  BudgetStop cause() const { return cause_; }
  /// "interrupted: ..." naming the bound and its value; "" while not tripped.
  std::string message() const;

 private:
  friend class RunBudget;
  using Clock = std::chrono::steady_clock;
  void arm(Clock::time_point deadline, BudgetStop deadline_cause, const BudgetLimits& limits);
  Clock::time_point deadline_ = Clock::time_point::max();
  BudgetStop deadline_cause_ = BudgetStop::None;
  const std::atomic<bool>* cancel_ = nullptr;
  double time_limit_ = 0.0, solve_time_limit_ = 0.0;
  mutable BudgetStop cause_ = BudgetStop::None;
};

class RunBudget {
 public:
  explicit RunBudget(const BudgetLimits& limits);
  /// Takes one solve from the budget and arms interrupt() for it: false (and stop() set) when
  /// the budget is spent, also where the interrupt ended the solve before.
  bool take();
  /// What ended the run, counting an interrupt that ended the last solve.
  BudgetStop stop() const { return stop_ != BudgetStop::None ? stop_ : interrupt_.cause(); }
  const SolveInterrupt& interrupt() const { return interrupt_; }
  int taken() const { return taken_; }
  /// Why the run ended, naming the budget and its value, e.g. "stopped by the solve budget
  /// (max_solves = 20) after 20 solves"; "" while within it.
  std::string reason() const;

 private:
  BudgetLimits limits_;
  std::chrono::steady_clock::time_point start_;
  int taken_ = 0;
  BudgetStop stop_ = BudgetStop::None;
  SolveInterrupt interrupt_;
};

} // namespace afm::path

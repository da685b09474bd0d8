#include "path/run_budget.hpp"

#include <cstdio>

namespace afm::path {

const char* budget_stop_name(BudgetStop b) {
  switch (b) {
  case BudgetStop::MaxSolves: return "max_solves";
  case BudgetStop::TimeLimit: return "time_limit";
  case BudgetStop::SolveTimeLimit: return "solve_time_limit";
  case BudgetStop::Cancelled: return "cancelled";
  case BudgetStop::None: break;
  }
  return "";
}

bool SolveInterrupt::tripped() const {
  if (cause_ != BudgetStop::None) return true;
  if (cancel_ && cancel_->load(std::memory_order_relaxed)) cause_ = BudgetStop::Cancelled;
  else if (deadline_ != Clock::time_point::max() && Clock::now() >= deadline_) cause_ = deadline_cause_;
  return cause_ != BudgetStop::None;
}

std::string SolveInterrupt::message() const {
  char buf[160];
  switch (cause_) {
  case BudgetStop::SolveTimeLimit:
    std::snprintf(buf, sizeof buf, "interrupted: the solve ran past its time limit (solve_time_limit = %g s)",
                  solve_time_limit_);
    return buf;
  case BudgetStop::TimeLimit:
    std::snprintf(buf, sizeof buf, "interrupted: the run's time budget (time_limit = %g s) ran out during the solve",
                  time_limit_);
    return buf;
  case BudgetStop::Cancelled: return "interrupted: cancelled by the caller during the solve";
  case BudgetStop::MaxSolves:
  case BudgetStop::None: break;
  }
  return "";
}

void SolveInterrupt::arm(Clock::time_point deadline, BudgetStop deadline_cause, const BudgetLimits& limits) {
  deadline_ = deadline;
  deadline_cause_ = deadline_cause;
  cancel_ = limits.cancel;
  time_limit_ = limits.time_limit;
  solve_time_limit_ = limits.solve_time_limit;
  cause_ = BudgetStop::None;
}

RunBudget::RunBudget(const BudgetLimits& limits) : limits_(limits), start_(std::chrono::steady_clock::now()) {}

bool RunBudget::take() {
  if (stop_ == BudgetStop::None) stop_ = interrupt_.cause();
  if (stop_ != BudgetStop::None) return false;
  if (limits_.cancel && limits_.cancel->load(std::memory_order_relaxed)) stop_ = BudgetStop::Cancelled;
  else if (limits_.max_solves > 0 && taken_ >= limits_.max_solves) stop_ = BudgetStop::MaxSolves;
  else if (limits_.time_limit > 0 &&
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count() >= limits_.time_limit)
    stop_ = BudgetStop::TimeLimit;
  if (stop_ != BudgetStop::None) return false;
  ++taken_;
  using Clock = std::chrono::steady_clock;
  Clock::time_point deadline = Clock::time_point::max();
  BudgetStop cause = BudgetStop::None;
  const auto after = [](Clock::time_point t0, double seconds) {
    return t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  };
  if (limits_.time_limit > 0) {
    deadline = after(start_, limits_.time_limit);
    cause = BudgetStop::TimeLimit;
  }
  if (limits_.solve_time_limit > 0) {
    const Clock::time_point d = after(Clock::now(), limits_.solve_time_limit);
    if (d < deadline) {
      deadline = d;
      cause = BudgetStop::SolveTimeLimit;
    }
  }
  interrupt_.arm(deadline, cause, limits_);
  return true;
}

std::string RunBudget::reason() const {
  char buf[200];
  switch (stop()) {
  case BudgetStop::MaxSolves:
    std::snprintf(buf, sizeof buf, "stopped by the solve budget (max_solves = %d) after %d solves", limits_.max_solves,
                  taken_);
    return buf;
  case BudgetStop::TimeLimit:
    std::snprintf(buf, sizeof buf, "stopped by the time budget (time_limit = %g s) after %d solves", limits_.time_limit,
                  taken_);
    return buf;
  case BudgetStop::SolveTimeLimit:
    std::snprintf(buf, sizeof buf,
                  "stopped: solve %d ran past the time limit of one solve (solve_time_limit = %g s)", taken_,
                  limits_.solve_time_limit);
    return buf;
  case BudgetStop::Cancelled:
    std::snprintf(buf, sizeof buf, "cancelled by the caller after %d solves", taken_);
    return buf;
  case BudgetStop::None: break;
  }
  return "";
}

} // namespace afm::path

#include "path/run_budget.hpp"

#include <cstdio>

namespace afm::path {

const char* budget_stop_name(BudgetStop b) {
  switch (b) {
  case BudgetStop::MaxSolves: return "max_solves";
  case BudgetStop::TimeLimit: return "time_limit";
  case BudgetStop::Cancelled: return "cancelled";
  case BudgetStop::None: break;
  }
  return "";
}

RunBudget::RunBudget(const BudgetLimits& limits) : limits_(limits), start_(std::chrono::steady_clock::now()) {}

bool RunBudget::take() {
  if (stop_ != BudgetStop::None) return false;
  if (limits_.cancel && limits_.cancel->load(std::memory_order_relaxed)) stop_ = BudgetStop::Cancelled;
  else if (limits_.max_solves > 0 && taken_ >= limits_.max_solves) stop_ = BudgetStop::MaxSolves;
  else if (limits_.time_limit > 0 &&
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count() >= limits_.time_limit)
    stop_ = BudgetStop::TimeLimit;
  if (stop_ != BudgetStop::None) return false;
  ++taken_;
  return true;
}

std::string RunBudget::reason() const {
  char buf[200];
  switch (stop_) {
  case BudgetStop::MaxSolves:
    std::snprintf(buf, sizeof buf, "stopped by the solve budget (max_solves = %d) after %d solves", limits_.max_solves,
                  taken_);
    return buf;
  case BudgetStop::TimeLimit:
    std::snprintf(buf, sizeof buf, "stopped by the time budget (time_limit = %g s) after %d solves", limits_.time_limit,
                  taken_);
    return buf;
  case BudgetStop::Cancelled:
    std::snprintf(buf, sizeof buf, "cancelled by the caller after %d solves", taken_);
    return buf;
  case BudgetStop::None: break;
  }
  return "";
}

} // namespace afm::path

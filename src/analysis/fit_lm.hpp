#pragma once
// Inside the fit: GSL's trust-region Levenberg-Marquardt on a FitProblem.
#include <functional>
#include <string>
#include <vector>

#include "analysis/fit_problem.hpp"

namespace afm::analysis::detail {

struct LmOutcome {
  std::string status = "failed"; ///< "converged" | "not-converged" | "failed"
  std::string reason;
  std::vector<double> x;         ///< the best point reached
  int iterations = 0;
  int failed_curves = 0;         ///< trial points whose curve failed (steps GSL rejected)
  std::vector<std::vector<double>> J; ///< dF/dx [N per unit of x] at x, J[row][j]
  std::vector<double> F;         ///< model forces at x [N]
};

/// Minimises sum (F_model - F)^2 from x0 (docs/fitting.md: LM settings, convergence tests).
/// `on_iteration(iteration, rms_N)` after every accepted step. `stall_rss` [N^2], when > 0:
/// converged once three iterations together lower sum r^2 by less than it (a caller that knows
/// the noise sigma passes a fraction of sigma^2: a gain no test could tell from noise).
LmOutcome levenberg_marquardt(FitProblem& problem, std::vector<double> x0, int max_iterations,
                              const std::function<void(int, double)>& on_iteration = {}, double stall_rss = 0);

/// The standard errors of x: sqrt of the diagonal of s^2 (J^T J)^-1 with s^2 = sum r^2 / (n - p),
/// r and J in any common force unit; empty when J^T J is singular (condition beyond 1e14).
std::vector<double> internal_stderr(const std::vector<std::vector<double>>& J, const std::vector<double>& r);

} // namespace afm::analysis::detail

#pragma once
// KINSOL (Newton with line search, dense direct linear solver) on a residual that also
// returns its exact Jacobian. The caller scales the unknowns and residuals itself
// (KINSOL's scaling vectors change only norms: SUNDIALS-NOTES.md).
#include <functional>
#include <Eigen/Dense>
#include "path/equilibrium_solver.hpp"

namespace afm::shooting {

struct NewtonSettings {
  double fnormtol = 1e-9;   ///< max-norm of the scaled residual at convergence
  double scsteptol = 1e-14; ///< smallest scaled step
  int max_iterations = 40;
  double max_newton_step = 1e4;
  bool full_steps_first = true; ///< try undamped Newton before the line search
  int full_step_iterations = 12;
};

/// Residual and (when J != nullptr) Jacobian at u. Returns 0, > 0 recoverable, < 0 fatal.
using ResidualFunction = std::function<int(const Eigen::VectorXd& u, Eigen::VectorXd& F, Eigen::MatrixXd* J)>;

path::SolveSummary kinsol_solve(const ResidualFunction& fn, Eigen::VectorXd& u, const NewtonSettings& s);

} // namespace afm::shooting

#pragma once
// KINSOL on a residual with an exact (or reusable) Jacobian. The linear algebra is ours: a
// SUNLinearSolver whose set-up factorises the Jacobian that NewtonSystem::jacobian returns, so
// that the Jacobian can come from data of an earlier point (modified Newton) and the last
// factorisation outlives the solve (tangent predictor, parameter derivatives). The caller
// scales the unknowns and residuals itself (KINSOL's scaling vectors change only norms:
// SUNDIALS-NOTES.md).
//
// Policy (NewtonSettings):
//  1. modified Newton from the guess, the Jacobian assembled once from the system's cached data
//     (for multiple shooting: the segment propagators of the last Jacobian pass, with the
//     current start conditions and control row), refreshed by KINSOL every
//     `reuse_setup_interval` iterations, at most `reuse_iterations` iterations;
//  2. where that fails: full Newton steps (a fresh Jacobian every iteration);
//  3. where those fail: Newton with KINSOL's line search, from the same guess (unless
//     `line_search_last` is off: a trial the caller can replace by a cheaper one).
// The residual max-norm at the returned point decides success in every attempt. With
// `divergence_factor`, an attempt also ends (as failed) once that norm has grown beyond the
// factor times its value at the guess.
#include <Eigen/Dense>
#include "path/equilibrium_solver.hpp"

namespace afm::shooting {

struct NewtonSettings {
  double fnormtol = 1e-9;   ///< max-norm of the scaled residual at convergence
  /// A KINSOL that stops short (line search failed, step too small, iteration limit) is still
  /// accepted where the residual is within this factor of fnormtol (the solve's flags then say
  /// path::kSolveLoosened): a start already converged, or a residual at the integration noise.
  double accept_factor = 10.0;
  double scsteptol = 1e-14; ///< smallest scaled step
  int max_iterations = 40;
  double max_newton_step = 1e4;
  bool reuse_jacobian = true;   ///< attempt 1 (modified Newton from cached data)
  int reuse_iterations = 10;
  int reuse_setup_interval = 5; ///< a fresh Jacobian after this many iterations of attempt 1
  bool full_steps_first = true; ///< attempt 2 before the line search
  int full_step_iterations = 12;
  bool line_search_last = true; ///< attempt 3; false: the solve fails where attempts 1-2 did
  /// > 0: an attempt fails as soon as the residual's max-norm exceeds this times its value at
  /// the attempt's guess (a Newton iteration running away; for trials that a shorter step can
  /// replace). 0: off.
  double divergence_factor = 0.0;
};

/// The equations Newton solves, in scaled unknowns x. Return codes: 0, > 0 recoverable
/// (the point left the model's domain), < 0 fatal.
class NewtonSystem {
 public:
  virtual ~NewtonSystem() = default;
  virtual int residual(const Eigen::VectorXd& x, Eigen::VectorXd& F) = 0;
  /// The Jacobian at x: exact when `fresh`, else possibly assembled from cached data of an
  /// earlier point (has_cached_jacobian() tells whether there is any).
  virtual int jacobian(const Eigen::VectorXd& x, bool fresh, Eigen::MatrixXd& J) = 0;
  virtual bool has_cached_jacobian() const = 0;
};

/// The factorised Jacobian of the last set-up.
struct NewtonFactorisation {
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  bool valid = false;
};

struct NewtonReport {
  int jacobians = 0, stale_jacobians = 0, residuals = 0;
  int accurate_rescues = 0; ///< solves that needed residuals from Jacobian passes (multiple shooting)
};

/// Solves sys(x) = 0 from the guess in x. On return `factors` holds the factorisation of the
/// last Jacobian set up (of the converged attempt when the solve succeeds).
path::SolveSummary kinsol_solve(NewtonSystem& sys, Eigen::VectorXd& x, const NewtonSettings& s,
                                NewtonFactorisation& factors, NewtonReport* report = nullptr);

} // namespace afm::shooting

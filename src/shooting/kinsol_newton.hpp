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
//     `reuse_setup_interval` iterations or where an iteration reduces ||F|| by less than the
//     factor `refresh_reduction`, at most `reuse_iterations` iterations (optionally with
//     good-Broyden rank-one updates of the inverse between refreshes, `broyden`); the attempt
//     iterates on to `reuse_target` times the tolerance;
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
  /// Attempt 1 asks for a fresh Jacobian where an iteration leaves more than this fraction of
  /// ||F|| (KINSOL's residual monitoring with a constant omega, its own omega_max). KINSOL's
  /// own omega falls from 0.9 towards 1e-5 as ||F|| nears fnormtol, which refreshes at nearly
  /// every iterate just above the tolerance, where one more cheap iteration would do. A
  /// stricter constant (0.2) refreshes more often far from the root and sent the thinnest row
  /// of the regime map (kb^ = 3e-6) past its buckling point (docs/benchmarks.md, fifth round).
  double refresh_reduction = 0.9;
  /// Attempt 1's reused inverse gets a good-Broyden update after every iteration, H <- (I + v
  /// s^T) H with s the step and v from the secant condition H y = s (Kelley, Iterative Methods
  /// for Linear and Nonlinear Equations, section 7.3; product form, the LU kept): the modified
  /// iteration's linear rate becomes superlinear, and fewer refreshes are needed. Off by
  /// default: on the manufacturer's Definity shell (kb^ = 6.3e-7, cases/definity_manufacturer.toml)
  /// whose adhesive approach passes nearly coincident equilibria, the Broyden iterates end on
  /// another of them than modified Newton's, and that branch stalls at a pole-height fold 2 nm
  /// before the curve's end (docs/benchmarks.md, fifth round); it saves 5-10 % elsewhere.
  bool broyden = false;
  /// Attempt 1 iterates on to this fraction of fnormtol (success is still judged at fnormtol):
  /// its iterations cost a residual pass each, and a point left just under the tolerance by a
  /// reused Jacobian is less accurate than one a fresh Newton step ends at (the derivative
  /// checks of docs/derivatives.md difference such points).
  double reuse_target = 0.1;
  /// Below fnormtol, attempt 1 ends at its best iterate once an iteration leaves more than this
  /// fraction of ||F|| (a residual at its integration noise does not fall further).
  double polish_reduction = 0.5;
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

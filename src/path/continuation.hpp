#pragma once
// Path following over the cantilever position (NUMERICS.md "Getting onto the curve"):
//  1. approach with the pole gap as control, from a few deltaA down to deltaA;
//  2. the north-pole height as control from there on (it passes the adhesive jump and the
//     force drop at buckling, where z_cs alone is ill-posed), falling back to z_cs control
//     when a pole-height step fails;
//  3. the zero-force position as a root on the contact branch (Illinois iteration), which
//     defines Delta_C = z_cs(F = 0) - z_cs, eqn (7);
//  4. until Delta_C reaches the requested maximum (the last point solved exactly there) or F
//     the requested maximum force.
// Events: the buckling point, where the linear (Reissner) branch turns into the curved-down
// (Pogorelov) one: the start of the first interval whose slope dF/dDelta_C falls below 70 % of
// the largest slope so far (ContinuationPolicy::buckling_slope_drop), confirmed once the contact becomes a ring around a dimple (pole gap
// above the smallest gap by more than the potential's range). Separately: the first ring
// contact and the first change of sign of the pole curvature (with a thin film the pole can
// dimple inside it long before the shell buckles).
#include <functional>
#include <optional>
#include <string>
#include <vector>
#include "model/model.hpp"
#include "path/continuation_policy.hpp"
#include "path/equilibrium_solver.hpp"
#include "path/run_budget.hpp"
#include "path/wall_homotopy.hpp"

namespace afm::path {

/// How the contact branch is followed: natural steps in the north-pole height (falling back
/// to z_cs), or pseudo-arclength steps in (solution, z_cs), which pass folds in z_cs.
enum class Continuation { Natural, Arclength };

struct PathSettings {
  Continuation continuation = Continuation::Natural;
  double max_deformation = 0.05;        ///< Delta_C^ at which the curve ends
  std::optional<double> max_force;      ///< F^ at which it ends earlier
  /// End the curve (complete) at the point that confirms the buckling event: no post-buckling
  /// branch (a regime map needs only whether and where the shell buckles, docs/sweeps.md).
  bool stop_at_buckling = false;
  /// The zero-force state of a neighbouring model with the same unknowns (a sweep's predecessor,
  /// docs/sweeps.md "Warm starts"): solved at its north-pole height, then settled to F = 0,
  /// instead of the approach from the sphere (no approach points then); where that fails, the
  /// approach as without it. Adhesive symmetric walls only; nullptr: none.
  const Eigen::VectorXd* warm_start = nullptr;
  int points = 100;                     ///< target number of points on the contact branch
  int approach_steps = 8;
  int max_halvings = 8;
  bool tangent_predictor = true;        ///< natural steps: the solver's tangent where it has one
  /// Natural steps: the quadratic through the last three points, ahead of the tangent (its error
  /// O(h^3) against the tangent's and the secant's O(h^2); docs/formulation.md section 9).
  bool quadratic_predictor = true;
  std::function<void(double fraction, const Observables&)> progress;
  /// Solvers for the blended models of the wall homotopy (walls that differ); without it such
  /// arrangements are approached by arclength from equal films, which rarely reaches contact.
  SolverFactory solver_for;
  /// One line per solve (phase, control, outcome), for `afmshell curve --verbose`.
  std::function<void(const std::string&)> log;
  /// Solves, wall time and a cancellation flag ([run] max_solves / time_limit, --max-solves /
  /// --time-limit): spent, the curve ends incomplete with the points so far and
  /// ForceCurve::budget_stop naming it.
  BudgetLimits budget;
  /// The path follower's step sizes, guards and event thresholds (path/continuation_policy.hpp).
  ContinuationPolicy policy;
};

struct CurvePoint {
  Observables obs;
  double delta_c = 0.0;   ///< Delta_C^ of eqn (7)
  ControlKind control = ControlKind::PoleHeight;
  unsigned solve_flags = 0; ///< SolveFlag bits of the solve that gave this point
  Eigen::VectorXd u;
};

struct CurveEvent {
  bool found = false;
  double delta_c = 0.0, force = 0.0;
  size_t index = 0; ///< into ForceCurve::points
};

struct ForceCurve {
  std::vector<CurvePoint> approach;  ///< before the zero-force point (Delta_C < 0)
  std::vector<CurvePoint> points;    ///< contact branch, from F = 0 on
  double z_cs_zero = 0.0;            ///< z_cs^ at F = 0
  bool complete = false;
  std::string reason;                ///< why the curve ended
  CurveEvent buckling;               ///< end of the Reissner branch (see record_contact)
  CurveEvent ring_contact;           ///< first point whose contact is a ring around a dimple
  CurveEvent curvature_sign_change;  ///< first negative pole curvature
  std::vector<double> limit_points;  ///< Delta_C^ where z_cs reversed (folds in z_cs, where the
                                     ///< Jacobian under z_cs control is singular)
  int solves = 0, failed_solves = 0;
  bool warm_start_failed = false; ///< PathSettings::warm_start given but not used (the approach ran)
  Continuation continuation = Continuation::Natural; ///< how the contact branch was followed
  BudgetStop budget_stop = BudgetStop::None;         ///< the budget that ended the curve, if one did
};

ForceCurve trace_curve(EquilibriumSolver& solver, const model::Model& m, const PathSettings& s);

/// A shape asked for at Delta_C^ = requested.
struct Snapshot {
  double requested = 0.0;
  double at = 0.0;        ///< Delta_C^ of the shape given (requested, or the nearest point's own)
  bool exact = false;     ///< solved at exactly `requested` (or a curve point lies there)
  bool written = false;   ///< `profile` holds a shape
  std::string failure;    ///< why the exact solve or the profile failed ("" when neither did)
  Profile profile;
};

/// Shapes at the requested Delta_C^ values, each solved at exactly that cantilever position
/// from the nearest point of the curve (with `solve` false, no solve: the nearest point's);
/// where that solve fails or its state is not acceptable (path/acceptance.hpp, as for the
/// curve's points), the nearest point's own shape with its own Delta_C^ and the failure said.
/// One entry per request (none when the curve has no point).
std::vector<Snapshot> snapshot_profiles(EquilibriumSolver& solver, const model::Model& m, const ForceCurve& curve,
                                        const std::vector<double>& delta_c, bool solve = true);

} // namespace afm::path

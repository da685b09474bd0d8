#pragma once
// Internal to src/path/: the state of one continuation run (path::trace_curve), shared by the
// files that implement its parts, one job each:
//   tracer.cpp            the run (approach, then one branch follower) and one checked solve
//   approach.cpp          the four ways onto the contact branch
//   zero_force.cpp        the zero-force root (Delta_C = 0 of eqn 7)
//   branch_natural.cpp    natural steps in the north-pole height (z_cs as the fallback)
//   branch_arclength.cpp  pseudo-arclength steps in (solution, z_cs)
//   events.cpp            recording a contact point: limit points, ring contact, buckling, the
//                         first negative pole curvature; the ends (max_deformation, max_force,
//                         a stall)
//   acceptance.cpp        what an accepted state must satisfy (path/acceptance.hpp)
#include <string>
#include <vector>
#include "model/model.hpp"
#include "path/continuation.hpp"

namespace afm::path::detail {

/// One continuation run: keeps the solver, settings and bookkeeping together.
class Tracer {
 public:
  Tracer(EquilibriumSolver& solver, const model::Model& m, const PathSettings& s, RunBudget& budget)
      : solver_(solver), m_(m), s_(s), p_(s.policy), budget_(budget) {
    solver_.set_interrupt(&budget_.interrupt());
  }

  ForceCurve run();

 private:
  // tracer.cpp
  void follow();
  /// One solve under c from a predictor built on `history` (newest first), checked by
  /// path::acceptable; counted in the curve's solves and failed solves.
  bool solve_at(const Control& c, const std::vector<const CurvePoint*>& history, CurvePoint& out,
                std::string& why);
  void log_solve(const Control& c, const SolveSummary& sum, const Observables* o) const;
  /// u at c.value on the quadratic through the three newest points of `history`; false (u left
  /// alone) where there are fewer or their controls do not run monotonically towards c.value.
  bool quadratic_prediction(const Control& c, const std::vector<const CurvePoint*>& history, Eigen::VectorXd& u) const;

  // approach.cpp
  bool approach_adhesive(std::vector<CurvePoint>& approach);
  bool approach_repulsive(std::vector<CurvePoint>& approach);
  bool approach_by_arclength(std::vector<CurvePoint>& approach);
  bool approach_by_wall_homotopy();
  /// PathSettings::warm_start solved at its own north-pole height, then settle_zero_force.
  bool approach_from_warm_start();

  // zero_force.cpp
  bool find_zero_force(ControlKind kind, const CurvePoint& before, const CurvePoint& after, CurvePoint& root);
  /// From a state near F = 0 on the contact family: a bracket in the north-pole height and the
  /// zero-force root, recorded as the first contact point.
  bool settle_zero_force(const CurvePoint& start);
  /// The zero-force root between two points whose forces differ in sign (either order), under
  /// the given control, recorded as the first contact point; it defines Delta_C = 0.
  bool record_zero_force(ControlKind kind, const CurvePoint& a, const CurvePoint& b);

  // branch_natural.cpp
  void run_natural_branch();

  // branch_arclength.cpp
  /// One pseudo-arclength step from the last two points a, b of a path: the secant predictor
  /// b + alpha (b - a) and Keller's condition through it. alpha is halved on failure (down to
  /// a floor) and the step rejected when it moves z_cs by more than max_dz. direction, where
  /// given, replaces the secant's direction (at the secant's length).
  bool arclength_step(const CurvePoint& a, const CurvePoint& b, double& alpha, double max_dz, CurvePoint& out,
                      std::string& why, const Eigen::VectorXd* direction = nullptr);
  bool run_arclength_branch();

  // events.cpp
  void record_contact(CurvePoint p);
  /// The last three recorded points bracket an extremum of Delta_C along the path (a limit
  /// point): refined to the vertex of the parabola through them (arclength continuation).
  void refine_limit_point();
  /// The contact branch's ends shared by both continuations. p beyond max_deformation: the
  /// last point solved exactly there (from p or `last`) is recorded and the curve complete;
  /// otherwise false and p is left to the caller.
  bool finish_at_max_deformation(CurvePoint& p, const CurvePoint& last);
  /// The last recorded point's F past max_force, or the buckling event found with
  /// stop_at_buckling: the curve is complete.
  bool reached_max_force();
  /// Stall exit: policy.stall_points accepted points that moved Delta_C by less than one target
  /// step in all.
  bool stalled(size_t& mark, double& mark_dc, double target, const char* steps);

  EquilibriumSolver& solver_;
  const model::Model& m_;
  const PathSettings& s_;
  const ContinuationPolicy& p_;
  RunBudget& budget_;      ///< shared with the wall homotopy's tracer of the symmetric arrangement
  ForceCurve curve_;
  double max_slope_ = 0.0; ///< largest dF/dDelta_C of an interval so far (buckling criterion)
  CurveEvent candidate_;   ///< slope drop awaiting confirmation by a ring contact
};

} // namespace afm::path::detail

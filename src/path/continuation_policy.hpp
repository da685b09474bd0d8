#pragma once
// The numbers the path follower (path/continuation.cpp) decides with, named (issue 10 item 4).
// Units: deltaA is the range of the wall's potential (eqn 3, the smaller of the two walls' where
// both matter), "target" the step in Delta_C^ the curve aims at (max_deformation / (points - 1)),
// R0 the shell radius; "-" a pure number. The defaults are the values the path follower was
// tuned with on the paper's cases and the teaching cases; none is specific to one case.

namespace afm::path {

struct ContinuationPolicy {
  // --- Approach with an adhesive film (NUMERICS.md "Getting onto the curve") ---
  /// [deltaA] first pole gap: far enough out that the film barely deforms the sphere
  double approach_start_gap = 3.0;
  /// [deltaA] largest pole-height step toward F = 0: several steps per potential range
  double approach_max_step = 0.2;
  /// [deltaA] first pole-height step (or the target step, if smaller)
  double approach_first_step = 0.1;
  /// [deltaA] smallest pole-height step before arclength takes over (a fold in the pole height)
  double approach_min_step = 1e-4;
  /// [-] growth of an approach step after a success
  double approach_growth = 1.5;
  /// [-] most approach steps of one kind (a guard against a loop, never reached on a sane case)
  int approach_guard = 2000;
  /// [deltaA] largest z_cs move of one arclength approach step (stays inside the film's range)
  double approach_arclength_max_dz = 0.2;
  /// [-] the arclength approach aims at this fraction of approach_arclength_max_dz per step
  double approach_arclength_aim = 0.8;
  /// [-] largest arclength step factor alpha of the approach
  double approach_arclength_max_alpha = 1.5;
  /// [deltaA] south-pole film beyond which the approach has left the substrate (wrong bridge)
  double left_substrate_film = 5.0;

  // --- Wall homotopy (path/wall_homotopy.hpp) and the zero-force point after it ---
  /// [-] first step in the blending parameter t
  double homotopy_first_dt = 0.05;
  /// [-] smallest step in t before the homotopy gives up
  double homotopy_min_dt = 1e-4;
  /// [-] largest step in t
  double homotopy_max_dt = 0.25;
  /// [-] growth of the step in t after a success
  double homotopy_growth = 2.0;
  /// [deltaA] first pole-height step toward F = 0 after the homotopy
  double settle_first_step = 0.02;
  /// [deltaA] smallest such step
  double settle_min_step = 1e-6;
  /// [-] most such steps
  int settle_guard = 200;

  // --- Purely repulsive walls (eqn 2: Delta_C from geometric contact) ---
  /// [-] first pole gap where the force on the undeformed sphere is this fraction of eqn (13b)'s
  /// force at the end of the curve
  double repulsive_start_force = 1e-4;
  /// [-] factor of the pole gap per approach step
  double repulsive_gap_factor = 0.7;
  /// [-] most approach steps
  int repulsive_guard = 200;

  // --- Zero-force root (Illinois iteration), Delta_C = 0 of eqn (7) ---
  /// [-] force scale: eqn (17b) at this fraction of max_deformation
  double root_force_scale_at = 0.5;
  /// [force scale] |F| at which the root is converged (far below the curve's forces)
  double root_force_tol = 1e-12;
  /// [R0] bracket width or last move of the control at which the root is converged
  double root_control_tol = 1e-12;
  /// [-] most iterations
  int root_max_iterations = 60;
  /// [force scale] |F| of the best iterate still accepted when the iteration ends unconverged
  double root_accept_force = 1e-5;

  // --- Contact branch, natural continuation (north-pole height, z_cs as the fallback) ---
  /// [target] z_cs step of the fallback when every halved pole-height step failed
  double fallback_zcs_step = 0.25;
  /// [-] the next pole-height step is rescaled toward the target change of Delta_C, by at most
  /// this factor down ...
  double step_shrink_limit = 0.5;
  /// [-] ... and this factor up
  double step_grow_limit = 2.0;
  /// [-] growth of a step that did not advance Delta_C
  double step_growth_unadvanced = 1.5;
  /// [target] largest pole-height step (the buckling region moves Delta_C fast)
  double max_step = 50.0;
  /// [points] steps allowed per target point, with at least 10 points (a guard against a loop)
  int steps_per_point = 50;

  // --- Stall detection (both continuations) ---
  /// [-] accepted points between two checks that Delta_C advanced by one target step
  int stall_points = 50;

  // --- Contact branch, pseudo-arclength continuation ---
  /// [target] largest z_cs move of one arclength step
  double arclength_max_dz = 4.0;
  /// [target] smallest first (natural) step off the zero-force point
  double arclength_first_min_step = 1e-4;
  /// [-] cos of the secant's turn below which a step is not lengthened (near a fold)
  double turn_hold = 0.98;
  /// [-] cos of the turn below which the next step is shortened
  double turn_shrink = 0.95;
  /// [-] that shortening factor
  double turn_shrink_factor = 0.7;
  /// [-] lengthening factor of a straight, unhalved step
  double arclength_grow = 2.0;
  /// Where an arclength step fails at every halving of the secant, try it once more (halved as
  /// before) along the tangent at the last point (the solver's factorised Jacobian of that
  /// point's solve); off: the curve stops there (branch_arclength.cpp).
  bool arclength_tangent_retry = true;
  /// An arclength step that can still be halved is solved as a trial (Control::trial): where
  /// it fails, the shorter step is tried at once instead of the solver's fallbacks.
  bool arclength_trial_solves = true;

  // --- Branch guard of an arclength step (Keller's hyperplane cutting another branch) ---
  /// [-] largest corrector move, as a fraction of the predicted step
  double guard_corrector = 0.5;
  /// [-] smallest cos between the new and the old secant ...
  double guard_secant_cos = 0.9;
  /// [-] ... checked for this many halvings (after them a jump keeps its size, a bend its angle)
  int guard_secant_halvings = 4;

  // --- Events ---
  /// [-] buckling candidate: an interval's dF/dDelta_C below this fraction of the largest so far
  double buckling_slope_drop = 0.7;
  /// [R0] Delta_C^ decrease that counts as a reversal (a limit point), above roundoff
  double reversal_tol = 1e-12;
};

} // namespace afm::path

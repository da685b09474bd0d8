#pragma once
// One force-deformation curve of a case, traced as `afmshell curve` traces it and handed back
// in SI: the building block of the fit, the estimators' tests, the sweeps and the diagnosis.
#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "model/case.hpp"
#include "model/model.hpp"
#include "path/continuation.hpp"

namespace afm::sim {

/// A zero-force state and the solver settings it was solved with (the unknowns' layout).
struct WarmStart {
  Eigen::VectorXd state;
  nlohmann::json solver_settings;
};

struct SimulateOptions {
  /// Called after every equilibrium solve with the fraction of max_deformation reached.
  std::function<void(double fraction)> progress;
  std::function<void(const std::string&)> log; ///< one line per solve (afmshell curve --verbose)
  /// Case keys whose derivatives dF/dkey at fixed Delta_C are wanted along the contact branch
  /// (sim/curve_derivatives.hpp); a one-wall key on a symmetric case traces pole to pole.
  std::vector<std::string> derivatives;
  /// Set to true by another thread to stop the curve at its next solve (a sweep or a fit that
  /// gives up, Python's interrupt): the curve comes back incomplete with the points so far.
  const std::atomic<bool>* cancel = nullptr;
  /// End the curve, complete, at the point that confirms the buckling event
  /// (path::PathSettings::stop_at_buckling).
  bool stop_at_buckling = false;
  /// A neighbouring case's zero-force state (SimulatedCurve::zero_force_state) and the solver
  /// settings it was solved with: used as path::PathSettings::warm_start when this case's
  /// solver settings are the same (the same unknowns), else ignored.
  const WarmStart* warm_start = nullptr;
};

struct SimulatedCurve {
  model::Model model;
  path::ForceCurve curve;             ///< dimensionless, as traced
  std::vector<double> delta_c_m;      ///< contact branch, Delta_C [m] (eqn 7), from F = 0 on
  std::vector<double> force_N;        ///< [N], positive repulsive
  std::vector<double> approach_delta_c_m, approach_force_N; ///< before the zero-force point (Delta_C < 0)
  bool complete = false;
  std::string reason;
  std::optional<double> buckling_delta_c_m, buckling_force_N;
  /// dF/dkey [N per SI unit of the key] at each contact-branch point, one row per
  /// SimulateOptions::derivatives key in its order; empty without derivatives or when the
  /// curve has no point. derivative_error says why they are missing when the curve has points.
  std::vector<std::vector<double>> dforce;
  std::string derivative_error;
  std::string solver;
  nlohmann::json solver_settings;
  double seconds = 0;
  /// SimulateOptions::warm_start was used (the approach was skipped); false when none was given,
  /// its solver settings differed or its solve failed (the approach ran).
  bool warm_started = false;

  /// The solution at the zero-force point (the contact branch's first point) with the solver
  /// settings, to warm-start a neighbouring case; empty state without a contact branch.
  WarmStart zero_force_state() const;

  /// The largest Delta_C [m] up to which delta_c_m rises monotonically from the first point
  /// (past a snap-back the curve is not a function of Delta_C).
  double monotone_end_m() const;
  /// F [N] at Delta_C [m] by monotone cubic (Steffen) interpolation over the monotone part of
  /// the contact branch and, for Delta_C < 0, the approach. nullopt outside the curve.
  std::optional<double> force_at(double delta_c_m) const;
  /// force_at for each value; throws std::runtime_error naming the first value outside.
  std::vector<double> forces_at(const std::vector<double>& delta_c_m) const;
};

/// Traces the case's curve with the case's [run] settings (solver, integrator, points,
/// tolerance, continuation, max_deformation, max_force). Throws std::invalid_argument for an
/// inconsistent case (make_model); a curve that stops early is returned with complete = false
/// and its reason.
SimulatedCurve simulate(const model::Case& c, const SimulateOptions& options = {});

} // namespace afm::sim

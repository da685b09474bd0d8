// The run of one continuation (path/tracer.hpp): onto the contact branch, then along it; and
// the one checked solve every part of it goes through.
#include "path/tracer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include "path/acceptance.hpp"

namespace afm::path::detail {

void Tracer::log_solve(const Control& c, const SolveSummary& sum, const Observables* o) const {
  if (!s_.log) return;
  static const char* names[] = {"z_cs", "pole gap", "pole height", "south pole", "arclength"};
  char line[256];
  if (o)
    std::snprintf(line, sizeof line, "solve %-11s = %.9g: ok, %d iterations; z_cs %.9g F %.6g south pole %.6g",
                  names[static_cast<int>(c.kind)], c.value, sum.iterations, o->z_cs, o->force, o->south_pole_height);
  else
    std::snprintf(line, sizeof line, "solve %-11s = %.9g: FAILED after %d iterations (", names[static_cast<int>(c.kind)],
                  c.value, sum.iterations);
  s_.log(o ? std::string(line) : line + sum.message + ")");
}

bool Tracer::quadratic_prediction(const Control& c, const std::vector<const CurvePoint*>& history,
                                  Eigen::VectorXd& u) const {
  if (history.size() < 3) return false;
  const double x = c.value;
  const double c1 = solver_.control_value(c.kind, history[0]->u);
  const double c2 = solver_.control_value(c.kind, history[1]->u);
  const double c3 = solver_.control_value(c.kind, history[2]->u);
  // x beyond c1 beyond c2 beyond c3 in one direction: an extrapolation, no turn in between
  if (!((x < c1 && c1 < c2 && c2 < c3) || (x > c1 && c1 > c2 && c2 > c3))) return false;
  // Lagrange's basis at x
  const double l1 = (x - c2) * (x - c3) / ((c1 - c2) * (c1 - c3));
  const double l2 = (x - c1) * (x - c3) / ((c2 - c1) * (c2 - c3));
  const double l3 = (x - c1) * (x - c2) / ((c3 - c1) * (c3 - c2));
  Eigen::VectorXd q = l1 * history[0]->u + l2 * history[1]->u + l3 * history[2]->u;
  if (!q.allFinite()) return false;
  u = std::move(q);
  return true;
}

bool Tracer::solve_at(const Control& c, const std::vector<const CurvePoint*>& history, CurvePoint& out,
                      std::string& why) {
  Eigen::VectorXd u;
  if (c.kind == ControlKind::Arclength) {
    u = c.origin;
  } else if (history.empty()) {
    u = solver_.sphere_guess(c);
  } else {
    // The quadratic through the last three points where the history has three, monotone in
    // the control; else the tangent from the last solve's Jacobian where the solver has one for
    // this point and control; else the secant through the last two points.
    u = history[0]->u;
    const double c1 = solver_.control_value(c.kind, history[0]->u);
    Eigen::VectorXd du;
    const bool quadratic = s_.quadratic_predictor && quadratic_prediction(c, history, u);
    if (!quadratic && s_.tangent_predictor && solver_.tangent(c, history[0]->u, du)) {
      u += du * (c.value - c1);
    } else if (!quadratic && history.size() > 1) {
      const double c2 = solver_.control_value(c.kind, history[1]->u);
      if (std::abs(c1 - c2) > 1e-14) u += (history[0]->u - history[1]->u) * ((c.value - c1) / (c1 - c2));
    }
  }
  if (!budget_.take()) {
    why = budget_.reason();
    return false;
  }
  ++curve_.solves;
  SolveSummary sum = solver_.solve(c, u);
  unsigned retried = 0;
  if (!sum.ok && !history.empty() && !c.trial) { // retry from the last point itself
    u = history[0]->u;
    sum = solver_.solve(c, u);
    retried = kSolveRetried;
  }
  if (!sum.ok) {
    ++curve_.failed_solves;
    why = sum.message;
    log_solve(c, sum, nullptr);
    return false;
  }
  try {
    out.obs = solver_.observe(u);
  } catch (const std::exception& e) {
    ++curve_.failed_solves;
    why = e.what();
    return false;
  }
  log_solve(c, sum, &out.obs);
  if (!acceptable(out.obs, m_, why)) {
    ++curve_.failed_solves;
    if (s_.log) s_.log("  rejected: " + why);
    return false;
  }
  out.u = u;
  out.control = c.kind;
  out.solve_flags = sum.flags | retried;
  return true;
}

ForceCurve Tracer::run() {
  curve_.continuation = s_.continuation;
  follow();
  // A spent budget makes every later solve fail at once, whatever stage the run was in: the
  // stage's own reason would blame the physics.
  if (!curve_.complete && budget_.stop() != BudgetStop::None) {
    curve_.budget_stop = budget_.stop();
    curve_.reason = budget_.reason() + "; " + std::to_string(curve_.points.size()) + " points kept";
  }
  return curve_;
}

void Tracer::follow() {
  std::vector<CurvePoint> approach;
  const bool adhesive = m_.cantilever.potential.kind == model::PotentialKind::AttractiveRepulsive;
  const bool warm = adhesive && s_.warm_start && approach_from_warm_start();
  if (s_.warm_start && !warm) curve_.reason.clear(), curve_.warm_start_failed = true;
  const bool ok = warm || (adhesive ? approach_adhesive(approach) : approach_repulsive(approach));
  for (auto& p : approach) p.delta_c = curve_.z_cs_zero - p.obs.z_cs;
  approach.erase(std::remove_if(approach.begin(), approach.end(), [](const CurvePoint& p) { return p.delta_c >= 0; }),
                 approach.end());
  curve_.approach = std::move(approach);
  if (!ok) return;
  if (s_.continuation == Continuation::Arclength) {
    run_arclength_branch();
    return;
  }
  run_natural_branch();
}

} // namespace afm::path::detail

#pragma once
// Trace a force curve of a dimensional case with the shooting solver (tests only).
#include <algorithm>
#include <memory>
#include <string>
#include "analysis/slope_fit.hpp"
#include "model/model.hpp"
#include "path/continuation.hpp"
#include "shooting/multiple_shooting.hpp"

namespace afm::testcases {

struct Traced {
  model::Model model;
  std::unique_ptr<shooting::ShootingSolver> solver;
  path::ForceCurve curve;
  double step = 0; ///< the path's target Delta_C^ step
};

/// With explicit solver settings (max_pole_deformation is set from the case); walls that
/// differ are reached through the wall homotopy.
inline std::unique_ptr<Traced> trace(const model::Case& c, int points, shooting::ShootingSettings s,
                                     path::Continuation continuation = path::Continuation::Natural) {
  auto t = std::make_unique<Traced>();
  t->model = model::make_model(c);
  s.max_pole_deformation = 0.5 * c.run.max_deformation / c.shell.radius;
  t->solver = std::make_unique<shooting::ShootingSolver>(t->model, s);
  path::PathSettings ps;
  ps.max_deformation = c.run.max_deformation / c.shell.radius;
  ps.points = points;
  ps.continuation = continuation;
  t->step = ps.max_deformation / std::max(1, points - 1);
  ps.solver_for = [s](const model::Model& mt) -> std::unique_ptr<path::EquilibriumSolver> {
    shooting::ShootingSettings st = s; // the wall homotopy's blended models, pole to pole
    st.force_pole_to_pole = true;
    return std::make_unique<shooting::ShootingSolver>(mt, st);
  };
  t->curve = path::trace_curve(*t->solver, t->model, ps);
  return t;
}

inline std::unique_ptr<Traced> trace(const model::Case& c, int points, double rtol = 1e-8, int segments = 0,
                                     const std::string& integrator = "cvodes") {
  shooting::ShootingSettings s;
  s.rtol = rtol;
  s.segments = segments;
  s.integrator = integrator;
  return trace(c, points, s);
}

using analysis::slope_per_pole;

/// F at Delta_C^ = d by linear interpolation along the curve.
inline double force_at(const path::ForceCurve& c, double d) {
  for (size_t i = 1; i < c.points.size(); ++i) {
    const auto& a = c.points[i - 1];
    const auto& b = c.points[i];
    if ((a.delta_c - d) * (b.delta_c - d) <= 0 && b.delta_c != a.delta_c)
      return a.obs.force + (b.obs.force - a.obs.force) * (d - a.delta_c) / (b.delta_c - a.delta_c);
  }
  return NAN;
}

} // namespace afm::testcases

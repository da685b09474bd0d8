// path::trace_curve (one run of the Tracer, path/tracer.hpp) and the snapshot shapes.
#include "path/continuation.hpp"

#include <cmath>
#include "path/acceptance.hpp"
#include "path/tracer.hpp"

namespace afm::path {
namespace {

/// The snapshot's own solve passes the test every point of the curve passed.
bool accepted(EquilibriumSolver& solver, const model::Model& m, const Eigen::VectorXd& u, std::string& failure) {
  std::string why;
  try {
    if (acceptable(solver.observe(u), m, why)) return true;
  } catch (const std::exception& e) {
    why = e.what();
  }
  failure = "the equilibrium at the requested Delta_C is not acceptable: " + why;
  return false;
}

} // namespace

ForceCurve trace_curve(EquilibriumSolver& solver, const model::Model& m, const PathSettings& s) {
  RunBudget budget(s.budget);
  // The solver outlives the budget whose interrupt the Tracer hands it.
  struct Release {
    EquilibriumSolver& s;
    ~Release() { s.set_interrupt(nullptr); }
  } release{solver};
  detail::Tracer t(solver, m, s, budget);
  return t.run();
}

std::vector<Snapshot> snapshot_profiles(EquilibriumSolver& solver, const model::Model& m, const ForceCurve& curve,
                                        const std::vector<double>& delta_c, bool solve) {
  std::vector<Snapshot> out;
  if (curve.points.empty()) return out;
  for (double d : delta_c) {
    Snapshot snap;
    snap.requested = snap.at = d;
    // nearest point with a smaller deformation
    size_t best = 0;
    for (size_t i = 0; i < curve.points.size(); ++i)
      if (curve.points[i].delta_c <= d + 1e-12) best = i;
    Eigen::VectorXd u = curve.points[best].u;
    snap.exact = std::abs(curve.points[best].delta_c - d) <= 1e-12;
    if (!snap.exact && solve) {
      const SolveSummary sum = solver.solve({ControlKind::CantileverPosition, curve.z_cs_zero - d}, u);
      snap.exact = sum.ok;
      if (!sum.ok) snap.failure = "no equilibrium at the requested Delta_C: " + sum.message;
      else snap.exact = accepted(solver, m, u, snap.failure);
    } else if (!snap.exact) {
      snap.failure = "not solved: the curve stopped on its budget";
    }
    if (!snap.exact) { // the nearest point of the curve, under its own Delta_C
      u = curve.points[best].u;
      snap.at = curve.points[best].delta_c;
    }
    try {
      snap.profile = solver.profile(u);
      snap.written = true;
    } catch (const std::exception& e) {
      snap.failure += std::string(snap.failure.empty() ? "" : "; ") + "no profile: " + e.what();
    }
    out.push_back(std::move(snap));
  }
  return out;
}

} // namespace afm::path

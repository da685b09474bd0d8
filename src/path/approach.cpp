// Onto the contact branch (NUMERICS.md "Getting onto the curve"), four ways: an adhesive film
// approached in the pole gap, then the north-pole height (symmetric walls); arclength from the
// approach's secant (past a fold in the pole height, or walls that differ); the wall homotopy
// from the symmetric arrangement (walls that differ, path/wall_homotopy.hpp); and a purely
// repulsive wall, where Delta_C counts from geometric contact.
#include "path/tracer.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include "model/asymptotes.hpp"
#include "path/acceptance.hpp"

namespace afm::path::detail {
namespace {

/// Two pole-gap-controlled predecessors of the next approach point.
std::vector<const CurvePoint*> last_two(const std::vector<CurvePoint>& v) {
  std::vector<const CurvePoint*> h;
  if (!v.empty()) h.push_back(&v.back());
  if (v.size() > 1) h.push_back(&v[v.size() - 2]);
  return h;
}

} // namespace

bool Tracer::approach_adhesive(std::vector<CurvePoint>& approach) {
  if (needs_wall_homotopy(m_) && s_.solver_for) return approach_by_wall_homotopy();
  const double dA = m_.cantilever.potential.dA;
  std::string why;
  // 1. Pole-gap control from approach_start_gap deltaA down to deltaA. A soft shell under a strong film
  //    (Definity with the manufacturer's shell, W0^/kb^ ~ 1000) has a fold in the pole gap
  //    before deltaA, where the pole region snaps into the film: the pole height (step 2)
  //    passes it, so a failed step hands over to step 2 once two approach points exist.
  for (int k = 0; k <= s_.approach_steps; ++k) {
    const double gap = dA * std::pow(p_.approach_start_gap, 1.0 - static_cast<double>(k) / s_.approach_steps);
    CurvePoint p;
    if (!solve_at({ControlKind::PoleGap, gap}, last_two(approach), p, why)) {
      if (approach.size() >= 2 && m_.symmetric()) break;
      curve_.reason = "approach failed at pole gap " + std::to_string(gap / dA) + " deltaA: " + why;
      return false;
    }
    approach.push_back(std::move(p));
  }
  // 2. The north-pole height as control down to the zero-force point, located as a root.
  if (!m_.symmetric()) return approach_by_arclength(approach);
  const ControlKind kind = ControlKind::PoleHeight;
  double h = std::min(p_.approach_first_step * dA, s_.max_deformation / std::max(1, s_.points - 1));
  for (int guard = 0; guard < p_.approach_guard; ++guard) {
    const CurvePoint& last = approach.back();
    const double c = solver_.control_value(kind, last.u) - h;
    CurvePoint p;
    if (!solve_at({kind, c}, last_two(approach), p, why)) {
      h *= 0.5;
      if (h < p_.approach_min_step * dA) {
        // a fold in the pole height itself (the pole lifting inside the adhesion patch):
        // arclength steps go round it
        if (s_.log) s_.log("pole-height steps stalled (" + why + "): arclength from here");
        if (approach.size() >= 2) return approach_by_arclength(approach);
        curve_.reason = "approach stalled before contact: " + why;
        return false;
      }
      continue;
    }
    if (last.obs.force < 0.0 && p.obs.force >= 0.0) return record_zero_force(kind, last, p);
    approach.push_back(std::move(p));
    h = std::min(h * p_.approach_growth, p_.approach_max_step * dA);
  }
  curve_.reason = "no zero-force point found on the approach";
  return false;
}

bool Tracer::approach_by_arclength(std::vector<CurvePoint>& approach) {
  // Pseudo-arclength steps in (solution, z_cs) from the secant of the last two approach points
  // until the force changes sign; the zero-force point is then a root in z_cs. Used where a
  // pole height is no control: past a fold in the north-pole height (a pole lifting inside a
  // strong adhesion patch), and for walls that differ without the wall homotopy, where the shell
  // hangs stretched between the two films (held at its north pole it lets go of the substrate,
  // held at its south pole it meets a fold where that film stops thinning).
  std::string why;
  double alpha = 1.0;
  const double max_dz = p_.approach_arclength_max_dz * std::min(m_.cantilever.potential.dA, m_.substrate.potential.dA);
  for (int guard = 0; guard < p_.approach_guard; ++guard) {
    const CurvePoint& a = approach[approach.size() - 2];
    const CurvePoint& b = approach.back();
    CurvePoint p;
    if (!arclength_step(a, b, alpha, max_dz, p, why)) {
      curve_.reason = "approach stalled before contact (arclength): " + why;
      return false;
    }
    if (p.obs.south_pole_height > p_.left_substrate_film * m_.substrate.potential.dA) {
      curve_.reason = "approach left the substrate (south-pole film " +
                      std::to_string(p.obs.south_pole_height / m_.substrate.potential.dA) +
                      " deltaA): the path from equal films is the bridge between the walls that is unstable to "
                      "vertical translation, and it ends on a shell hanging from the cantilever";
      return false;
    }
    if (b.obs.force < 0.0 && p.obs.force >= 0.0) return record_zero_force(ControlKind::CantileverPosition, b, p);
    const double dz = std::abs(p.obs.z_cs - b.obs.z_cs);
    approach.push_back(std::move(p));
    alpha = std::min(p_.approach_arclength_max_alpha,
                     dz > 0.0 ? p_.approach_arclength_aim * max_dz / dz : p_.approach_arclength_max_alpha);
  }
  curve_.reason = "no zero-force point found on the approach";
  return false;
}

bool Tracer::approach_by_wall_homotopy() {
  // 1. The symmetric arrangement (t = 0), solved pole to pole like the case, up to its
  //    zero-force point by the regular symmetric approach.
  std::string why;
  const model::Model m0 = blend_cantilever(m_, 0.0);
  std::unique_ptr<EquilibriumSolver> s0 = s_.solver_for(m0);
  PathSettings ps0 = s_;
  ps0.solver_for = nullptr;
  ps0.progress = nullptr;
  Tracer t0(*s0, m0, ps0, budget_);
  std::vector<CurvePoint> approach0;
  if (!t0.approach_adhesive(approach0) || t0.curve_.points.empty()) {
    curve_.reason = "wall homotopy: the symmetric arrangement did not reach contact: " + t0.curve_.reason;
    return false;
  }
  curve_.solves += t0.curve_.solves;
  curve_.failed_solves += t0.curve_.failed_solves;
  CurvePoint state = t0.curve_.points.front();
  const double z_pole = s0->control_value(ControlKind::PoleHeight, state.u);
  // 2. Blend the cantilever into the case's at that north-pole height; each model's z_cs
  //    counts from its own tip's reference point (apex_offset).
  double t = 0.0, dt = p_.homotopy_first_dt, offset = m0.cantilever.apex_offset();
  while (t < 1.0) {
    const double tn = std::min(1.0, t + dt);
    const model::Model mt = blend_cantilever(m_, tn);
    std::unique_ptr<EquilibriumSolver> st = tn < 1.0 ? s_.solver_for(mt) : nullptr;
    EquilibriumSolver& solver = st ? *st : solver_;
    solver.set_interrupt(&budget_.interrupt());
    Eigen::VectorXd u = state.u;
    solver.shift_cantilever(u, mt.cantilever.apex_offset() - offset);
    if (!budget_.take()) {
      curve_.reason = budget_.reason();
      return false;
    }
    ++curve_.solves;
    const SolveSummary sum = solver.solve({ControlKind::PoleHeight, z_pole}, u);
    if (s_.log) s_.log("wall homotopy t = " + std::to_string(tn) + ": " + (sum.ok ? "ok" : sum.message));
    if (!sum.ok) {
      ++curve_.failed_solves;
      dt *= 0.5;
      if (dt < p_.homotopy_min_dt) {
        curve_.reason = "wall homotopy stalled at t = " + std::to_string(t) + " (blending the cantilever from the "
                        "substrate's wall into the case's): " + sum.message;
        return false;
      }
      continue;
    }
    state.u = u;
    offset = mt.cantilever.apex_offset();
    t = tn;
    dt = std::min(p_.homotopy_growth * dt, p_.homotopy_max_dt);
  }
  try {
    state.obs = solver_.observe(state.u);
  } catch (const std::exception& e) {
    curve_.reason = std::string("wall homotopy: ") + e.what();
    return false;
  }
  return settle_zero_force(state);
}

bool Tracer::approach_from_warm_start() {
  if (!m_.symmetric() || needs_wall_homotopy(m_) || s_.warm_start->size() == 0) return false;
  Eigen::VectorXd u = *s_.warm_start;
  const Control c{ControlKind::PoleHeight, solver_.control_value(ControlKind::PoleHeight, u)};
  if (!budget_.take()) return false;
  ++curve_.solves;
  const SolveSummary sum = solver_.solve(c, u);
  CurvePoint state;
  std::string why;
  try {
    if (sum.ok) state.obs = solver_.observe(u);
  } catch (const std::exception& e) {
    why = e.what();
  }
  log_solve(c, sum, sum.ok && why.empty() ? &state.obs : nullptr);
  if (!sum.ok || !why.empty() || !acceptable(state.obs, m_, why)) {
    ++curve_.failed_solves;
    if (s_.log) s_.log("warm start not usable (" + (why.empty() ? sum.message : why) + "): the approach instead");
    return false;
  }
  state.u = u;
  state.control = c.kind;
  state.solve_flags = sum.flags;
  return settle_zero_force(state);
}

bool Tracer::approach_repulsive(std::vector<CurvePoint>& approach) {
  // A purely repulsive potential (eqn 2) has no zero-force point: Delta_C is measured from
  // geometric contact of the undeformed sphere, the tip's apex at z = 2.
  curve_.z_cs_zero = 2.0 + m_.cantilever.apex_offset();
  // Start where the force on the undeformed sphere, ~ 2 pi c / gap^2 with c = -A / (12 pi),
  // is repulsive_start_force of the Reissner force at the end of the curve, and halve the pole gap until the
  // cantilever passes z_cs_zero.
  const double c = -m_.cantilever.potential.A / (12.0 * M_PI);
  const double f_end = model::asymptotes::reissner_13b(m_.bending.kb, s_.max_deformation);
  double gap = std::sqrt(2.0 * M_PI * c / (p_.repulsive_start_force * f_end));
  std::string why;
  for (int k = 0; k < p_.repulsive_guard; ++k, gap *= p_.repulsive_gap_factor) {
    CurvePoint p;
    if (!solve_at({ControlKind::PoleGap, gap}, last_two(approach), p, why)) {
      curve_.reason = "approach failed at pole gap " + std::to_string(gap) + " R0: " + why;
      return false;
    }
    const bool passed = p.obs.z_cs <= curve_.z_cs_zero;
    approach.push_back(std::move(p));
    if (!passed) continue;
    CurvePoint first;
    if (!solve_at({ControlKind::CantileverPosition, curve_.z_cs_zero}, last_two(approach), first, why)) {
      curve_.reason = "no equilibrium at geometric contact: " + why;
      return false;
    }
    approach.pop_back();
    record_contact(std::move(first));
    return true;
  }
  curve_.reason = "the approach did not reach geometric contact";
  return false;
}

} // namespace afm::path::detail

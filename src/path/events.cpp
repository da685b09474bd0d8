// The events of the contact branch, detected as each point is recorded, and its ends.
#include "path/tracer.hpp"

namespace afm::path::detail {

void Tracer::record_contact(CurvePoint p) {
  p.delta_c = curve_.z_cs_zero - p.obs.z_cs;
  if (!curve_.points.empty() && p.delta_c < curve_.points.back().delta_c - p_.reversal_tol &&
      (curve_.points.size() < 2 || curve_.points.back().delta_c >= curve_.points[curve_.points.size() - 2].delta_c))
    curve_.limit_points.push_back(curve_.points.back().delta_c);
  const size_t idx = curve_.points.size();
  if (!curve_.ring_contact.found && p.obs.ring_contact)
    curve_.ring_contact = {true, p.delta_c, p.obs.force, idx};
  // Buckling: the Reissner branch ends where the slope dF/dDelta_C of an interval first falls
  // below 70 % of the largest slope so far (the candidate, at the interval's start: the last
  // point of the linear branch); a new largest slope clears the candidate, and the contact
  // turning into a ring around a dimple confirms it. A film wide next to the shell thickness
  // lets the pole lift off only well after the force has turned over (biSphere, Table 1b).
  if (!curve_.points.empty() && !curve_.buckling.found) {
    const CurvePoint& q = curve_.points.back();
    const double dd = p.delta_c - q.delta_c;
    if (dd > 0.0) {
      const double slope = (p.obs.force - q.obs.force) / dd;
      if (slope > max_slope_) {
        max_slope_ = slope;
        candidate_.found = false;
      } else if (!candidate_.found && slope < p_.buckling_slope_drop * max_slope_) {
        candidate_ = {true, q.delta_c, q.obs.force, idx - 1};
      }
    }
    if (candidate_.found && p.obs.ring_contact) curve_.buckling = candidate_;
  }
  if (!curve_.curvature_sign_change.found && p.obs.pole_curvature < 0)
    curve_.curvature_sign_change = {true, p.delta_c, p.obs.force, idx};
  curve_.points.push_back(std::move(p));
  if (s_.progress) s_.progress(curve_.points.back().delta_c / s_.max_deformation, curve_.points.back().obs);
}

// Limit points (folds in z_cs, where the Jacobian under z_cs control is singular): every
// extremum of Delta_C along the path, the maxima (record_contact lists them at the extreme
// point) and the minima, each refined to the vertex of the parabola Delta_C(s) through the
// extreme point and its neighbours, s the arclength in u.
void Tracer::refine_limit_point() {
  const auto& P = curve_.points;
  const size_t n = P.size();
  if (n < 3) return;
  const double d0 = P[n - 3].delta_c, d1 = P[n - 2].delta_c, d2 = P[n - 1].delta_c;
  const bool is_max = d2 < d1 - p_.reversal_tol && d1 >= d0, is_min = d2 > d1 + p_.reversal_tol && d1 <= d0;
  if (!is_max && !is_min) return;
  const double s1 = (P[n - 2].u - P[n - 3].u).norm(), s2 = s1 + (P[n - 1].u - P[n - 2].u).norm();
  double v = d1;
  if (s1 > 0.0 && s2 > s1) {
    const double m1 = (d1 - d0) / s1, m2 = (d2 - d1) / (s2 - s1), qa = (m2 - m1) / s2, qb = m1 - qa * s1;
    if (qa != 0.0 && -qb / (2.0 * qa) >= 0.0 && -qb / (2.0 * qa) <= s2) v = d0 - qb * qb / (4.0 * qa);
  }
  if (is_max && !curve_.limit_points.empty() && curve_.limit_points.back() == d1) curve_.limit_points.back() = v;
  else if (is_min) curve_.limit_points.push_back(v);
  if (s_.log) s_.log("limit point (" + std::string(is_max ? "largest" : "smallest") + " Delta_C^ on a fold) at " +
                     std::to_string(v) + ", F^ " + std::to_string(P[n - 2].obs.force));
}

bool Tracer::finish_at_max_deformation(CurvePoint& p, const CurvePoint& last) {
  if (curve_.z_cs_zero - p.obs.z_cs < s_.max_deformation) return false;
  std::string why;
  CurvePoint endp;
  const Control c{ControlKind::CantileverPosition, curve_.z_cs_zero - s_.max_deformation};
  if (solve_at(c, {&p, &last}, endp, why) || solve_at(c, {&last}, endp, why)) record_contact(std::move(endp));
  else record_contact(std::move(p));
  curve_.complete = true;
  curve_.reason = "reached max_deformation";
  return true;
}

bool Tracer::reached_max_force() {
  if (s_.stop_at_buckling && curve_.buckling.found) {
    curve_.complete = true;
    curve_.reason = "reached the buckling point (stop at buckling)";
    return true;
  }
  if (!s_.max_force || curve_.points.back().obs.force < *s_.max_force) return false;
  curve_.complete = true;
  curve_.reason = "reached max_force";
  return true;
}

bool Tracer::stalled(size_t& mark, double& mark_dc, double target, const char* steps) {
  const auto n = static_cast<size_t>(p_.stall_points);
  if (curve_.points.size() < mark + n) return false;
  if (curve_.points.back().delta_c - mark_dc < target) {
    curve_.reason = "stalled near Delta_C^ = " + std::to_string(curve_.points.back().delta_c) + ": " +
                    std::to_string(n) + " " + steps +
                    " advanced Delta_C by less than one target step";
    return true;
  }
  mark = curve_.points.size();
  mark_dc = curve_.points.back().delta_c;
  return false;
}

} // namespace afm::path::detail

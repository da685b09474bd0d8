// Natural continuation of the contact branch (NUMERICS.md "Getting onto the curve", step 2):
// steps in the north-pole height, which passes the adhesive jump and the force drop at
// buckling where z_cs alone is ill-posed, each aimed at a change of Delta_C of one target step;
// a z_cs step where every halved pole-height step failed.
#include "path/tracer.hpp"

#include <algorithm>

namespace afm::path::detail {

void Tracer::run_natural_branch() {
  std::string why;
  const double target = s_.max_deformation / std::max(1, s_.points - 1);
  double h = target;

  const int max_steps = p_.steps_per_point * std::max(10, s_.points);
  size_t stall_mark = 0;    // index and Delta_C at the last check for progress
  double stall_dc = curve_.points.back().delta_c;
  for (int step = 0; step < max_steps; ++step) {
    if (stalled(stall_mark, stall_dc, target, "steps")) return;
    const CurvePoint& last = curve_.points.back();
    const CurvePoint* prev = curve_.points.size() > 1 ? &curve_.points[curve_.points.size() - 2] : nullptr;
    if (prev == nullptr && !curve_.approach.empty()) prev = &curve_.approach.back();
    std::vector<const CurvePoint*> hist{&last};
    if (prev) hist.push_back(prev);
    if (curve_.points.size() > 2) hist.push_back(&curve_.points[curve_.points.size() - 3]); // the quadratic predictor's
    CurvePoint p;
    bool ok = false;
    double dz = h; // pole-height step; halved on failure
    const double c_last = solver_.control_value(ControlKind::PoleHeight, last.u);
    for (int half = 0; half <= s_.max_halvings && !ok; ++half) {
      ok = solve_at({ControlKind::PoleHeight, c_last - dz}, hist, p, why);
      if (!ok) dz *= 0.5;
    }
    if (!ok) { // fall back to the cantilever position
      dz = 0.0;
      ok = solve_at({ControlKind::CantileverPosition, last.obs.z_cs - p_.fallback_zcs_step * target}, hist, p, why);
      if (!ok) {
        curve_.reason = "no equilibrium beyond Delta_C^ = " + std::to_string(last.delta_c) + " (pole-height and "
                        "cantilever-position steps failed): " + why;
        return;
      }
    }
    const double achieved = (curve_.z_cs_zero - p.obs.z_cs) - last.delta_c;
    if (finish_at_max_deformation(p, last)) return;
    record_contact(std::move(p));
    if (reached_max_force()) return;
    // aim the next pole-height step at a change of Delta_C of `target`
    if (dz > 0.0 && achieved > 0.0)
      h = std::clamp(dz * target / achieved, p_.step_shrink_limit * dz, p_.step_grow_limit * dz);
    else if (dz > 0.0) h = p_.step_growth_unadvanced * dz;
    h = std::min(h, p_.max_step * target);
  }
  curve_.reason = "step limit reached before max_deformation";
}

} // namespace afm::path::detail

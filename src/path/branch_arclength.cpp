// Pseudo-arclength continuation (Keller): steps in (solution, z_cs) that pass folds in z_cs,
// used for the contact branch ([run] continuation = "arclength") and by the approach where a
// pole height is no control (approach.cpp).
#include "path/tracer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace afm::path::detail {

bool Tracer::arclength_step(const CurvePoint& a, const CurvePoint& b, double& alpha, double max_dz, CurvePoint& out,
                            std::string& why, const Eigen::VectorXd* direction) {
  Control c;
  c.kind = ControlKind::Arclength;
  c.direction = b.u - a.u;
  if (direction) c.direction = *direction * (c.direction.norm() / direction->norm());
  for (int half = 0; half <= s_.max_halvings; ++half, alpha *= 0.5) {
    c.origin = b.u + alpha * c.direction;
    c.trial = p_.arclength_trial_solves && half < s_.max_halvings;
    if (!solve_at(c, {&b, &a}, out, why)) continue;
    if (std::abs(out.obs.z_cs - b.obs.z_cs) > max_dz) {
      why = "the arclength step moved z_cs by more than " + std::to_string(max_dz) + " R0";
      continue;
    }
    // Branch guard: Keller's hyperplane can cut the path again on another branch (a fold
    // narrower than the step is then jumped over, and the limit point is missed). On the
    // followed branch the corrector stays close to the predicted point and the new secant
    // keeps the old one's direction; a step that breaks either is halved. (After four halvings
    // only the corrector counts: a jump keeps its size as the step shrinks, while a secant that
    // cut a bend keeps its angle.)
    const Eigen::VectorXd step = out.u - b.u;
    const double pred = alpha * c.direction.norm(), corr = (out.u - c.origin).norm();
    const double cosang = step.dot(c.direction) / std::max(1e-300, step.norm() * c.direction.norm());
    if (corr > p_.guard_corrector * pred || (cosang < p_.guard_secant_cos && half < p_.guard_secant_halvings)) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "the arclength step left the branch (corrector %.3g of the step, secant turned "
                    "by %.1f deg)", corr / std::max(1e-300, pred), std::acos(std::clamp(cosang, -1.0, 1.0)) * 180.0 / M_PI);
      why = buf;
      if (s_.log) s_.log(std::string("  rejected: ") + buf);
      continue;
    }
    return true;
  }
  return false;
}

bool Tracer::run_arclength_branch() {
  // Pseudo-arclength steps in (solution, z_cs) from the zero-force point. The first secant is
  // one natural pole-height step; later steps aim at a change of Delta_C of `target` (at most
  // doubling or halving), and a fold shows as Delta_C reversing (record_contact and
  // refine_limit_point, events.cpp).
  const double target = s_.max_deformation / std::max(1, s_.points - 1);
  std::string why;
  {
    const CurvePoint& z = curve_.points.back();
    CurvePoint p;
    const double c0 = solver_.control_value(ControlKind::PoleHeight, z.u);
    bool ok = false;
    for (double dz = target; !ok && dz > p_.arclength_first_min_step * target; dz *= 0.5)
      ok = solve_at({ControlKind::PoleHeight, c0 - dz}, {&z}, p, why);
    if (!ok) {
      curve_.reason = "no first step beyond the zero-force point: " + why;
      return false;
    }
    record_contact(std::move(p));
  }
  double alpha = 1.0;
  size_t stall_mark = curve_.points.size();
  double stall_dc = curve_.points.back().delta_c;
  const int max_steps = p_.steps_per_point * std::max(10, s_.points);
  for (int step = 0; step < max_steps; ++step) {
    if (stalled(stall_mark, stall_dc, target, "arclength steps")) return false;
    const CurvePoint& a = curve_.points[curve_.points.size() - 2];
    const CurvePoint& b = curve_.points.back();
    CurvePoint p;
    const double alpha_tried = alpha;
    // The branch's tangent at b, from b's own solve (one back-substitution; before any other
    // solve replaces its factorisation), oriented along the secant.
    Eigen::VectorXd tangent;
    double along = 0.0; // the tangent's component along the secant; 0: no tangent
    if (p_.arclength_tangent_retry && solver_.tangent({b.control, 0.0, {}, {}}, b.u, tangent) && tangent.allFinite())
      along = tangent.dot(b.u - a.u);
    if (along < 0.0) tangent = -tangent;
    const bool have_tangent = along != 0.0;
    if (!arclength_step(a, b, alpha, p_.arclength_max_dz * target, p, why)) {
      // The secant failed at every halving. Where it is a chord across a bend (the first step
      // off a pole the adhesion has dimpled; a step into the approach to a fold) it stays off
      // the branch by a fixed angle however short, and the tangent at b does not: one more
      // try along it. Steps that succeed on the secant, and so every curve that completed
      // without this, are unchanged.
      double alpha_t = 1.0;
      std::string why_t;
      if (!have_tangent || !arclength_step(a, b, alpha_t, p_.arclength_max_dz * target, p, why_t, &tangent)) {
        curve_.reason = "no equilibrium beyond Delta_C^ = " + std::to_string(b.delta_c) + " (arclength): " + why;
        return false;
      }
      alpha = alpha_t;
      if (s_.log) s_.log("  the secant failed at every halving (" + why + "); a step along the tangent at b instead");
    }
    const double achieved = std::abs((curve_.z_cs_zero - p.obs.z_cs) - b.delta_c);
    const Eigen::VectorXd d_old = b.u - a.u, d_new = p.u - b.u;
    const double turn = d_new.dot(d_old) / std::max(1e-300, d_new.norm() * d_old.norm()); // cos of the turn
    const bool halved = alpha < alpha_tried;
    if (finish_at_max_deformation(p, b)) return true;
    record_contact(std::move(p));
    refine_limit_point();
    if (reached_max_force()) return true;
    // The next secant is this step: scale it toward a Delta_C change of `target`, but where
    // the path turns (near a fold, where Delta_C hardly changes while the shape does) or the
    // step had to be halved, do not lengthen it.
    const double scale = achieved > 0.0 ? target / achieved : p_.arclength_grow;
    const double grow =
        halved || turn < p_.turn_hold ? (turn < p_.turn_shrink ? p_.turn_shrink_factor : 1.0) : p_.arclength_grow;
    alpha = std::clamp(scale, p_.step_shrink_limit, grow);
  }
  curve_.reason = "step limit reached before max_deformation";
  return false;
}

} // namespace afm::path::detail

#include "path/continuation.hpp"

#include "model/asymptotes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace afm::path {
namespace {

/// One continuation run: keeps the solver, settings and bookkeeping together.
class Tracer {
 public:
  Tracer(EquilibriumSolver& solver, const model::Model& m, const PathSettings& s, RunBudget& budget)
      : solver_(solver), m_(m), s_(s), p_(s.policy), budget_(budget) {
    solver_.set_interrupt(&budget_.interrupt());
  }

  ForceCurve run();

 private:
  void follow();
  bool solve_at(const Control& c, const std::vector<const CurvePoint*>& history, CurvePoint& out,
                std::string& why);
  bool acceptable(const Observables& o, std::string& why) const;
  void log_solve(const Control& c, const SolveSummary& sum, const Observables* o) const;
  bool find_zero_force(ControlKind kind, const CurvePoint& before, const CurvePoint& after, CurvePoint& root);
  bool approach_adhesive(std::vector<CurvePoint>& approach);
  bool approach_repulsive(std::vector<CurvePoint>& approach);
  bool approach_by_arclength(std::vector<CurvePoint>& approach);
  bool approach_by_wall_homotopy();
  /// From a state near F = 0 on the contact family: a bracket in the north-pole height and the
  /// zero-force root, recorded as the first contact point.
  bool settle_zero_force(const CurvePoint& start);
  void record_contact(CurvePoint p);
  /// The zero-force root between two points whose forces differ in sign (either order), under
  /// the given control, recorded as the first contact point; it defines Delta_C = 0.
  bool record_zero_force(ControlKind kind, const CurvePoint& a, const CurvePoint& b);
  /// The contact branch's ends shared by both continuations. p beyond max_deformation: the
  /// last point solved exactly there (from p or `last`) is recorded and the curve complete;
  /// otherwise false and p is left to the caller.
  bool finish_at_max_deformation(CurvePoint& p, const CurvePoint& last);
  /// The last recorded point's F past max_force: the curve is complete.
  bool reached_max_force();
  /// Stall exit: policy.stall_points accepted points that moved Delta_C by less than one target
  /// step in all.
  bool stalled(size_t& mark, double& mark_dc, double target, const char* steps);
  /// One pseudo-arclength step from the last two points a, b of a path: the secant predictor
  /// b + alpha (b - a) and Keller's condition through it. alpha is halved on failure (down to
  /// a floor) and the step rejected when it moves z_cs by more than max_dz.
  bool arclength_step(const CurvePoint& a, const CurvePoint& b, double& alpha, double max_dz, CurvePoint& out,
                      std::string& why);
  bool run_arclength_branch();

  EquilibriumSolver& solver_;
  const model::Model& m_;
  const PathSettings& s_;
  const ContinuationPolicy& p_;
  RunBudget& budget_;      ///< shared with the wall homotopy's tracer of the symmetric arrangement
  ForceCurve curve_;
  double max_slope_ = 0.0; ///< largest dF/dDelta_C of an interval so far (buckling criterion)
  CurveEvent candidate_;   ///< slope drop awaiting confirmation by a ring contact
};

bool Tracer::acceptable(const Observables& o, std::string& why) const {
  const double vals[] = {o.force, o.force_equator, o.overpressure, o.volume, o.total_energy(), o.z_cs};
  for (double v : vals)
    if (!std::isfinite(v)) { why = "non-finite observable"; return false; }
  if (m_.cantilever.potential.regularised(o.min_gap)) {
    why = "the film at the cantilever thinned into the regularised zone of the potential (gap " +
          std::to_string(o.min_gap) + " R0)";
    return false;
  }
  return true;
}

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

bool Tracer::solve_at(const Control& c, const std::vector<const CurvePoint*>& history, CurvePoint& out,
                      std::string& why) {
  Eigen::VectorXd u;
  if (c.kind == ControlKind::Arclength) {
    u = c.origin;
  } else if (history.empty()) {
    u = solver_.sphere_guess(c);
  } else {
    // Tangent predictor from the last solve's Jacobian where the solver has one for this
    // point and control, else the secant through the last two points.
    u = history[0]->u;
    const double c1 = solver_.control_value(c.kind, history[0]->u);
    Eigen::VectorXd du;
    if (s_.tangent_predictor && solver_.tangent(c, history[0]->u, du)) {
      u += du * (c.value - c1);
    } else if (history.size() > 1) {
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
  if (!sum.ok && !history.empty()) { // retry from the last point itself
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
  if (!acceptable(out.obs, why)) {
    ++curve_.failed_solves;
    if (s_.log) s_.log("  rejected: " + why);
    return false;
  }
  out.u = u;
  out.control = c.kind;
  out.solve_flags = sum.flags | retried;
  return true;
}

bool Tracer::find_zero_force(ControlKind kind, const CurvePoint& before, const CurvePoint& after, CurvePoint& root) {
  // Illinois (modified regula falsi) on a pole height between F < 0 and F >= 0. It ends
  // when F is below the integration noise of the force or the bracket is far below deltaA.
  CurvePoint a = before, b = after;
  double ca = solver_.control_value(kind, a.u);
  double cb = solver_.control_value(kind, b.u);
  double fa = a.obs.force, fb = b.obs.force;
  // It ends on the position, not on |F|: near F = 0 the slope dF/dz is set by the film and is
  // far smaller than on the curve, so a small |F| can still leave z_cs(F = 0) off by more than
  // the deformations' accuracy needs (NUMERICS.md). Force scale: eqn (17b) at the end.
  const double d = p_.root_force_scale_at * s_.max_deformation;
  const double fscale = model::asymptotes::reissner_cubic_17b(m_.bending.kb, d);
  const double ftol = p_.root_force_tol * fscale, ctol = p_.root_control_tol;
  root = std::abs(fa) < std::abs(fb) ? a : b;
  int side = 0;
  for (int it = 0; it < p_.root_max_iterations; ++it) {
    const double c = cb - fb * (cb - ca) / (fb - fa);
    CurvePoint p;
    std::string why;
    if (!solve_at({kind, c}, {&b, &a}, p, why)) break;
    const double f = p.obs.force;
    if (std::abs(f) < std::abs(root.obs.force)) root = p;
    const double moved = std::abs(c - cb);
    if (std::abs(f) <= ftol || std::abs(cb - ca) < ctol || moved < ctol) return true;
    if ((f < 0) == (fb < 0)) { // p replaces b, a stays: halve a's weight the second time
      b = p; cb = c; fb = f;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = b; ca = cb; fa = fb;
      b = p; cb = c; fb = f;
      if (side == +1) fa *= 0.5;
      side = +1;
    }
  }
  return std::abs(root.obs.force) <= p_.root_accept_force * fscale;
}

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

bool Tracer::record_zero_force(ControlKind kind, const CurvePoint& a, const CurvePoint& b) {
  CurvePoint root;
  const bool found = a.obs.force < 0.0 ? find_zero_force(kind, a, b, root) : find_zero_force(kind, b, a, root);
  if (!found) {
    curve_.reason = "the zero-force point could not be located";
    return false;
  }
  curve_.z_cs_zero = root.obs.z_cs;
  record_contact(std::move(root));
  return true;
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

bool Tracer::arclength_step(const CurvePoint& a, const CurvePoint& b, double& alpha, double max_dz, CurvePoint& out,
                            std::string& why) {
  Control c;
  c.kind = ControlKind::Arclength;
  c.direction = b.u - a.u;
  for (int half = 0; half <= s_.max_halvings; ++half, alpha *= 0.5) {
    c.origin = b.u + alpha * c.direction;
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

/// Two pole-gap-controlled predecessors of the next approach point.
static std::vector<const CurvePoint*> last_two(const std::vector<CurvePoint>& v) {
  std::vector<const CurvePoint*> h;
  if (!v.empty()) h.push_back(&v.back());
  if (v.size() > 1) h.push_back(&v[v.size() - 2]);
  return h;
}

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

bool Tracer::settle_zero_force(const CurvePoint& start) {
  // Steps of the north-pole height toward F = 0 until the force changes sign, then the root.
  std::string why;
  const double dA = std::min(m_.cantilever.potential.dA, m_.substrate.potential.dA);
  CurvePoint a = start;
  const double dir = a.obs.force > 0.0 ? +1.0 : -1.0; // F > 0: raise the pole to unload
  double h = p_.settle_first_step * dA;
  for (int guard = 0; guard < p_.settle_guard; ++guard) {
    CurvePoint b;
    const double c = solver_.control_value(ControlKind::PoleHeight, a.u) + dir * h;
    if (!solve_at({ControlKind::PoleHeight, c}, {&a}, b, why)) {
      h *= 0.5;
      if (h < p_.settle_min_step * dA) break;
      continue;
    }
    if ((a.obs.force < 0.0) != (b.obs.force < 0.0)) {
      if (record_zero_force(ControlKind::PoleHeight, a, b)) return true;
      break;
    }
    a = std::move(b);
    h = std::min(p_.approach_growth * h, p_.approach_max_step * dA);
  }
  curve_.reason = "no zero-force point near the end of the wall homotopy: " + why;
  return false;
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
  std::string why;
  std::vector<CurvePoint> approach;
  const bool ok = m_.cantilever.potential.kind == model::PotentialKind::AttractiveRepulsive
                      ? approach_adhesive(approach)
                      : approach_repulsive(approach);
  for (auto& p : approach) p.delta_c = curve_.z_cs_zero - p.obs.z_cs;
  approach.erase(std::remove_if(approach.begin(), approach.end(), [](const CurvePoint& p) { return p.delta_c >= 0; }),
                 approach.end());
  curve_.approach = std::move(approach);
  if (!ok) return;
  if (s_.continuation == Continuation::Arclength) {
    run_arclength_branch();
    return;
  }
  const double target = s_.max_deformation / std::max(1, s_.points - 1);
  double h = target;

  // Contact branch.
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
  return;
}

bool Tracer::run_arclength_branch() {
  // Pseudo-arclength steps in (solution, z_cs) from the zero-force point. The first secant is
  // one natural pole-height step; later steps aim at a change of Delta_C of `target` (at most
  // doubling or halving), and a fold shows as Delta_C reversing (record_contact).
  const double target = s_.max_deformation / std::max(1, s_.points - 1);
  std::string why;
  // Limit points (folds in z_cs, where the Jacobian under z_cs control is singular): every
  // extremum of Delta_C along the path, the maxima (record_contact lists them at the extreme
  // point) and the minima, each refined to the vertex of the parabola Delta_C(s) through the
  // extreme point and its neighbours, s the arclength in u.
  auto refine_limit_point = [this]() {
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
  };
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
    if (!arclength_step(a, b, alpha, p_.arclength_max_dz * target, p, why)) {
      curve_.reason = "no equilibrium beyond Delta_C^ = " + std::to_string(b.delta_c) + " (arclength): " + why;
      return false;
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

} // namespace

ForceCurve trace_curve(EquilibriumSolver& solver, const model::Model& m, const PathSettings& s) {
  RunBudget budget(s.budget);
  // The solver outlives the budget whose interrupt the Tracer hands it.
  struct Release {
    EquilibriumSolver& s;
    ~Release() { s.set_interrupt(nullptr); }
  } release{solver};
  Tracer t(solver, m, s, budget);
  return t.run();
}

std::vector<Snapshot> snapshot_profiles(EquilibriumSolver& solver, const ForceCurve& curve,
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

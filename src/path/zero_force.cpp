// The zero-force point, which defines Delta_C = z_cs(F = 0) - z_cs (eqn 7): a root of F on the
// contact branch between two states of opposite force.
#include "path/tracer.hpp"

#include <cmath>
#include "model/asymptotes.hpp"

namespace afm::path::detail {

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

} // namespace afm::path::detail

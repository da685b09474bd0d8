#pragma once
// General cantilever tip z_c = f(sigma_c) and the film thickness to it: the
// minimum-distance construction of Appendix A, eqns to. Lengths in R0; the apex,
// the tip's lowest point, sits at (0, zw).
//
// The profile is a curve c(t) = (sigma_c(t), zw + h(t)) with h(0) = 0:
//   paraboloid, apex radius Rc:        sigma_c = t,        h = t^2 / (2 Rc)          
//   ellipsoid, semi-axes a (radial),   sigma_c = a sin t,  h = c (1 - cos t),  t in [0, pi]
//              c (vertical):           (the eccentric angle keeps c' finite at sigma_c = a)
// The closest point to the shell point x = (r, z) makes x - c normal to the profile:
//   F(t) = (c(t) - x) . c'(t) = 0,   F'(t) = |c'|^2 + (c - x) . c'' > 0 at a minimum,
// which for t = sigma_c is itself, and F_t / F_r give (A-9a, b). F is solved by a
// bracketed Newton in double; two further Newton steps in the scalar type T then carry the
// implicit-function derivatives of t(r, z, zw) exactly to second order (each step doubles the
// order: the residual vanishes at the root), so Dual (shooting Jacobian) and HyperDual (FEM
// Hessian) get, (A-9) and their next derivatives without writing them out.
// The gap is the signed distance delta = (x - c) . n with n = (h', -sigma_c') / |c'| the unit
// normal pointing out of the tip; its gradient is n (A-8a, b, since (x - c) || n).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <tuple>

#include <boost/math/tools/roots.hpp>
#include <boost/math/tools/toms748_solve.hpp>

#include "model/dual.hpp"

namespace afm::model {

/// Why a projection onto the tip failed (or "" when it did not).
struct TipProjection {
  bool ok = false;
  double t = 0.0;        ///< curve parameter of the closest point
  double residual = 0.0; ///< F(t) of (A-4)
  int iterations = 0;
  std::string why;
};

struct TipProfile {
  enum class Kind { Paraboloid, Ellipsoid };
  Kind kind = Kind::Paraboloid;
  double Rc = 0.0; ///< apex radius of curvature / R0 (paraboloid)
  double a = 0.0;  ///< radial semi-axis / R0 (ellipsoid)
  double c = 0.0;  ///< vertical semi-axis / R0 (ellipsoid)
  int max_iterations = 100;

  /// Radius of curvature at the apex: Rc, or a^2 / c.
  double apex_radius() const { return kind == Kind::Paraboloid ? Rc : a * a / c; }

  /// The profile point (s, h) relative to the apex and its first two t-derivatives.
  template <class T>
  void point(const T& t, T& s, T& h, T& s1, T& h1, T& s2, T& h2) const {
    using std::cos;
    using std::sin;
    if (kind == Kind::Paraboloid) {
      s = t; h = t * t / (2.0 * Rc);
      s1 = T(1.0); h1 = t / Rc;
      s2 = T(0.0); h2 = T(1.0 / Rc);
      return;
    }
    const T st = sin(t), ct = cos(t);
    s = a * st; h = c * (1.0 - ct);
    s1 = a * ct; h1 = c * st;
    s2 = -a * st; h2 = c * ct;
  }

  /// F(t) and F'(t) of for the point (r, zr) with zr = z - zw.
  template <class T>
  void condition(const T& t, const T& r, const T& zr, T& F, T& dF) const {
    T s, h, s1, h1, s2, h2;
    point(t, s, h, s1, h1, s2, h2);
    const T er = s - r, ez = h - zr;
    F = er * s1 + ez * h1;
    dF = s1 * s1 + h1 * h1 + er * s2 + ez * h2;
  }

  /// Closest point in double: Newton on kept inside a sign-change bracket, bisecting
  /// whenever a step leaves it. Fails (ok = false, with the reason) on non-finite input, on no
  /// convergence within max_iterations, or at a root that is not a distance minimum (the point
  /// is inside the tip beyond its centre of curvature, where the projection is not unique).
  TipProjection project(double r, double zr) const;

  /// Signed distance delta from (r, z) to the tip with apex at (0, zw), and its gradient
  /// (d_r, d_z) = n. Returns false, with delta the vertical distance to the apex plane and n =
  /// (0, -1) (finite values), when the projection fails.
  template <class T>
  bool distance(const T& r, const T& z, const T& zw, T& delta, T& d_r, T& d_z) const {
    using std::sqrt;
    const T zr = z - zw;
    const TipProjection p = project(value_of(r), value_of(zr));
    if (!p.ok) {
      delta = -zr; d_r = T(0.0); d_z = T(-1.0);
      return false;
    }
    T t(p.t);
    for (int k = 0; k < 2; ++k) {
      T F, dF;
      condition(t, r, zr, F, dF);
      t = t - F / dF;
    }
    T s, h, s1, h1, s2, h2;
    point(t, s, h, s1, h1, s2, h2);
    const T len = sqrt(s1 * s1 + h1 * h1);
    d_r = h1 / len;
    d_z = -s1 / len;
    delta = (r - s) * d_r + (zr - h) * d_z;
    return true;
  }

 private:
  /// Upper end of the bracket [0, t_hi] with F(t_hi) >= 0 for r >= 0.
  double bracket_end(double r, double zr) const;
  /// Starting guess: the exact projection onto the apex's osculating circle (paraboloid) or
  /// onto the circle the ellipse maps to under sigma/a, z/c (ellipsoid).
  double guess(double r, double zr) const;
};

inline double TipProfile::bracket_end(double r, double zr) const {
  if (kind == Kind::Ellipsoid) return M_PI;
  double hi = std::max(r, Rc);
  for (int k = 0; k < 200; ++k, hi *= 2.0) {
    double F, dF;
    condition(hi, r, zr, F, dF);
    if (F >= 0.0) break;
  }
  return hi;
}

inline double TipProfile::guess(double r, double zr) const {
  if (kind == Kind::Ellipsoid) return std::atan2(r / a, (c - zr) / c);
  const double d = std::hypot(r, Rc - zr);
  return d > 0.0 ? r * Rc / d : 0.0;
}

inline TipProjection TipProfile::project(double r, double zr) const {
  TipProjection p;
  if (!std::isfinite(r) || !std::isfinite(zr)) {
    p.why = "non-finite shell point (r = " + std::to_string(r) + ", z - z_cs = " + std::to_string(zr) + ")";
    return p;
  }
  // The profile is symmetric about the axis: project |r| and mirror.
  const double sign = r < 0.0 ? -1.0 : 1.0;
  const double ra = std::abs(r);
  const double scale = kind == Kind::Paraboloid ? std::max(Rc, ra) : 1.0; // of t
  const double lo = 0.0, hi = bracket_end(ra, zr);
  const double t0 = std::clamp(guess(ra, zr), lo, hi);
  auto f = [&](double t) {
    double F, dF;
    condition(t, ra, zr, F, dF);
    return std::make_tuple(F, dF);
  };
  // Newton doubles the digits per step: a relative step below 2^-40 leaves t good to rounding.
  constexpr int digits = 40;
  const std::uintmax_t budget = static_cast<std::uintmax_t>(std::max(max_iterations, 1));
  std::uintmax_t used = budget;
  double t = t0;
  double F = 0.0, dF = 0.0;
  auto converged_at = [&](double x) { // updates F, dF: a further Newton step is below rounding of t's scale
    condition(x, ra, zr, F, dF);
    return F == 0.0 || (dF > 0.0 && std::abs(F / dF) <= 1e-13 * scale);
  };
  bool threw = false; // Boost's Newton lost its bracket's sign change: F' <= 0 on the way
  try {
    t = boost::math::tools::newton_raphson_iterate(f, t0, lo, hi, digits, used);
  } catch (const boost::math::evaluation_error&) {
    threw = true;
  }
  bool converged = !threw && converged_at(t);
  if (!converged && (threw || used < budget)) {
    // Newton met F' <= 0 (no minimum there) and walked off: TOMS 748 on the sign change
    // F(lo) <= 0 <= F(hi), within its own max_iterations, finds the root, which the curvature
    // check below judges.
    std::uintmax_t left = threw ? budget : budget - used;
    try {
      const auto [t_lo, t_hi] = boost::math::tools::toms748_solve([&](double x) { return std::get<0>(f(x)); }, lo,
                                                                  hi, boost::math::tools::eps_tolerance<double>(), left);
      t = 0.5 * (t_lo + t_hi);
      converged = converged_at(t) || (t_hi - t_lo) <= 1e-13 * scale;
    } catch (const boost::math::evaluation_error&) {
      converged = converged_at(t);
    }
    used = threw ? left : used + left;
  }
  p.iterations = static_cast<int>(used);
  p.t = sign * t;
  p.residual = F;
  if (!converged && dF > 0.0) {
    p.why = "no convergence in " + std::to_string(max_iterations) + " iterations (r = " + std::to_string(r) +
            ", z - z_cs = " + std::to_string(zr) + ")";
    return p;
  }
  const double curvature_floor = 1e-10 * (kind == Kind::Paraboloid ? 1.0 : a * a + c * c);
  if (!(dF > curvature_floor)) {
    p.why = "the shell point (r = " + std::to_string(r) + ", z - z_cs = " + std::to_string(zr) +
            ") lies inside the tip beyond its centre of curvature: its closest point is not unique";
    return p;
  }
  p.ok = true;
  return p;
}

} // namespace afm::model

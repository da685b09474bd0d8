#pragma once
// The shell equilibrium as a first-order system in the reference arc length s0 in [0, pi]
// (north pole s0 = 0, cantilever side). This is the energy-consistent form of
// FORMULATION.md section 10, derived from U_T of eqn (3) as the Euler-Lagrange equations of
//   2 pi int { sin s0 [W(lambda_s, lambda_phi) + W_b(K_s, K_phi)] + r lambda_s g(r, z)
//              - (p/2) r^2 lambda_s sin psi } ds0,   g = gamma + w_cantilever + w_substrate,
// with r' = lambda_s cos psi, z' = -lambda_s sin psi as constraints whose multipliers are the
// force resultants (n_r, n_z) carried across a parallel circle (per radian). The equations are
// equivalent to eqn (4a, b) of the paper; see docs/formulation.md for the derivation.
//
// State y = (r, z, psi, n_r, n_z, M, V), parameters (p, z_cs):
//   r'   = lambda_s cos psi                     z'   = -lambda_s sin psi
//   psi' = 1 + K_s                              V'   = -pi r^2 z'
//   n_r' = lambda_s (tau_phi + g) + r lambda_s dg/dr + p r z'
//   n_z' = r lambda_s dg/dz - p r r'
//   M'   = kb (K_phi + nu K_s) cos psi + lambda_s (n_r sin psi + n_z cos psi)
// closed by K_phi = sin psi / sin s0 - 1, K_s = M / (kb sin s0) - nu K_phi (bending law),
// tau_s + g = (n_r cos psi - n_z sin psi) / r and the membrane law solved for lambda_s.
#include <cmath>
#include "model/dual.hpp"
#include "model/model.hpp"

namespace afm::shooting {

enum StateIndex { R = 0, Z, PSI, NR, NZ, MOM, VOL, N_STATES };
enum ParamIndex { P_OVER = 0, ZCS, N_PARAMS };

/// Largest |tau_s| (in units of chi, the laws' area-dilatation modulus) of a membrane state:
/// beyond it close_state reports a domain exit. The repository's 29 cases reach at most 0.1
/// (lipid_abousaleh_fig9 pole to pole at 1700 nm; the rest 0.002-0.07, largest over their
/// snapshot shapes); 10 is the neo-Hookean tension at a stretch of ~30 or a compression to ~0.3.
/// Newton's trial states on thin shells reach 1e7 (the repulsive film squeezed, tau_s = -g),
/// where the stretch is ~1e-3 and the integrator crawls; ending those integrations at once is
/// what the bound buys (docs/formulation.md section 7, rule 3 of the fail-fast trials).
inline constexpr double max_tension_hat = 10.0;

/// Everything the right-hand side and the observables derive from one state.
template <class T>
struct Closure {
  T lam_s, lam_phi, Ks, Kphi, tau_s, tau_phi;
  T w_c, wc_r, wc_z;  ///< cantilever potential and gradient
  T w_s, ws_r, ws_z;  ///< substrate potential and gradient
  T g, g_r, g_z;      ///< gamma + both potentials, and gradient
};

/// Computes the closure at (s0, y). Returns 0, or 1 (recoverable) when the state has left the
/// physical domain (r <= 0, |tau_s| > max_tension_hat, no stretch gives the tension, no
/// curvature gives the moment, no closest point on the tip).
template <class T>
int close_state(const model::Model& m, double s0, const T* y, const T& zcs, Closure<T>& c) {
  using std::cos;
  using std::sin;
  const double sin0 = std::sin(s0);
  const T& r = y[R];
  if (!(value_of(r) > 0.0)) return 1;
  const T spsi = sin(y[PSI]), cpsi = cos(y[PSI]);
  c.lam_phi = r / sin0;
  c.Kphi = spsi / sin0 - 1.0;
  if (!m.bending.strain_s_for_moment(y[MOM] / sin0, c.Kphi, c.Ks)) return 1;
  if (!m.cantilever.interaction(r, y[Z], zcs, c.w_c, c.wc_r, c.wc_z)) return 1;
  if (!m.substrate.interaction(r, y[Z], T(0.0), c.w_s, c.ws_r, c.ws_z)) return 1;
  c.g = m.gamma + c.w_c + c.w_s;
  c.g_r = c.wc_r + c.ws_r;
  c.g_z = c.wc_z + c.ws_z;
  c.tau_s = (y[NR] * cpsi - y[NZ] * spsi) / r - c.g;
  if (!(std::abs(value_of(c.tau_s)) <= max_tension_hat)) return 1;
  // lambda_s from the membrane law: Newton in double, then one step in T, which carries the
  // derivatives of the implicit function exactly (the residual vanishes at the root).
  double l_star = 0.0, dtau_dl = 0.0;
  if (!m.law.stretch_s_for_tension(value_of(c.tau_s), value_of(c.lam_phi), value_of(c.lam_phi), l_star, &dtau_dl))
    return 1;
  const T l0(l_star);
  c.lam_s = l0 - (m.law.tension_s(l0, c.lam_phi) - c.tau_s) / dtau_dl;
  c.tau_phi = m.law.tension_phi(c.lam_s, c.lam_phi);
  return 0;
}

/// The right-hand side dy/ds0 (see the header comment).
template <class T>
int shell_rhs(const model::Model& m, double s0, const T* y, const T& p, const T& zcs, T* dy) {
  using std::cos;
  using std::sin;
  Closure<T> c;
  if (int st = close_state(m, s0, y, zcs, c)) return st;
  const T spsi = sin(y[PSI]), cpsi = cos(y[PSI]);
  const T& r = y[R];
  const T& ls = c.lam_s;
  dy[R] = ls * cpsi;
  dy[Z] = -ls * spsi;
  dy[PSI] = 1.0 + c.Ks;
  dy[NR] = ls * (c.tau_phi + c.g) + r * ls * c.g_r + p * r * dy[Z];
  dy[NZ] = r * ls * c.g_z - p * r * dy[R];
  dy[MOM] = m.bending.moment_phi(c.Ks, c.Kphi) * cpsi + ls * (y[NR] * spsi + y[NZ] * cpsi);
  dy[VOL] = -M_PI * r * r * dy[Z];
  return 0;
}

} // namespace afm::shooting

#pragma once
// Bending law: moments in Koiter-type bending strains measured per reference length,
//   K_s = lambda_s kappa_s - 1,  K_phi = lambda_phi kappa_phi - 1  (zero on the rest sphere).
// Elastic (FORMULATION.md sections 3 and 10; the paper's m_ss, m_phiphi of eqn (4b)):
//   W_b = (kb/2) Q,  Q = K_s^2 + K_phi^2 + 2 nu K_s K_phi       per reference area,
//   m_s = dW_b/dK_s = kb (K_s + nu K_phi),  m_phi = kb (K_phi + nu K_s).
// Elasto-plastic (effects.yield_stress / yield_moment, docs/effects.md): deformation theory
// for monotonic loading with the fully plastic moment m_p, energy-consistent so that both
// solvers stay exact:
//   W_b = (m_p^2 / kb) ln cosh x,  x = m_el / m_p,  m_el = kb sqrt(Q),
//   m_s = kb (K_s + nu K_phi) tanh(x) / x,  m_phi = kb (K_phi + nu K_s) tanh(x) / x,
// which is the elastic law for x << 1 and bounds the moment measure by m_p as x grows.
// ln cosh sqrt(y) and tanh(sqrt y)/sqrt y are even in x: written as functions of y = x^2
// (a series near 0), they have every derivative at the rest sphere, where sqrt(Q) has none.
#include <cmath>
#include <limits>

#include "model/dual.hpp"

namespace afm::model {

namespace plastic {
/// ln cosh(sqrt y), y >= 0.
template <class T> T lncosh_sqrt(const T& y) {
  using std::exp;
  using std::log;
  using std::sqrt;
  if (y < 0.09) { // 12 terms of the Taylor series: relative error below 1e-18 at y = 0.09
    static constexpr double a[12] = {1.0 / 2,
                                     -1.0 / 12,
                                     1.0 / 45,
                                     -17.0 / 2520,
                                     31.0 / 14175,
                                     -691.0 / 935550,
                                     10922.0 / 42567525,
                                     -929569.0 / 10216206000,
                                     3202291.0 / 97692469875,
                                     -221930581.0 / 18561569276250,
                                     9444233042.0 / 2143861251406875,
                                     -56963745931.0 / 34806217964017500};
    T s = T(a[11]);
    for (int n = 10; n >= 0; --n) s = s * y + a[n];
    return s * y;
  }
  const T x = sqrt(y);
  return x + log(1.0 + exp(-2.0 * x)) - std::log(2.0); // no overflow for large x
}
/// tanh(sqrt y) / sqrt y = 2 d/dy lncosh_sqrt(y), y >= 0.
template <class T> T tanhc_sqrt(const T& y) {
  using std::exp;
  using std::sqrt;
  if (y < 0.09) {
    static constexpr double b[12] = {1.0,
                                     -1.0 / 3,
                                     2.0 / 15,
                                     -17.0 / 315,
                                     62.0 / 2835,
                                     -1382.0 / 155925,
                                     21844.0 / 6081075,
                                     -929569.0 / 638512875,
                                     6404582.0 / 10854718875,
                                     -443861162.0 / 1856156927625,
                                     18888466084.0 / 194896477400625,
                                     -113927491862.0 / 2900518163668125};
    T s = T(b[11]);
    for (int n = 10; n >= 0; --n) s = s * y + b[n];
    return s;
  }
  const T x = sqrt(y);
  const T e = exp(-2.0 * x);
  return (1.0 - e) / ((1.0 + e) * x);
}
} // namespace plastic

struct BendingLaw {
  double kb = 0.0; ///< kb^ = kb / (chi R0^2), eqns (9), (10)
  double nu = 0.5;
  double m_p = std::numeric_limits<double>::infinity(); ///< fully plastic moment m_p / (chi R0); inf: elastic

  bool plastic() const { return m_p < std::numeric_limits<double>::infinity(); }

  template <class T> T energy(const T& Ks, const T& Kp) const {
    if (!plastic()) return 0.5 * kb * (Ks * Ks + Kp * Kp + 2.0 * nu * Ks * Kp);
    const double r = kb / m_p;
    return (m_p * m_p / kb) * plastic::lncosh_sqrt(r * r * (Ks * Ks + Kp * Kp + 2.0 * nu * Ks * Kp));
  }
  template <class T> T moment_s(const T& Ks, const T& Kp) const {
    if (!plastic()) return kb * (Ks + nu * Kp);
    return kb * (Ks + nu * Kp) * secant(Ks, Kp);
  }
  template <class T> T moment_phi(const T& Ks, const T& Kp) const {
    if (!plastic()) return kb * (Kp + nu * Ks);
    return kb * (Kp + nu * Ks) * secant(Ks, Kp);
  }
  /// tanh(x)/x, the plastic moments' ratio to the elastic ones (1 for the elastic law).
  template <class T> T secant(const T& Ks, const T& Kp) const {
    const double r = kb / m_p;
    return plastic::tanhc_sqrt(r * r * (Ks * Ks + Kp * Kp + 2.0 * nu * Ks * Kp));
  }

  /// Inverts moment_s for K_s given K_phi (the shooting closure). Elastic: K_s = m_s/kb - nu K_phi.
  /// Plastic: a safeguarded Newton in double on the scalar a = (kb/m_p)(K_s + nu K_phi)
  /// (strain_s_for_moment_plastic), then one Newton step in T, which carries the derivatives of
  /// the implicit function exactly. False (a recoverable failure) when |m_s| reaches what the law
  /// can carry at this K_phi (it tends to m_p as K_s grows).
  template <class T> bool strain_s_for_moment(const T& ms, const T& Kp, T& Ks) const {
    if (!plastic()) {
      Ks = ms / kb - nu * Kp;
      return true;
    }
    double ks = 0.0;
    if (!strain_s_for_moment_plastic(value_of(ms), value_of(Kp), ks)) return false;
    const T k0(ks);
    const double dm = dmoment_s_dKs(ks, value_of(Kp));
    if (!(dm > 0.0)) return false;
    Ks = k0 - (moment_s(k0, Kp) - ms) / dm;
    return true;
  }
  /// d m_s / d K_s at fixed K_phi (> 0: the plastic energy is convex in the strains).
  double dmoment_s_dKs(double Ks, double Kp) const;
  /// The plastic inversion in double (false when |m_s| is beyond the law's reach at this K_phi).
  bool strain_s_for_moment_plastic(double ms, double Kp, double& Ks) const;
};

} // namespace afm::model

#include "model/bending.hpp"

#include <cmath>
#include <tuple>

#include "model/dual.hpp"

namespace afm::model {

double BendingLaw::dmoment_s_dKs(double Ks, double Kp) const {
  return moment_s(Dual<1>::variable(Ks, 0), Dual<1>(Kp)).d[0];
}

bool BendingLaw::strain_s_for_moment_plastic(double ms, double Kp, double& Ks) const {
  // With r = kb/m_p, mu = m_s/m_p, a = r (K_s + nu K_phi) and b^2 = r^2 (1 - nu^2) K_phi^2, the
  // law reads mu = a t(a^2 + b^2), t = tanh(x)/x at x^2 = a^2 + b^2: odd and increasing in a,
  // below 1 in magnitude. For |mu| < 1 the root lies in [|mu|, |mu| sqrt((1 + b^2)/(1 - mu^2))]
  // (t <= 1, and (x coth x)^2 <= 1 + x^2); a safeguarded Newton on a in that bracket.
  const double r = kb / m_p;
  const double mu = ms / m_p, amu = std::abs(mu);
  if (!std::isfinite(mu) || !std::isfinite(Kp)) return false;
  if (amu == 0.0) {
    Ks = -nu * Kp;
    return true;
  }
  if (!(amu < 1.0 - 1e-12)) return false; // the moment the law cannot carry
  const double b2 = r * r * (1.0 - nu * nu) * Kp * Kp;
  const double lo = amu, hi = amu * std::sqrt((1.0 + b2) / (1.0 - amu * amu));
  if (!std::isfinite(hi)) return false;
  auto g = [&](double a) {
    const auto A = Dual<1>::variable(a, 0);
    const auto v = A * plastic::tanhc_sqrt(A * A + b2) - amu;
    return std::make_tuple(v.v, v.d[0]);
  };
  // Newton from the small-strain guess a = mu (1 + (mu^2 + b^2)/3); a step that leaves the
  // bracket, which shrinks by the sign of g, is a bisection.
  double lo_b = lo, hi_b = hi;
  double a = std::min(hi, std::max(lo, amu * (1.0 + (amu * amu + b2) / 3.0)));
  bool converged = false;
  for (int it = 0; it < 200 && !converged; ++it) {
    const auto [v, dv] = g(a);
    if (v == 0.0) break;
    (v < 0.0 ? lo_b : hi_b) = a;
    double next = dv > 0.0 ? a - v / dv : 0.5 * (lo_b + hi_b);
    if (!(next > lo_b && next < hi_b)) next = 0.5 * (lo_b + hi_b);
    converged = std::abs(next - a) <= 4e-16 * a || hi_b - lo_b <= 4e-16 * hi_b;
    a = next;
  }
  const auto [res, slope] = g(a);
  if (!(slope > 0.0) || !(std::abs(res) <= 1e-12 * amu)) return false;
  Ks = std::copysign(a, mu) / r - nu * Kp;
  return std::isfinite(Ks);
}

} // namespace afm::model

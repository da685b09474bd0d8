#include "model/membrane_laws.hpp"

#include <cstdint>
#include <tuple>

#include <boost/math/tools/roots.hpp>
#include <boost/math/tools/toms748_solve.hpp>

#include "model/dual.hpp"

namespace afm::model {

bool MembraneLaw::stretch_s_for_tension(double tau, double l2, double guess, double& l1, double* dtau_dl1) const {
  // tension_s increases with l1 over the physical range of every law: Boost's safeguarded
  // Newton from the guess (steps that leave the bracket become bisections), with the derivative
  // from one dual part. Where the tension falls with l1 (the Skalak law under strong azimuthal
  // compression, below its minimum) Newton walks to the bracket's end; TOMS 748 on the
  // sign-change bracket [1e-3, 1e3] then finds the root. The bracket's ends are evaluated only
  // then: this runs at every right-hand-side call of the shooting integration.
  double last_x = 0.0, last_r = 0.0, last_dr = 0.0; // the last evaluation
  auto f = [&](double x) {
    const auto t = tension_s(Dual<1>::variable(x, 0), Dual<1>(l2));
    last_x = x, last_r = t.v - tau, last_dr = t.d[0];
    return std::make_tuple(last_r, last_dr);
  };
  auto converged = [&](double x) {
    const auto [r, dr] = f(x);
    if (dtau_dl1) *dtau_dl1 = dr;
    return r == 0.0 || (dr > 0.0 && std::abs(r / dr) <= 1e-12 * x);
  };
  const double lo = 1e-3, hi = 1e3;
  const double x0 = (guess > lo && guess < hi) ? guess : 1.0;
  // Newton doubles the digits per step: a relative step below 2^-40 leaves x good to rounding.
  constexpr int digits = 40;
  std::uintmax_t iterations = 100;
  try {
    l1 = boost::math::tools::newton_raphson_iterate(f, x0, lo, hi, digits, iterations);
    // Where Newton's own last step (not a bisection) led to l1 and was below 1e-12 l1, l1 is
    // within ~1e-24 of the root: its derivative is the last one, good to 1e-12.
    const double step = last_dr > 0.0 ? last_r / last_dr : 0.0;
    if (last_dr > 0.0 && std::abs(last_x - step - l1) <= 1e-15 * l1 && std::abs(step) <= 1e-12 * l1) {
      if (dtau_dl1) *dtau_dl1 = last_dr;
      return true;
    }
    if (converged(l1)) return true;
  } catch (const boost::math::evaluation_error&) {
  }
  const double f_lo = std::get<0>(f(lo)), f_hi = std::get<0>(f(hi));
  if (f_lo > 0 || f_hi < 0) return false;
  if (f_lo == 0.0 || f_hi == 0.0) {
    l1 = f_lo == 0.0 ? lo : hi;
    if (dtau_dl1) *dtau_dl1 = std::get<1>(f(l1));
    return true;
  }
  iterations = 100;
  try {
    const auto [a, b] = boost::math::tools::toms748_solve([&](double x) { return std::get<0>(f(x)); }, lo, hi, f_lo,
                                                          f_hi, boost::math::tools::eps_tolerance<double>(), iterations);
    l1 = 0.5 * (a + b);
  } catch (const boost::math::evaluation_error&) {
    return false;
  }
  const bool near = std::abs(std::get<0>(f(l1))) <= 1e-12 * (1.0 + std::abs(tau));
  return converged(l1) || near;
}

} // namespace afm::model

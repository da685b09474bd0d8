// Where the fit's Jacobian comes from: differences of whole curves (the default), or the
// curve's own implicit-function derivatives (analysis/fit.hpp).
#include <cmath>
#include <stdexcept>

#include "analysis/fit.hpp"
#include "analysis/fit_problem.hpp"
#include "sim/case_keys.hpp"

namespace afm::analysis {
namespace {

/// F at every point of a curve, or nullopt when the curve does not reach one.
std::optional<std::vector<double>> forces(const sim::SimulatedCurve& s, const std::vector<double>& t) {
  std::vector<double> F;
  F.reserve(t.size());
  for (double x : t) {
    const auto f = detail::model_force_at(s, x);
    if (!f) return std::nullopt;
    F.push_back(*f);
  }
  return F;
}

/// The key's value stepped by `sign` x step: in its logarithm where its sign is fixed or it must
/// stay >= 0 (and is > 0 here), in the logarithm of value - 1 for a key that is at least 1.
double stepped(const model::Case& c, const std::string& key, double v, double step, int sign) {
  const sim::Sign rule = sim::find_key(key).sign;
  if (rule == sim::Sign::Positive || rule == sim::Sign::Negative) return v * std::exp(sign * step);
  if (rule == sim::Sign::AtLeastOne && v > 1) return 1 + (v - 1) * std::exp(sign * step);
  // a key that must stay >= 0 steps by its own size (a drainage compliance of 1e-21 m^3/Pa has
  // no natural scale of 1; an additive step would leave its range)
  if (rule == sim::Sign::NonNegative && v > 0) return v * std::exp(sign * step);
  return v + sign * step * std::max(std::abs(v), detail::natural_scale(c, key));
}

} // namespace

DerivativeFn finite_difference_derivatives(CurveFn simulate, double step, bool central) {
  if (!simulate) simulate = [](const model::Case& c) { return sim::simulate(c); };
  return [simulate, step, central](const model::Case& c, const std::vector<std::string>& keys,
                                   const sim::SimulatedCurve& curve, const std::vector<double>& t,
                                   std::vector<std::vector<double>>& dF, std::string& why) {
    const auto F0 = forces(curve, t);
    if (!F0) {
      why = "the base curve does not reach the fitted rows";
      return false;
    }
    // The curve at the key stepped by sign; nullopt (with why) when it cannot be traced there.
    auto side = [&](const std::string& key, double v, int sign, double& vs) -> std::optional<std::vector<double>> {
      vs = stepped(c, key, v, step, sign);
      try {
        model::Case cs = c;
        sim::set_key(cs, key, vs);
        const sim::SimulatedCurve s = simulate(cs);
        auto F = forces(s, t);
        if (!F) why = key + " stepped to " + std::to_string(vs) + ": the curve stops early (" + s.reason + ")";
        return F;
      } catch (const std::exception& e) {
        why = key + " stepped to " + std::to_string(vs) + ": " + e.what();
        return std::nullopt;
      }
    };
    dF.assign(keys.size(), std::vector<double>(t.size(), 0.0));
    for (std::size_t k = 0; k < keys.size(); ++k) {
      const double v = sim::get_key(c, keys[k]);
      double vp = v, vm = v;
      auto Fp = side(keys[k], v, +1, vp);
      std::optional<std::vector<double>> Fm;
      if (central || !Fp) Fm = side(keys[k], v, -1, vm);
      const std::vector<double>& hi = Fp ? *Fp : *F0;
      const std::vector<double>& lo = Fm ? *Fm : *F0;
      if (!Fp && !Fm) return false;
      if (!Fp) vp = v;
      if (!Fm) vm = v;
      for (std::size_t i = 0; i < t.size(); ++i) dF[k][i] = (hi[i] - lo[i]) / (vp - vm);
    }
    return true;
  };
}

CurveSource implicit_derivative_source(const std::vector<std::string>& keys) {
  CurveSource s;
  s.simulate = [keys](const model::Case& c) {
    sim::SimulateOptions o;
    o.derivatives = keys;
    return sim::simulate(c, o);
  };
  s.derivatives = [keys](const model::Case&, const std::vector<std::string>& wanted, const sim::SimulatedCurve& curve,
                         const std::vector<double>& t, std::vector<std::vector<double>>& dF, std::string& why) {
    if (wanted != keys) {
      why = "the curve source carries derivatives for other keys than the fit's";
      return false;
    }
    if (curve.dforce.size() != keys.size()) {
      why = "no derivatives along the curve: " + (curve.derivative_error.empty() ? curve.reason : curve.derivative_error);
      return false;
    }
    dF.assign(keys.size(), std::vector<double>(t.size(), 0.0));
    sim::SimulatedCurve column; // one derivative as a curve, for the same interpolation
    column.delta_c_m = curve.delta_c_m;
    for (std::size_t k = 0; k < keys.size(); ++k) {
      column.force_N = curve.dforce[k];
      for (std::size_t i = 0; i < t.size(); ++i) {
        // Before the zero-force point (the approach, or below the curve): not covered; there
        // F is the adhesion's, small, and at Delta_C = 0 itself dF/dp = 0 (F = 0 for every p).
        if (!column.delta_c_m.empty() && t[i] < column.delta_c_m.front()) continue;
        const auto d = column.force_at(t[i]);
        if (!d) {
          why = "Delta_C = " + std::to_string(t[i]) + " m lies outside the contact branch the derivatives cover";
          return false;
        }
        dF[k][i] = *d;
      }
    }
    return true;
  };
  return s;
}

} // namespace afm::analysis

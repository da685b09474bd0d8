#include "sim/simulate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "sim/case_keys.hpp"
#include "sim/curve_derivatives.hpp"
#include "sim/solver_factory.hpp"

namespace afm::sim {
namespace {

/// Steffen's monotone cubic through (x_i, y_i), x strictly increasing (M. Steffen, A&A 239,
/// 443 (1990)): no overshoot between data, C1.
double steffen(const std::vector<double>& x, const std::vector<double>& y, double t) {
  const std::size_t n = x.size();
  std::size_t i = std::upper_bound(x.begin(), x.end(), t) - x.begin();
  i = std::clamp<std::size_t>(i, 1, n - 1) - 1;
  auto h = [&](std::size_t k) { return x[k + 1] - x[k]; };
  auto s = [&](std::size_t k) { return (y[k + 1] - y[k]) / h(k); };
  auto slope = [&](std::size_t k) {
    if (n == 2) return s(0);
    if (k == 0 || k == n - 1) {
      // one-sided end slope (Steffen eqn 26-27)
      const std::size_t a = k == 0 ? 0 : n - 2, b = k == 0 ? 1 : n - 3;
      const double p = k == 0 ? s(0) * (1 + h(0) / (h(0) + h(1))) - s(1) * h(0) / (h(0) + h(1))
                              : s(a) * (1 + h(a) / (h(a) + h(b))) - s(b) * h(a) / (h(a) + h(b));
      if (p * s(a) <= 0) return 0.0;
      if (std::abs(p) > 2 * std::abs(s(a))) return 2 * s(a);
      return p;
    }
    const double sm = s(k - 1), sp = s(k);
    const double p = (sm * h(k) + sp * h(k - 1)) / (h(k - 1) + h(k));
    return (std::copysign(1.0, sm) + std::copysign(1.0, sp)) *
           std::min({std::abs(sm), std::abs(sp), 0.5 * std::abs(p)});
  };
  const double yp0 = slope(i), yp1 = slope(i + 1), hi = h(i), si = s(i);
  const double d = t - x[i];
  const double a = (yp0 + yp1 - 2 * si) / (hi * hi), b = (3 * si - 2 * yp0 - yp1) / hi;
  return y[i] + d * (yp0 + d * (b + d * a));
}

} // namespace

double SimulatedCurve::monotone_end_m() const {
  if (delta_c_m.empty()) return 0.0;
  double end = delta_c_m.front();
  for (std::size_t i = 1; i < delta_c_m.size() && delta_c_m[i] > end; ++i) end = delta_c_m[i];
  return end;
}

WarmStart SimulatedCurve::zero_force_state() const {
  WarmStart w;
  if (!curve.points.empty()) w.state = curve.points.front().u;
  w.solver_settings = solver_settings;
  return w;
}

std::optional<double> SimulatedCurve::force_at(double t) const {
  std::vector<double> x, y;
  for (std::size_t i = 0; i < approach_delta_c_m.size(); ++i)
    if (approach_delta_c_m[i] < 0 && (x.empty() || approach_delta_c_m[i] > x.back()))
      x.push_back(approach_delta_c_m[i]), y.push_back(approach_force_N[i]);
  for (std::size_t i = 0; i < delta_c_m.size(); ++i) {
    if (!x.empty() && !(delta_c_m[i] > x.back())) {
      if (x.back() >= 0) break; // a snap-back: the curve stops being a function of Delta_C
      continue;
    }
    x.push_back(delta_c_m[i]), y.push_back(force_N[i]);
  }
  if (x.size() < 2 || !(t >= x.front() && t <= x.back())) return std::nullopt;
  return steffen(x, y, t);
}

std::vector<double> SimulatedCurve::forces_at(const std::vector<double>& d) const {
  std::vector<double> out;
  out.reserve(d.size());
  for (double t : d) {
    const auto f = force_at(t);
    if (!f) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "Delta_C = %.4g m lies outside the simulated curve (it reaches %.4g m%s)", t,
                    monotone_end_m(), complete ? "" : ", stopped early");
      throw std::runtime_error(std::string(buf) + (complete ? "" : ": " + reason));
    }
    out.push_back(*f);
  }
  return out;
}

SimulatedCurve simulate(const model::Case& c, const SimulateOptions& o) {
  SimulatedCurve out;
  out.model = model::make_model(c);
  const model::Model& m = out.model;
  for (const auto& k : o.derivatives) (void)get_key(c, k); // an unknown or inapplicable key before any solve
  auto solver = make_solver(m, c, out.solver_settings, derivatives_need_pole_to_pole(c, o.derivatives));
  out.solver = solver->name();
  const double L = m.scales.length, Fs = m.scales.force();
  path::PathSettings ps = path_settings(c, m);
  if (o.progress) ps.progress = [&](double f, const path::Observables&) { o.progress(f); };
  if (o.log) ps.log = o.log;
  ps.budget.cancel = o.cancel;
  ps.stop_at_buckling = o.stop_at_buckling;
  if (o.warm_start && o.warm_start->state.size() > 0 && o.warm_start->solver_settings == out.solver_settings)
    ps.warm_start = &o.warm_start->state;
  const auto t0 = std::chrono::steady_clock::now();
  out.curve = path::trace_curve(*solver, m, ps);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.warm_started = ps.warm_start && !out.curve.warm_start_failed;
  out.complete = out.curve.complete;
  out.reason = out.curve.reason;
  for (const auto& p : out.curve.points) {
    out.delta_c_m.push_back(p.delta_c * L);
    out.force_N.push_back(p.obs.force * Fs);
  }
  for (const auto& p : out.curve.approach) {
    out.approach_delta_c_m.push_back(p.delta_c * L);
    out.approach_force_N.push_back(p.obs.force * Fs);
  }
  if (!o.derivatives.empty() && !out.curve.points.empty()) {
    try {
      out.dforce = curve_derivatives(c, *solver, out.curve, o.derivatives).dforce;
    } catch (const std::runtime_error& e) {
      out.derivative_error = e.what();
    }
  }
  if (out.curve.buckling.found) {
    out.buckling_delta_c_m = out.curve.buckling.delta_c * L;
    out.buckling_force_N = out.curve.buckling.force * Fs;
  }
  return out;
}

} // namespace afm::sim

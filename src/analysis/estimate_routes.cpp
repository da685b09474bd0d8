// The estimator routes of analysis/estimate.hpp: each fits its laws over its ranges
// (estimate_ranges.hpp) and turns the fitted coefficients into shell properties through the
// laws of model/asymptotes.hpp, evaluated at unit arguments where a law is a power law.
#include "analysis/estimate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "analysis/estimate_fits.hpp"
#include "analysis/estimate_ranges.hpp"
#include "analysis/fit.hpp"
#include "model/asymptotes.hpp"
#include "model/model.hpp"
#include "sim/case_keys.hpp"

namespace afm::analysis {
namespace {

namespace as = model::asymptotes;
using namespace estimate_detail;

/// Cubic range: the contact branch up to this per-pole Delta / R0.
constexpr double cubic_max_delta_over_r0 = 0.5;

struct Failed {
  std::string reason;
};

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

struct Setting {
  const model::Case& c;
  model::Model m;
  Branch b;
  double R0 = 0, nu = 0, Y = 1, P0 = 0;
  bool polymer = false, liquid = false;
};

bool polymer_form(const model::Case& c) { return c.shell.youngs_modulus.has_value() && c.shell.thickness.has_value(); }

/// The properties `names` = q with covariance `cov` (delta method), and their correlation.
void set_properties(EstimateResult& r, const std::vector<std::string>& names, const Eigen::VectorXd& q,
                    const Eigen::MatrixXd& cov) {
  const int n = static_cast<int>(names.size());
  r.correlation_names = names;
  r.correlation.assign(n, std::vector<double>(n, NAN));
  for (int i = 0; i < n; ++i) {
    r.properties[names[i]] = {q(i), std::sqrt(std::max(cov(i, i), 0.0))};
    for (int j = 0; j < n; ++j)
      if (cov(i, i) > 0 && cov(j, j) > 0) r.correlation[i][j] = cov(i, j) / std::sqrt(cov(i, i) * cov(j, j));
  }
}

RouteFit route_fit(std::string law, std::string form, std::string rule, const Branch& b, std::size_t from,
                   std::size_t to, const LinearFit& f) {
  RouteFit r;
  r.law = std::move(law);
  r.form = std::move(form);
  r.rule = std::move(rule);
  r.range_m = {b.x[from], b.x[to - 1]};
  r.points = static_cast<int>(to - from);
  r.r2 = f.r2;
  r.rss_N2 = f.rms * f.rms * f.n;
  r.parameters_fitted = static_cast<int>(f.p.size());
  return r;
}

/// sqrt(chi kb) [N] from the slope k [N/m] of eqn (13b): F = c13 sqrt(chi kb) Delta_C / R0,
/// c13 = reissner_slope_13b(kb^ = 1, Y^) = 4 sqrt(Y^).
double sqrt_chi_kb_from_slope(const Setting& s, double k) { return k * s.R0 / as::reissner_slope_13b(1.0, s.Y); }

/// Polymer shell of thickness h with the given sqrt(chi kb): chi kb = chi^2 R0^2 kb^(h) (eqn 10).
as::PolymerShell polymer_with_thickness(const Setting& s, double sqrt_chi_kb, double h) {
  const double chi = sqrt_chi_kb / (s.R0 * std::sqrt(as::kb_hat_from_thickness(h / s.R0, s.nu)));
  return {chi / h, h};
}

/// The cubic coefficient C3 [N/m^3] of F = C3 Delta_C^3 that eqn (16a) (gas) or (16b)
/// (liquid) gives for chi: F(Delta_C = R0) = chi R0 x law(P0^, Delta / R0 = 1/2).
double cubic_coefficient(const Setting& s, double chi) {
  const double law = s.liquid ? as::cubic_16b(0.5) : as::cubic_16a(s.P0 * s.R0 / chi, 0.5);
  return chi * law / (s.R0 * s.R0);
}

/// chi from C3: (16b) is linear in chi; (16a) rises monotonically towards 3 pi P0 / (8 R0), solved
/// by bisection in log chi. Failed when C3 is not positive or beyond the gas's limit.
double chi_from_cubic(const Setting& s, double C3) {
  if (!(C3 > 0))
    throw Failed{"the cubic coefficient is not positive (C3 = " + num(C3) +
                 " N/m^3): the data do not curve upwards over the range"};
  if (s.liquid) return C3 / cubic_coefficient(s, 1.0);
  const double chi_scale = s.P0 * s.R0;
  const double limit = cubic_coefficient(s, 1e12 * chi_scale);
  if (!(C3 < limit))
    throw Failed{"the cubic coefficient C3 = " + num(C3) + " N/m^3 is at or beyond what a gas core at P0 = " +
                 num(s.P0) + " Pa allows in eqn (16a) (3 pi P0 / (8 R0) = " + num(limit) +
                 " N/m^3): the upturn is stiffer than the gas can give (a liquid core? [fluid] kind = \"liquid\")"};
  double lo = std::log(1e-12 * chi_scale), hi = std::log(1e12 * chi_scale);
  for (int i = 0; i < 200 && hi - lo > 1e-14; ++i) {
    const double mid = 0.5 * (lo + hi);
    (cubic_coefficient(s, std::exp(mid)) < C3 ? lo : hi) = mid;
  }
  return std::exp(0.5 * (lo + hi));
}

std::size_t cubic_end(const Setting& s) {
  std::size_t end = 0;
  while (end < s.b.x.size() && 0.5 * s.b.x[end] / s.R0 <= cubic_max_delta_over_r0) ++end;
  return end;
}

void require_points(std::size_t n, const std::string& what) {
  if (n < min_points)
    throw Failed{"too few points in the " + what + ": " + std::to_string(n) + ", at least " +
                 std::to_string(min_points) + " needed"};
}

Window reissner_or_fail(const Setting& s, std::size_t point_cap) {
  require_points(std::min(point_cap, s.b.x.size()), "Reissner range");
  auto w = reissner_window(s.b, point_cap);
  if (!w)
    throw Failed{"no initial linear (Reissner) range: no " + std::to_string(min_points) +
                 " consecutive contact points (bins) are on a line within " + num(100 * reissner_tolerance) +
                 "% of their force range plus " + num(reissner_noise_sigmas) + " noise sigma"};
  if (!(w->fit.p(1) > 0)) throw Failed{"the Reissner slope is not positive (" + num(w->fit.p(1)) + " N/m)"};
  return *w;
}

std::string reissner_rule() {
  return "first window of >= " + std::to_string(min_points) + " points (bins) on a line, grown while every one is within " +
         num(100 * reissner_tolerance) + "% of its force range + " +
         num(reissner_noise_sigmas) + " noise sigma of the line";
}

RouteFit reissner_fit(const Setting& s, const Window& w, std::size_t cap_note) {
  RouteFit r = route_fit("13b", "F = F0 + k Delta_C", reissner_rule() + (cap_note ? ", ending before the buckling point" : ""),
                         s.b, w.from, w.to, w.fit);
  r.parameters["slope_N_per_m"] = {w.fit.p(1), w.fit.stderr_of(1)};
  r.parameters["intercept_N"] = {w.fit.p(0), w.fit.stderr_of(0)};
  return r;
}

Buckling buckling_or_fail(const Setting& s) {
  auto bk = find_buckling(s.b);
  if (!bk)
    throw Failed{"no buckling point in the data: the local slope never falls below " +
                 std::to_string(int(100 * buckling_slope_drop)) + "% of its largest earlier value"};
  return *bk;
}

RouteFit buckling_fit(const Buckling& bk) {
  RouteFit r;
  r.law = "15";
  r.form = "Delta_C,b = 2 x 2.5 h";
  r.rule = "detected where a " + std::to_string(bk.window) + "-point local slope falls below " +
           std::to_string(int(100 * buckling_slope_drop)) +
           "% of the largest earlier one, placed at the end of the left line of the best two-line split there";
  r.range_m = {bk.delta_c, bk.delta_c};
  r.points = 1;
  r.parameters["delta_c_m"] = {bk.delta_c, bk.resolution / std::sqrt(12.0)};
  r.parameters["force_N"] = {bk.force, std::nullopt};
  r.parameters["slope_peak_N_per_m"] = {bk.slope_peak, std::nullopt};
  r.parameters["slope_after_N_per_m"] = {bk.slope_at, std::nullopt};
  return r;
}

void set_polymer(EstimateResult& r, const Eigen::VectorXd& q, const Eigen::MatrixXd& cov) {
  set_properties(r, {"youngs_modulus", "thickness"}, q, cov);
}

void route_reissner(const Setting& s, EstimateResult& r) {
  const Window w = reissner_or_fail(s, s.b.x.size());
  r.fits.push_back(reissner_fit(s, w, 0));
  Eigen::VectorXd p(1);
  p << w.fit.p(1);
  const Eigen::MatrixXd cp = w.fit.cov.block(1, 1, 1, 1);
  if (s.polymer) {
    const double h = *s.c.shell.thickness;
    auto f = [&](const Eigen::VectorXd& v) {
      Eigen::VectorXd q(1);
      q << polymer_with_thickness(s, sqrt_chi_kb_from_slope(s, v(0)), h).E;
      return q;
    };
    const Eigen::VectorXd q = f(p);
    set_properties(r, {"youngs_modulus"}, q, propagate(f, p, cp));
  } else {
    const double chi = *s.c.shell.area_dilatation_modulus;
    auto f = [&](const Eigen::VectorXd& v) {
      Eigen::VectorXd q(1);
      q << std::pow(sqrt_chi_kb_from_slope(s, v(0)), 2) / chi;
      return q;
    };
    const Eigen::VectorXd q = f(p);
    set_properties(r, {"bending_modulus"}, q, propagate(f, p, cp));
  }
}

void route_reissner_buckling(const Setting& s, EstimateResult& r) {
  const Buckling bk = buckling_or_fail(s);
  const Window w = reissner_or_fail(s, bk.end);
  r.fits.push_back(reissner_fit(s, w, 1));
  r.fits.push_back(buckling_fit(bk));
  Eigen::VectorXd p(2);
  p << w.fit.p(1), bk.delta_c;
  Eigen::MatrixXd cp = Eigen::MatrixXd::Zero(2, 2);
  cp(0, 0) = w.fit.cov(1, 1);
  cp(1, 1) = std::pow(bk.resolution, 2) / 12.0;
  auto f = [&](const Eigen::VectorXd& v) {
    const double h = s.R0 * (v(1) / s.R0) / as::buckling_delta_c_15(1.0); // eqn (15), linear in h
    const auto shell = polymer_with_thickness(s, sqrt_chi_kb_from_slope(s, v(0)), h);
    Eigen::VectorXd q(2);
    q << shell.E, shell.h;
    return q;
  };
  set_polymer(r, f(p), propagate(f, p, cp));
}

void route_reissner_pogorelov(const Setting& s, EstimateResult& r) {
  const Buckling bk = buckling_or_fail(s);
  const Window w = reissner_or_fail(s, bk.end);
  std::size_t from = bk.end, to = from;
  while (to < s.b.x.size() && s.b.x[to] <= pogorelov_range_factor * bk.delta_c) ++to;
  require_points(to - from, "Pogorelov range");
  const Basis sqrt_basis{[](double x) { return std::sqrt(0.5 * x); }};
  const LinearFit pf = fit_linear(s.b.x, s.b.y, from, to, sqrt_basis);
  if (!(pf.p(0) > 0)) throw Failed{"the Pogorelov coefficient is not positive"};
  r.fits.push_back(reissner_fit(s, w, 1));
  r.fits.push_back(buckling_fit(bk));
  RouteFit pr = route_fit("14", "F = c sqrt(Delta), Delta = Delta_C / 2",
                          "from the buckling point to " + num(pogorelov_range_factor) +
                              " x its Delta_C",
                          s.b, from, to, pf);
  pr.parameters["coefficient_N_per_sqrt_m"] = {pf.p(0), pf.stderr_of(0)};
  r.fits.push_back(pr);
  Eigen::VectorXd p(2);
  p << w.fit.p(1), pf.p(0);
  Eigen::MatrixXd cp = Eigen::MatrixXd::Zero(2, 2);
  cp(0, 0) = w.fit.cov(1, 1);
  cp(1, 1) = pf.cov(0, 0);
  const double h_ref = *s.c.shell.thickness;
  auto f = [&](const Eigen::VectorXd& v) {
    const double S = sqrt_chi_kb_from_slope(s, v(0));
    // Eqn (14) at fixed sqrt(chi kb): c = chi R0 pogorelov_14(kb^, h^, Delta^ = 1) / sqrt(R0)
    // grows like sqrt(h) (chi ~ 1/h, kb^ ~ h^2), so h = h_ref (c / c(h_ref))^2.
    const auto ref = polymer_with_thickness(s, S, h_ref);
    const double chi_ref = ref.E * ref.h;
    const double kb_hat_ref = as::kb_hat_from_thickness(h_ref / s.R0, s.nu);
    const double c_ref = chi_ref * s.R0 * as::pogorelov_14(kb_hat_ref, h_ref / s.R0, 1.0) / std::sqrt(s.R0);
    const double h = h_ref * std::pow(v(1) / c_ref, 2);
    const auto shell = polymer_with_thickness(s, S, h);
    Eigen::VectorXd q(2);
    q << shell.E, shell.h;
    return q;
  };
  const Eigen::VectorXd q = f(p);
  set_polymer(r, q, propagate(f, p, cp));
  r.groups["buckling_delta_over_h"] = 0.5 * bk.delta_c / q(1);
}

/// chi and kb from F = a Delta_C + C3 Delta_C^3 (17a/b) or F = C3 Delta_C^3 (16a/b).
void route_cubic(const Setting& s, EstimateResult& r, bool with_reissner) {
  const std::size_t end = cubic_end(s);
  require_points(end, "cubic range");
  const std::string law = s.liquid ? (with_reissner ? "17b" : "16b") : (with_reissner ? "17a" : "16a");
  Basis basis;
  if (with_reissner) basis.push_back([](double x) { return x; });
  basis.push_back([](double x) { return x * x * x; });
  const LinearFit f = fit_linear(s.b.x, s.b.y, 0, end, basis);
  const int kc = with_reissner ? 1 : 0;
  RouteFit rf = route_fit(law, with_reissner ? "F = a Delta_C + C3 Delta_C^3" : "F = C3 Delta_C^3",
                          "the contact branch up to Delta / R0 = " + num(cubic_max_delta_over_r0),
                          s.b, 0, end, f);
  if (with_reissner) rf.parameters["linear_N_per_m"] = {f.p(0), f.stderr_of(0)};
  rf.parameters["cubic_N_per_m3"] = {f.p(kc), f.stderr_of(kc)};
  r.fits.push_back(rf);
  if (with_reissner && !(f.p(0) > 0))
    throw Failed{"the linear (Reissner) coefficient of eqn (17) is not positive (" + num(f.p(0)) + " N/m)"};
  chi_from_cubic(s, f.p(kc)); // fails with the reason before the propagation
  const Eigen::VectorXd p = f.p;
  if (with_reissner) {
    auto g = [&](const Eigen::VectorXd& v) {
      const double chi = chi_from_cubic(s, v(1));
      const double kb = std::pow(sqrt_chi_kb_from_slope(s, v(0)), 2) / chi;
      Eigen::VectorXd q(2);
      if (s.polymer) {
        const auto shell = as::polymer_from_moduli(chi, kb, s.nu);
        q << shell.E, shell.h;
      } else {
        q << chi, kb;
      }
      return q;
    };
    const Eigen::VectorXd q = g(p);
    const Eigen::MatrixXd cq = propagate(g, p, f.cov);
    if (s.polymer) set_polymer(r, q, cq);
    else set_properties(r, {"area_dilatation_modulus", "bending_modulus"}, q, cq);
  } else {
    auto g = [&](const Eigen::VectorXd& v) {
      Eigen::VectorXd q(1);
      const double chi = chi_from_cubic(s, v(0));
      q << (s.polymer ? chi / *s.c.shell.thickness : chi);
      return q;
    };
    const Eigen::VectorXd q = g(p);
    set_properties(r, {s.polymer ? "youngs_modulus" : "area_dilatation_modulus"}, q, propagate(g, p, f.cov));
  }
}

/// chi and kb the result implies, the case's values where the route leaves them.
std::pair<double, double> moduli_of(const Setting& s, const EstimateResult& r) {
  auto get = [&](const char* k, std::optional<double> fallback) {
    auto it = r.properties.find(k);
    return it != r.properties.end() ? it->second.value : *fallback;
  };
  if (s.polymer) {
    const auto m = as::moduli_from_polymer(get("youngs_modulus", s.c.shell.youngs_modulus),
                                           get("thickness", s.c.shell.thickness), s.nu);
    return {m.chi, m.kb};
  }
  return {get("area_dilatation_modulus", s.c.shell.area_dilatation_modulus),
          get("bending_modulus", s.c.shell.bending_modulus)};
}

void add_groups(const Setting& s, EstimateResult& r) {
  const auto [chi, kb] = moduli_of(s, r);
  const double kb_hat = kb / (chi * s.R0 * s.R0);
  const auto eq = as::polymer_from_moduli(chi, kb, s.nu);
  auto& g = r.groups;
  g["chi_N_per_m"] = chi;
  g["kb_N_m"] = kb;
  g["sqrt_chi_kb_N"] = std::sqrt(chi * kb);
  g["E_h2_N"] = eq.E * eq.h * eq.h;
  g["youngs_modulus_Pa"] = eq.E;
  g["thickness_m"] = eq.h;
  g["kb_hat"] = kb_hat;
  g["PA_hat"] = s.c.fluid.ambient_pressure * s.R0 / chi;
  g["P0_hat"] = s.P0 * s.R0 / chi;
  g["gamma_hat"] = s.c.shell.surface_tension / chi;
  g["youngs_hat"] = s.Y;
  g["buckling_delta_c_15_m"] = s.R0 * as::buckling_delta_c_15(eq.h / s.R0);
  g["reissner_equals_cubic_delta_c_m"] = 2 * s.R0 * as::reissner_range_end(kb_hat, 1.0, s.Y);
  g["delta_over_R0_max"] = s.b.x.empty() ? 0.0 : 0.5 * s.b.x.back() / s.R0;
  g["noise_N"] = s.b.sigma;
  g["noise_source"] = s.b.sigma_source;
}

Setting setting(const DeformationData& data, const model::Case& c) {
  Setting s{c, model::make_model(c), contact_branch(data.delta_c, data.force, data.noise)};
  s.R0 = c.shell.radius;
  s.nu = c.shell.poisson_ratio;
  s.Y = s.m.law.small_strain_youngs();
  s.P0 = c.fluid.ambient_pressure + 2.0 * c.shell.surface_tension / s.R0;
  s.polymer = polymer_form(c);
  s.liquid = c.fluid.kind == model::FluidKind::Liquid;
  return s;
}


} // namespace

void check_estimate_route(const std::string& route, const model::Case& c) {
  const auto& all = estimate_routes();
  if (route != "auto" && std::find(all.begin(), all.end(), route) == all.end()) {
    std::string list = "auto";
    for (const auto& n : all) list += ", " + n;
    throw std::invalid_argument("--route " + route + ": unknown route; allowed: " + list);
  }
  if ((route == "reissner+buckling" || route == "reissner+pogorelov") && !polymer_form(c))
    throw std::invalid_argument("--route " + route + ": needs the polymer form of [shell] (youngs_modulus + thickness; "
                                "the buckling point gives h), and " + (c.source.empty() ? c.name : c.source) +
                                " gives the lipid form (area_dilatation_modulus + bending_modulus); allowed for it: "
                                "auto, reissner, reissner+cubic, cubic");
}

const std::vector<std::string>& estimate_routes() {
  static const std::vector<std::string> r{"reissner", "reissner+buckling", "reissner+pogorelov", "reissner+cubic", "cubic"};
  return r;
}

std::string default_route(const DeformationData& data, const model::Case& c) {
  if (c.fluid.kind == model::FluidKind::Liquid) return "cubic";
  if (!polymer_form(c)) return "reissner+cubic";
  const Branch b = contact_branch(data.delta_c, data.force, data.noise);
  return find_buckling(b) ? "reissner+buckling" : "reissner";
}

EstimateResult estimate(const DeformationData& data, const model::Case& c, const std::string& route) {
  check_estimate_route(route, c);
  const Setting s = setting(data, c);
  EstimateResult r;
  r.route = route == "auto" ? default_route(data, c) : route;
  if (s.b.left_out) r.notes.push_back(std::to_string(s.b.left_out) + " rows before the contact point (Delta_C < 0) left out");
  if (!s.m.symmetric())
    r.notes.push_back("cantilever and substrate are not the same flat wall: the laws are written for the symmetric "
                      "arrangement, Delta = Delta_C / 2 per pole is assumed all the same");
  if (s.b.sigma_source == "scatter")
    r.notes.push_back("force noise from the points' own scatter (third differences): " + num(s.b.sigma) + " N");
  try {
    if (r.route == "reissner") route_reissner(s, r);
    else if (r.route == "reissner+buckling") route_reissner_buckling(s, r);
    else if (r.route == "reissner+pogorelov") route_reissner_pogorelov(s, r);
    else if (r.route == "reissner+cubic") route_cubic(s, r, true);
    else route_cubic(s, r, false);
    r.status = "ok";
    for (const auto& [k, v] : r.properties)
      if (!std::isfinite(v.value) || !(v.value > 0)) {
        r.status = "failed";
        r.reason = k + " came out as " + num(v.value) + ", not a positive number";
      }
  } catch (const Failed& f) {
    r.status = "failed";
    r.reason = f.reason;
  }
  if (!r.ok()) {
    r.properties.clear();
    r.correlation.clear();
    r.correlation_names.clear();
  }
  bool first = true;
  int n = 0, k = 0;
  double rss = 0;
  for (const auto& f : r.fits) {
    r.range_m = first ? f.range_m : std::array<double, 2>{std::min(r.range_m[0], f.range_m[0]), std::max(r.range_m[1], f.range_m[1])};
    first = false;
    if (f.r2) r.r2 = r.r2 ? std::min(*r.r2, *f.r2) : *f.r2;
    if (f.rss_N2) n += f.points, k += f.parameters_fitted, rss += *f.rss_N2;
  }
  // The route's force least squares taken together (the buckling point is not one).
  if (n > k) {
    const FitStatistics st = fit_statistics(n, k, rss, 0.0);
    r.rms_N = st.rms, r.aic = st.aic, r.bic = st.bic;
  }
  r.noise_N = s.b.sigma;
  r.noise_source = s.b.sigma_source;
  if (r.ok()) add_groups(s, r);
  return r;
}

model::Case apply_estimate(model::Case c, const EstimateResult& r) {
  if (!r.ok()) throw std::invalid_argument("estimate (" + r.route + ") failed: " + r.reason);
  for (const auto& [k, v] : r.properties) sim::set_key(c, k, v.value);
  return c;
}

} // namespace afm::analysis

// analysis::fit: checks the request, picks the rows and the start, runs the Levenberg-Marquardt
// fit and assembles the report (docs/fitting.md).
#include "analysis/fit.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/estimate.hpp"
#include "analysis/fit_lm.hpp"
#include "analysis/fit_report.hpp"
#include "model/model.hpp"
#include "sim/case_keys.hpp"

namespace afm::analysis {
namespace {

std::string nm(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g nm", m * 1e9);
  return buf;
}

void check_options(const FitOptions& o) {
  auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  if (o.free.empty()) bad("--free: no key given; allowed: " + sim::key_list());
  if (o.max_iterations < 1 || o.max_iterations > 10000)
    bad("--max-iterations " + std::to_string(o.max_iterations) + ": allowed: 1..10000");
  if (!(o.fd_step > 0 && o.fd_step <= 0.1)) bad("fit: finite-difference step " + std::to_string(o.fd_step) + ": allowed: (0, 0.1]");
  if (o.profile_points < 0 || o.profile_points > 20)
    bad("--profile-points " + std::to_string(o.profile_points) + ": allowed: 0..20");
  if (!(o.spring_constant_uncertainty >= 0 && o.spring_constant_uncertainty < 1))
    bad("fit: spring-constant uncertainty " + std::to_string(o.spring_constant_uncertainty) + ": allowed: [0, 1)");
  if (o.start != "estimate" && o.start != "case") bad("--start " + o.start + ": allowed: estimate, case");
  if (o.curve_points != 0 && (o.curve_points < 2 || o.curve_points > 100000))
    bad("--points " + std::to_string(o.curve_points) + ": allowed: 2..100000");
}

/// The free keys, canonical, checked against the case; overlapping keys (w0 and cantilever.w0) refused.
std::vector<std::string> free_keys(const model::Case& c, const std::vector<std::string>& given) {
  std::vector<std::string> keys;
  for (const std::string& g : given) {
    const std::string k = free_parameter(c, g).key;
    for (const std::string& other : keys) {
      const auto leaf = [](const std::string& s) { return s.substr(s.find('.') == std::string::npos ? 0 : s.find('.') + 1); };
      const bool wall_overlap = leaf(k) == leaf(other) && (k.find('.') == std::string::npos || other.find('.') == std::string::npos);
      if (k == other || wall_overlap)
        throw std::invalid_argument("--free: " + other + " and " + g + " name the same parameter; give it once");
    }
    keys.push_back(k);
  }
  return keys;
}

/// The start: the estimators' values for the free keys they give, the case's for the others.
model::Case start_case(const DeformationData& data, const model::Case& c, const std::vector<std::string>& keys,
                       const FitOptions& o, nlohmann::json& record) {
  model::Case start = c;
  record["source"] = "case";
  if (o.start == "estimate") {
    std::string reason;
    try {
      const EstimateResult e = estimate(data, c, o.route);
      record["route"] = e.route;
      if (e.ok()) {
        nlohmann::json from = nlohmann::json::array();
        for (const std::string& k : keys) {
          const auto it = e.properties.find(k);
          if (it == e.properties.end()) continue;
          try {
            sim::set_key(start, k, it->second.value);
            from.push_back(k);
          } catch (const std::invalid_argument& ex) {
            record["notes"].push_back(std::string("estimate of ") + k + " not used: " + ex.what());
          }
        }
        record["source"] = from.empty() ? "case" : "estimate";
        record["estimated"] = from;
        if (from.empty()) reason = "the route estimates none of the free keys";
      } else {
        reason = e.reason;
      }
    } catch (const std::invalid_argument& ex) {
      if (o.route != "auto") throw; // the route asked for does not fit the case: bad input
      reason = ex.what();
    }
    if (!reason.empty()) record["reason"] = "estimate not used (" + reason + "): the case's values";
  }
  nlohmann::json values = nlohmann::json::object();
  for (const std::string& k : keys) values[k] = sim::get_key(start, k);
  record["values"] = values;
  return start;
}

std::vector<std::vector<double>> correlation_of(const std::vector<std::vector<double>>& C) {
  std::vector<std::vector<double>> r(C.size(), std::vector<double>(C.size()));
  for (std::size_t i = 0; i < C.size(); ++i)
    for (std::size_t j = 0; j < C.size(); ++j) r[i][j] = C[i][j] / std::sqrt(C[i][i] * C[j][j]);
  return r;
}

} // namespace

std::vector<std::string> check_fit_request(const model::Case& c, const FitOptions& o) {
  check_options(o);
  model::make_model(c); // a case the model rejects is bad input
  if (o.start == "estimate" && o.route != "auto") check_estimate_route(o.route, c);
  return free_keys(c, o.free);
}

FitResult fit(const DeformationData& data, const model::Case& c, const FitOptions& o) {
  const std::vector<std::string> keys = check_fit_request(c, o);
  if (data.delta_c.size() != data.force.size() || data.delta_c.empty())
    throw std::invalid_argument("fit: DATA " + data.source + " has no rows");

  FitResult r;
  r.free = keys;
  r.delta_c = data.delta_c;
  r.force = data.force;
  r.fitted_row.assign(data.delta_c.size(), false);
  r.model.assign(data.delta_c.size(), std::nullopt);
  r.notes = data.notes;

  double lo = *std::min_element(data.delta_c.begin(), data.delta_c.end());
  double hi = *std::max_element(data.delta_c.begin(), data.delta_c.end());
  const double from = o.range.from.value_or(-INFINITY), to = o.range.to.value_or(INFINITY);
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < data.delta_c.size(); ++i)
    if (data.delta_c[i] >= from && data.delta_c[i] <= to) rows.push_back(i);
  const std::size_t p = keys.size() + (o.fit_contact ? 1 : 0);
  const std::size_t need = std::max<std::size_t>(5, p + 3);
  if (rows.empty())
    throw std::invalid_argument("--range: no row of " + data.source + " lies in [" +
                                (std::isfinite(from) ? nm(from) : "...") + ", " + (std::isfinite(to) ? nm(to) : "...") +
                                "]; the data span Delta_C = " + nm(lo) + " .. " + nm(hi));
  auto count_check = [&](std::size_t n, const std::string& what) {
    if (n < need)
      throw std::invalid_argument("fit: " + std::to_string(n) + " rows " + what + "; " + std::to_string(p) +
                                  " parameters need at least " + std::to_string(need));
  };
  count_check(rows.size(), "in the range");
  if (std::none_of(rows.begin(), rows.end(), [&](std::size_t i) { return data.delta_c[i] > 0; }))
    throw std::invalid_argument("--range: no row after the contact point (Delta_C > 0) in the range");

  model::Case start = start_case(data, c, keys, o, r.start);
  if (o.curve_points > 0) start.run.points = o.curve_points;
  std::vector<FreeParameter> params;
  for (const std::string& k : keys) params.push_back(free_parameter(start, k));
  double top = 0;
  for (std::size_t i : rows) top = std::max(top, std::abs(data.delta_c[i]));

  int iteration = 0;
  double best_rms = NAN;
  const CurveFn inner = o.source.simulate ? o.source.simulate : [](const model::Case& cs) { return sim::simulate(cs); };
  const CurveFn counted = [&](const model::Case& cs) {
    ++r.curves;
    sim::SimulatedCurve s = inner(cs);
    if (o.progress) o.progress(r.curves, iteration, best_rms);
    return s;
  };
  const DerivativeFn derivatives = o.source.derivatives ? o.source.derivatives : finite_difference_derivatives(counted, o.fd_step);
  std::vector<double> d, f;
  for (std::size_t i : rows) d.push_back(data.delta_c[i]), f.push_back(data.force[i]);
  detail::FitProblem problem(start, params, o.fit_contact, top, d, f, counted, derivatives);

  std::vector<double> x0;
  for (std::size_t k = 0; k < params.size(); ++k) x0.push_back(to_internal(params[k], sim::get_key(start, keys[k])));
  if (o.fit_contact) x0.push_back(0.0);
  r.fitted = start;
  for (std::size_t k = 0; k < keys.size(); ++k) r.values.push_back({keys[k], sim::get_key(start, keys[k]), sim::get_key(start, keys[k]), {}});
  if (o.fit_contact) r.values.push_back({"contact_offset_m", 0.0, 0.0, {}});

  std::string why;
  const sim::SimulatedCurve* s0 = problem.curve(x0, why);
  if (!s0) {
    r.reason = "the start curve failed: " + why;
    for (std::size_t i : rows) r.fitted_row[i] = true;
    return r;
  }
  // Rows before the contact point: fitted against the approach where the start curve has one.
  std::vector<bool> keep(rows.size(), true);
  std::size_t dropped = 0;
  for (std::size_t j = 0; j < rows.size(); ++j)
    if (d[j] < 0 && !s0->force_at(d[j])) keep[j] = false, ++dropped;
  if (dropped) {
    r.notes.push_back(std::to_string(dropped) + " rows before the contact point (Delta_C < 0) left out: the model's "
                      "curve has no approach branch there");
    problem.keep_rows(keep);
    count_check(problem.rows(), "in the range after leaving out those before the contact point");
  }
  for (std::size_t j = 0; j < rows.size(); ++j) r.fitted_row[rows[j]] = keep[j];

  const detail::LmOutcome lm = detail::levenberg_marquardt(problem, x0, o.max_iterations, [&](int it, double rms) {
    iteration = it;
    best_rms = rms;
  }, o.stall_rss);
  r.status = lm.status;
  r.reason = lm.reason;
  r.iterations = lm.iterations;
  r.failed_curves = lm.failed_curves;
  if (lm.F.empty()) return r;

  const std::vector<double> kv = problem.key_values(lm.x);
  for (std::size_t k = 0; k < keys.size(); ++k) {
    r.values[k].value = kv[k];
    sim::set_key(r.fitted, keys[k], kv[k]);
  }
  if (o.fit_contact) r.values.back().value = problem.contact_offset(lm.x);
  std::vector<double> residual(lm.F.size());
  for (std::size_t i = 0; i < lm.F.size(); ++i) residual[i] = lm.F[i] - problem.force()[i];
  const auto cov = detail::internal_covariance(lm.J, residual);
  if (!cov.empty()) {
    for (std::size_t k = 0; k < keys.size(); ++k)
      r.values[k].stderr_ = std::abs(value_per_internal(params[k], lm.x[k])) * std::sqrt(cov[k][k]);
    if (o.fit_contact) r.values.back().stderr_ = top * std::sqrt(cov[p - 1][p - 1]);
    r.correlation = correlation_of(cov);
  } else {
    r.notes.push_back("J^T J is singular: the free parameters are not determined separately (no standard errors)");
  }
  r.stats = fit_statistics(problem.force(), lm.F, static_cast<int>(p));
  r.noise_N = data.noise ? *data.noise : std::sqrt(r.stats.s2);
  r.noise_source = data.noise ? "baseline" : "residual";
  lo = INFINITY, hi = -INFINITY;
  for (double x : problem.delta_c()) lo = std::min(lo, x), hi = std::max(hi, x);
  r.range_m = {lo, hi};
  if (const sim::SimulatedCurve* s = problem.curve(lm.x, why)) {
    const double d0 = problem.contact_offset(lm.x);
    for (std::size_t i = 0; i < data.delta_c.size(); ++i)
      if (data.delta_c[i] + d0 <= s->monotone_end_m()) r.model[i] = detail::model_force_at(*s, data.delta_c[i] + d0);
  }
  if (r.status != "failed" && !cov.empty()) {
    r.profile = detail::profile_weakest_direction(problem, lm, cov, o.profile_points);
    r.spring_constant = detail::spring_constant_effect(problem, lm, data, o.spring_constant_uncertainty);
  }
  return r;
}

} // namespace afm::analysis

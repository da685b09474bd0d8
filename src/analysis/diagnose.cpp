// The gap diagnosis (analysis/diagnose.hpp, docs/diagnosis.md): base fits, the change point,
// every candidate effect refitted, the ranking and the verdict.
#include "analysis/diagnose.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <gsl/gsl_cdf.h>

#include "model/effects.hpp"
#include "model/measurement_effects.hpp"
#include "sim/case_keys.hpp"

namespace afm::analysis {
namespace {

/// Curves of the physical model, cached by every key value and the run's reach, with the
/// case's measurement effects applied on top: a measurement parameter costs no new solve. A
/// curve without an approach branch gets F = 0 before contact (no force before the walls touch).
class MeasuredCurves {
public:
  explicit MeasuredCurves(CurveFn inner) : inner_(std::move(inner)) {}

  sim::SimulatedCurve operator()(const model::Case& c) {
    model::Case raw = c;
    raw.effects.measurement = {};
    std::vector<double> sig{raw.run.max_deformation, double(raw.run.points)};
    for (const sim::CaseKey& k : sim::case_keys())
      if (sim::key_applies(raw, k.name)) sig.push_back(sim::get_key(raw, k.name));
    std::shared_ptr<const sim::SimulatedCurve> hit;
    for (const auto& [s, curve] : cache_)
      if (s == sig) hit = curve;
    if (!hit) {
      hit = std::make_shared<const sim::SimulatedCurve>(inner_(raw));
      cache_.emplace_back(sig, hit);
      if (cache_.size() > 12) cache_.erase(cache_.begin());
    }
    sim::SimulatedCurve s = *hit;
    if (s.approach_delta_c_m.empty() && !s.delta_c_m.empty()) {
      const double first = s.delta_c_m.front(), reach = std::max(c.run.max_deformation, 1e-9);
      for (int i = 0; i < 8; ++i) {
        s.approach_delta_c_m.push_back(first - reach * (8 - i) / 8.0);
        s.approach_force_N.push_back(s.force_N.front());
      }
    }
    const model::MeasurementEffects& me = c.effects.measurement;
    if (me.any()) {
      model::apply_measurement(me, s.delta_c_m, s.force_N);
      model::apply_measurement(me, s.approach_delta_c_m, s.approach_force_N);
      if (s.buckling_delta_c_m && s.buckling_force_N) {
        const model::MeasuredPoint p = model::measure(me, *s.buckling_delta_c_m, *s.buckling_force_N);
        s.buckling_delta_c_m = p.delta, s.buckling_force_N = p.force;
      }
    }
    return s;
  }

private:
  CurveFn inner_;
  std::vector<std::pair<std::vector<double>, std::shared_ptr<const sim::SimulatedCurve>>> cache_;
};

std::optional<double> model_at(const sim::SimulatedCurve& s, double x) {
  if (const auto f = s.force_at(x)) return f;
  double first = s.delta_c_m.empty() ? 0.0 : s.delta_c_m.front();
  if (!s.approach_delta_c_m.empty()) first = std::min(first, s.approach_delta_c_m.front());
  if (x < first) return s.force_at(first);
  return std::nullopt;
}

struct Candidate {
  std::string effect, kind;
  std::vector<std::pair<std::string, double>> start; ///< keys switched on at these values
  bool contact = false;                               ///< the fit's own contact shift
  std::string skip;
};

const char* kind_name(model::EffectKind k) {
  switch (k) {
  case model::EffectKind::Physical: return "physical";
  case model::EffectKind::Measurement: return "measurement";
  case model::EffectKind::Core: return "core";
  }
  return "";
}

/// Where each candidate starts: measurement effects at a small value scaled by the data;
/// physical effects at a middle of their range; core parameters at the case's value.
std::vector<Candidate> candidates(const model::Case& c, const DiagnoseOptions& o, double dmax, double fmax) {
  std::vector<Candidate> out;
  for (const model::Effect& e : model::effect_library()) {
    Candidate k{std::string(e.name), kind_name(e.kind), {}, false, ""};
    if (std::find(o.exclude.begin(), o.exclude.end(), k.effect) != o.exclude.end()) continue;
    if (e.kind != model::EffectKind::Measurement && !o.physical) {
      k.skip = "physical and core candidates switched off";
      out.push_back(k);
      continue;
    }
    if (k.effect == "contact_offset") k.contact = true;
    else if (k.effect == "cantilever_compliance") k.start = {{"cantilever_stiffness", 50 * fmax / dmax}};
    else if (k.effect == "force_baseline") k.start = {{"force_offset", 1e-3 * fmax}, {"force_tilt", 1e-3 * fmax / dmax}};
    else if (k.effect == "sensitivity_scale") k.start = {{"sensitivity_scale", 1.0}};
    else if (k.effect == "gas_leakage") k.start = {{"polytropic_exponent", 0.5}};
    else if (k.effect == "prestress") k.start = {{"prestretch", 1.01}};
    else if (k.effect == "drainage") k.start = {{"drainage_compliance", 1e-22}};
    else if (k.effect == "plastic_bending") k.start = {{"yield_stress", 5e7}};
    else {
      for (const model::EffectParameter& p : e.parameters) {
        const std::string key(p.key);
        try {
          if (sim::key_applies(c, key) && sim::get_key(c, key) > 0) {
            k.start.push_back({key, sim::get_key(c, key)});
            if (e.alternatives) break;
          }
        } catch (const std::invalid_argument&) {
        }
      }
      if (k.start.empty()) k.skip = "no parameter of it applies to this case";
    }
    out.push_back(k);
  }
  return out;
}

double rms_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return v.empty() ? 0.0 : std::sqrt(s / v.size());
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

/// Plausibility of a fitted effect parameter against the library's physical range, or a
/// data-scaled bar where the library leaves the range to the case.
bool plausible(const std::string& key, double v, double dmax, double fmax) {
  if (key == "contact_offset") return std::abs(v) <= 0.1 * dmax;
  if (key == "force_offset") return std::abs(v) <= 0.1 * fmax;
  if (key == "force_tilt") return std::abs(v) * dmax <= 0.1 * fmax;
  for (const model::Effect& e : model::effect_library())
    for (const model::EffectParameter& p : e.parameters)
      if (p.key == key && e.kind != model::EffectKind::Core) return v >= p.lo && v <= p.hi;
  return true;
}

} // namespace

std::vector<std::string> default_free_keys(const model::Case& c) {
  if (c.shell.area_dilatation_modulus) return {"area_dilatation_modulus", "bending_modulus"};
  return {"youngs_modulus"};
}

Diagnosis diagnose(const DeformationData& data, const model::Case& c0, const DiagnoseOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  Diagnosis d;
  auto say = [&](const std::string& s) {
    if (o.progress) o.progress(s);
  };
  const std::vector<std::string> base_keys = o.free.empty() ? default_free_keys(c0) : o.free;
  if (!(o.trusted_fraction > 0 && o.trusted_fraction <= 1))
    throw std::invalid_argument("--trusted " + std::to_string(o.trusted_fraction) + ": allowed: (0, 1]");
  if (o.noise && !(*o.noise > 0 && std::isfinite(*o.noise)))
    throw std::invalid_argument("--noise " + std::to_string(*o.noise) + ": allowed: a force > 0");
  for (const std::string& k : base_keys) free_parameter(c0, k); // throws naming the key

  model::Case c = c0;
  c.run.points = o.curve_points;
  auto measured = std::make_shared<MeasuredCurves>(o.source.simulate ? o.source.simulate
                                                                      : CurveFn([](const model::Case& x) { return sim::simulate(x); }));
  CurveSource source;
  source.simulate = [measured](const model::Case& x) { return (*measured)(x); };
  source.derivatives = o.source.derivatives;

  double dmax = 0, fmax = 0;
  std::vector<double> baseline;
  for (std::size_t i = 0; i < data.delta_c.size(); ++i) {
    dmax = std::max(dmax, data.delta_c[i]);
    fmax = std::max(fmax, std::abs(data.force[i]));
    if (data.delta_c[i] < 0) baseline.push_back(data.force[i]);
  }
  if (!(dmax > 0)) throw std::invalid_argument(data.source + ": no row after the contact point (Delta_C > 0)");

  if (o.noise) d.noise_N = *o.noise, d.noise_source = "--noise";
  else if (data.noise) d.noise_N = *data.noise, d.noise_source = "baseline (import)";

  // 1. where: the base fit on the trusted part, its prediction of the rest.
  FitOptions fo;
  fo.free = base_keys;
  fo.fit_contact = false;
  fo.curve_points = o.curve_points;
  fo.max_iterations = o.max_iterations;
  fo.profile_points = 0;
  fo.source = source;
  double trusted_to = o.trusted_fraction * dmax;
  {
    model::Case probe = c;
    probe.run.max_deformation = 1.1 * dmax;
    const sim::SimulatedCurve s = (*measured)(probe);
    if (s.buckling_delta_c_m && *s.buckling_delta_c_m > 0 && *s.buckling_delta_c_m < trusted_to / 0.9) {
      trusted_to = 0.9 * *s.buckling_delta_c_m;
      d.notes.push_back("trusted part ends before the case's first buckle");
    }
  }
  fo.range.from = 0.0;
  fo.range.to = trusted_to;
  say("base fit on the trusted part (Delta_C <= " + std::to_string(trusted_to * 1e9) + " nm)");
  d.trusted = fit(data, c, fo);
  if (d.trusted.stats.n == 0) {
    d.reason = "the base fit on the trusted part failed: " + d.trusted.reason;
    return d;
  }
  model::Case pred = d.trusted.fitted;
  pred.run.max_deformation = 1.1 * dmax;
  sim::SimulatedCurve prediction;
  try {
    prediction = (*measured)(pred);
  } catch (const std::exception& e) {
    d.notes.push_back(std::string("the prediction curve failed: ") + e.what());
  }

  // 2. the base model over the whole curve: the reference of the comparison.
  FitOptions fb = fo;
  fb.range = {};
  fb.start = "case";
  say("base fit over the whole curve");
  d.base = fit(data, d.trusted.fitted, fb);
  if (d.base.stats.n == 0) {
    d.reason = "the base fit over the whole curve failed: " + d.base.reason;
    return d;
  }
  // (Delta_C, residual) of a fit's rows, those in contact alone or all it fitted
  auto residuals_of = [&](const FitResult& f, bool contact_only, std::vector<double>& x, std::vector<double>& r) {
    for (std::size_t i = 0; i < data.delta_c.size(); ++i)
      if ((!contact_only || data.delta_c[i] >= 0) && f.fitted_row[i] && f.model[i])
        x.push_back(data.delta_c[i]), r.push_back(data.force[i] - *f.model[i]);
  };
  if (d.noise_source.empty()) {
    std::vector<double> xr, rr;
    residuals_of(d.base, true, xr, rr);
    const NoiseEstimate ne = pooled_noise(baseline, xr, rr);
    if (ne.sigma) {
      d.noise_N = *ne.sigma;
      d.noise_source = "pooled: " + std::to_string(ne.baseline_terms) + " first differences before contact, " +
                       std::to_string(ne.residual_terms) + " base-fit residuals against their neighbours" +
                       (ne.clipped ? ", " + std::to_string(ne.clipped) + " terms above 4 sigma left out" : "");
    } else {
      d.noise_N = d.base.stats.rms;
      d.noise_source = "rms of the base fit (too few rows for a pooled estimate)";
    }
  }
  const double s2 = d.noise_N * d.noise_N;
  auto structure_left = [&](const FitResult& f) {
    std::vector<double> x, r;
    residuals_of(f, false, x, r);
    return lack_of_fit(x, r, d.noise_N).p;
  };
  d.base_lack_of_fit_p = structure_left(d.base);
  const int n = d.base.stats.n;
  d.base_chi2_dof = d.base.stats.rss / s2 / std::max(1, n - d.base.stats.k);

  // the change point of the trusted fit's prediction residual
  std::vector<double> xs, zs;
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < data.delta_c.size(); ++i) {
    if (data.delta_c[i] < 0 || prediction.delta_c_m.empty()) continue;
    const auto f = model_at(prediction, data.delta_c[i]);
    if (!f) continue;
    xs.push_back(data.delta_c[i]), zs.push_back((data.force[i] - *f) / d.noise_N), rows.push_back(i);
  }
  d.change = hinge_change_point(xs, zs);
  d.gap_range_m = d.change.found ? std::array<double, 2>{d.change.onset, dmax} : std::array<double, 2>{0.0, dmax};
  if (d.change.found && !prediction.delta_c_m.empty()) {
    const double x = d.change.onset;
    if (prediction.buckling_delta_c_m && x >= *prediction.buckling_delta_c_m) d.regime = "post-buckling";
    else {
      auto slope = [&](double a, double b) {
        const auto fa = model_at(prediction, a), fb2 = model_at(prediction, b);
        return fa && fb2 ? (*fb2 - *fa) / (b - a) : NAN;
      };
      const double s0 = slope(0.0, 0.1 * dmax), s1 = slope(std::max(0.0, x - 0.05 * dmax), x + 0.05 * dmax);
      d.regime = s1 > 1.5 * s0 ? "pressure-dominated" : "Reissner";
    }
    d.region = "not determined (the shell's state at the onset is not read yet)";
  } else {
    d.regime = "none";
    d.region = "none";
  }
  auto in_gap = [&](std::size_t i) { return data.delta_c[i] >= d.gap_range_m[0] && data.delta_c[i] <= d.gap_range_m[1]; };
  auto gap_residual = [&](const std::vector<std::optional<double>>& model) {
    std::vector<double> r;
    for (std::size_t i = 0; i < data.delta_c.size(); ++i)
      if (in_gap(i) && model[i]) r.push_back(data.force[i] - *model[i]);
    return r;
  };
  const std::vector<double> before = gap_residual(d.base.model);

  // 3. which: every candidate over the whole curve.
  const std::vector<Candidate> cands = candidates(d.base.fitted, o, dmax, fmax);
  int fitted = 0;
  for (const Candidate& k : cands) {
    CandidateResult r;
    r.effect = k.effect, r.kind = k.kind;
    r.rms_before_N = rms_of(before), r.max_before_N = max_abs(before);
    if (!k.skip.empty()) {
      r.reason = k.skip;
      d.ranking.push_back(r);
      continue;
    }
    model::Case ck = d.base.fitted;
    FitOptions fk = fb;
    fk.fit_contact = k.contact;
    try {
      for (const auto& [key, v] : k.start) {
        sim::find_key(key);
        sim::set_key(ck, key, v);
        fk.free.push_back(key);
        r.keys.push_back(key);
      }
      if (k.contact) r.keys.push_back("contact_offset");
    } catch (const std::invalid_argument& e) {
      r.reason = std::string("not available: ") + e.what();
      d.ranking.push_back(r);
      continue;
    }
    say("candidate " + k.effect);
    FitResult fr;
    try {
      fr = fit(data, ck, fk);
    } catch (const std::invalid_argument& e) {
      r.status = "failed", r.reason = e.what();
      d.ranking.push_back(r);
      continue;
    }
    r.status = fr.status, r.reason = fr.reason;
    if (fr.stats.n == 0) {
      d.ranking.push_back(r);
      continue;
    }
    ++fitted;
    if (fr.stats.n != n) d.notes.push_back(k.effect + ": " + std::to_string(fr.stats.n) + " rows, the base fit " + std::to_string(n));
    r.delta_aic = fr.stats.aic - d.base.stats.aic;
    r.delta_bic = fr.stats.bic - d.base.stats.bic;
    const int pk = fr.stats.k - d.base.stats.k;
    r.lrt = (d.base.stats.rss - fr.stats.rss) / s2;
    r.lrt_p = r.lrt > 0 ? gsl_cdf_chisq_Q(r.lrt, std::max(pk, 1)) : 1.0;
    r.chi2_dof = fr.stats.rss / s2 / std::max(1, fr.stats.n - fr.stats.k);
    r.lack_of_fit_p = structure_left(fr);
    const std::vector<double> after = gap_residual(fr.model);
    r.rms_after_N = rms_of(after), r.max_after_N = max_abs(after);
    r.model = fr.model;
    const std::size_t nb = base_keys.size();
    for (std::size_t j = nb; j < fr.values.size(); ++j) {
      const FitValue& v = fr.values[j];
      const std::string key = v.name == "contact_offset_m" ? "contact_offset" : v.name;
      const double value = v.name == "contact_offset_m" ? -v.value : v.value; // Delta_meas = Delta_C + offset
      const bool ok = plausible(key, value, dmax, fmax);
      r.plausible = r.plausible && ok;
      r.parameters[key] = {{"value", value}, {"stderr", v.stderr_ ? nlohmann::json(*v.stderr_) : nlohmann::json(nullptr)},
                           {"plausible", ok}};
      if (fr.correlation.empty()) {
        r.separable = false, r.confounded_with = "the base keys (J^T J singular)";
        continue;
      }
      for (std::size_t b = 0; b < nb; ++b)
        if (std::abs(fr.correlation[j][b]) > 0.95) r.separable = false, r.confounded_with = base_keys[b];
    }
    d.ranking.push_back(r);
  }
  std::stable_sort(d.ranking.begin(), d.ranking.end(), [](const CandidateResult& a, const CandidateResult& b) {
    const bool ua = a.status == "converged" || a.status == "not-converged";
    const bool ub = b.status == "converged" || b.status == "not-converged";
    if (ua != ub) return ua;
    return ua && a.delta_aic < b.delta_aic;
  });

  // 4. verdict
  const double alpha = 0.01 / std::max(fitted, 1);
  const CandidateResult* best = nullptr;
  for (const CandidateResult& r : d.ranking)
    if ((r.status == "converged" || r.status == "not-converged") && r.lrt_p < alpha && r.plausible) {
      best = &r;
      break;
    }
  constexpr double kFloor = 1.69;    // chi^2/dof of a residual within 1.3x the noise floor
  constexpr double kStructure = 0.01; // lack-of-fit p below which a smooth discrepancy is left
  char buf[360];
  if (!best) {
    if (d.base_chi2_dof <= kFloor && d.base_lack_of_fit_p >= kStructure) {
      d.verdict = "none";
      std::snprintf(buf, sizeof buf, "the base model fits to the noise floor (chi^2/dof = %.2f, no smooth "
                    "discrepancy left: lack-of-fit p = %.2g) and no candidate improves it significantly (LRT p < %.2g)",
                    d.base_chi2_dof, d.base_lack_of_fit_p, alpha);
    } else {
      d.verdict = "unexplained";
      std::snprintf(buf, sizeof buf, "the base fit leaves chi^2/dof = %.2f (lack-of-fit p = %.2g) and no plausible "
                    "candidate improves it significantly", d.base_chi2_dof, d.base_lack_of_fit_p);
    }
  } else if (best->chi2_dof <= kFloor && best->lack_of_fit_p >= kStructure) {
    d.verdict = best->effect;
    std::snprintf(buf, sizeof buf, "%s brings chi^2/dof from %.2f to %.2f (LRT p = %.2g, delta AIC = %.1f) and leaves "
                  "no smooth discrepancy (lack-of-fit p = %.2g)%s",
                  best->effect.c_str(), d.base_chi2_dof, best->chi2_dof, best->lrt_p, best->delta_aic, best->lack_of_fit_p,
                  best->separable ? "" : "; not separable from the base parameters on this curve");
  } else {
    d.verdict = "unexplained";
    if (best->chi2_dof > kFloor)
      std::snprintf(buf, sizeof buf, "the best candidate (%s) leaves chi^2/dof = %.2f, above 1.69 (1.3x the noise floor)",
                    best->effect.c_str(), best->chi2_dof);
    else
      std::snprintf(buf, sizeof buf, "the best candidate (%s) reaches chi^2/dof = %.2f but leaves a smooth discrepancy "
                    "(lack-of-fit p = %.2g < %.2g): it does not explain the gap", best->effect.c_str(), best->chi2_dof,
                    best->lack_of_fit_p, kStructure);
  }
  d.verdict_reason = buf;
  // candidates that fit equally well as the top one
  if (best)
    for (CandidateResult& r : d.ranking)
      if (&r != best && r.status != "skipped" && r.status != "failed" && std::abs(r.lrt - best->lrt) < 2.0 && r.lrt_p < alpha) {
        r.confounded_with = best->effect;
        d.notes.push_back(r.effect + " fits as well as " + best->effect + " (chi^2 within 2): not separable on this curve");
      }
  // what a "none" (or a named effect) cannot exclude: candidates the base keys absorb here
  for (const CandidateResult& r : d.ranking)
    if ((r.status == "converged" || r.status == "not-converged") && !r.separable && r.effect != d.verdict)
      d.absorbed_by_base.push_back(r.effect);
  if (!d.absorbed_by_base.empty()) {
    std::string list;
    for (const std::string& e : d.absorbed_by_base) list += (list.empty() ? "" : ", ") + e;
    d.notes.push_back("not excluded by this verdict: " + list + " (their parameters correlate with the base keys at "
                      "|rho| > 0.95 on this curve, so the fitted base values would carry them)");
  }
  d.status = "ok";
  d.reason = d.base.reason;
  d.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return d;
}

} // namespace afm::analysis

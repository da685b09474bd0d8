// The gap diagnosis (analysis/diagnose.hpp, docs/diagnosis.md): base fits, the change point,
// every candidate effect refitted, the ranking and the verdict.
#include "analysis/diagnose.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <gsl/gsl_cdf.h>

#include "analysis/fit_problem.hpp"
#include "model/effects.hpp"
#include "model/measurement_effects.hpp"
#include "sim/case_keys.hpp"

namespace afm::analysis {
namespace {

/// Curves of the physical model, cached by every key value and the run's reach, with the
/// case's measurement effects applied on top: a measurement parameter costs no new solve. A
/// curve without an approach branch gets F = 0 before contact (no force before the walls touch).
/// Safe to call from the candidates' threads: the cache is locked, the solves are not (two
/// threads asking for the same new curve both solve it, and get the same curve).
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
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (const auto& [s, curve] : cache_)
        if (s == sig) hit = curve;
    }
    if (!hit) {
      hit = std::make_shared<const sim::SimulatedCurve>(inner_(raw));
      std::lock_guard<std::mutex> lock(mutex_);
      if (trace_) trace_curve_of(raw, sig, *hit);
      cache_.emplace_back(sig, hit);
      if (cache_.size() > 24) cache_.erase(cache_.begin());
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
  /// AFM_TRACE_CURVES=1: one line on stderr per new curve (solves, seconds, its end, the keys
  /// that differ from the first curve's), to see where a diagnosis spends its time.
  void trace_curve_of(const model::Case& raw, const std::vector<double>& sig, const sim::SimulatedCurve& s) {
    if (first_sig_.empty()) first_sig_ = sig;
    std::string keys;
    std::size_t i = 2;
    for (const sim::CaseKey& k : sim::case_keys()) {
      if (!sim::key_applies(raw, k.name)) continue;
      if (i < sig.size() && (i >= first_sig_.size() || sig[i] != first_sig_[i])) {
        char b[96];
        std::snprintf(b, sizeof b, " %s=%.6g", k.name.c_str(), sig[i]);
        keys += b;
      }
      ++i;
    }
    std::fprintf(stderr, "[curve %zu] %d solves (%d failed), %.2f s, %s%s;%s\n", ++traced_, s.curve.solves,
                 s.curve.failed_solves, s.seconds, s.complete ? "complete" : "stopped: ", s.complete ? "" : s.reason.c_str(),
                 keys.c_str());
  }

  CurveFn inner_;
  bool trace_ = std::getenv("AFM_TRACE_CURVES") != nullptr;
  std::vector<double> first_sig_;
  std::size_t traced_ = 0;
  std::mutex mutex_;
  std::vector<std::pair<std::vector<double>, std::shared_ptr<const sim::SimulatedCurve>>> cache_;
};

std::optional<double> model_at(const sim::SimulatedCurve& s, double x) {
  if (const auto f = s.force_at(x)) return f;
  double first = s.delta_c_m.empty() ? 0.0 : s.delta_c_m.front();
  if (!s.approach_delta_c_m.empty()) first = std::min(first, s.approach_delta_c_m.front());
  if (x < first) return s.force_at(first);
  return std::nullopt;
}

/// The budget of one trial curve of a candidate's fit, in equilibrium solves: this many times
/// the case's own curve (the probe), and never less than the floor. Solves, not seconds, so that
/// the verdict does not depend on the machine's load.
constexpr int kCandidateCurveSolveFactor = 10, kCandidateCurveFloorSolves = 400;
/// A wall-time bound behind it, for a trial curve whose single solves grind (KINSOL line-search
/// failures at tiny steps): this many probe curves, at least the floor [s]. It is meant never to
/// decide on a curve the solve bound lets through.
constexpr double kCandidateCurveWallFactor = 60.0, kCandidateCurveFloorSeconds = 120.0;

struct Candidate {
  std::string effect, kind;
  std::vector<std::pair<std::string, double>> start; ///< keys switched on at these values
  bool contact = false;                               ///< the fit's own contact shift
  std::string skip;
  /// Values of its one key tried before the fit, across the library's physical range: the fit
  /// starts from the one with the smallest sum of squares (with the base keys at the base fit).
  /// A physical effect's chi^2 is far from quadratic over its range (a prestress of 0.3 % on a
  /// polymer shell is a 55-sigma change), and from a single start the LM stalls on the way.
  /// Ordered from the weakest effect to the strongest (the scan stops where the fit turns worse).
  std::vector<double> scan;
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
    Candidate k{std::string(e.name), kind_name(e.kind), {}, false, "", {}};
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
    else if (k.effect == "gas_leakage") {
      // the exponent free below the case's own: an isobaric gas (0) or a liquid has none to lose
      const double nominal = sim::key_applies(c, "polytropic_exponent") ? sim::get_key(c, "polytropic_exponent") : 0.0;
      if (nominal > 0) k.start = {{"polytropic_exponent", 0.5 * nominal}};
      else k.skip = "no gas to leak: the case's gas is isobaric already (polytropic_exponent = 0) or its core is liquid";
    }
    else if (k.effect == "prestress") {
      // the strain whose Laplace tension T0 = 2 chi e (chi: the 2-d stretch modulus) is a tenth of
      // the data's force per deformation over 2 pi: a pre-tension that stiffens the start by ~10 %
      const double chi = detail::natural_scale(c, "area_dilatation_modulus");
      const double e = std::clamp(0.1 * fmax / dmax / (2 * M_PI) / (2 * chi), 1e-7, 0.01);
      k.start = {{"prestretch", 1 + e}};
      for (int j = 0; j <= 6; ++j) k.scan.push_back(1 + e * std::pow(10.0, 0.5 * j)); // steps of sqrt(10)
      while (!k.scan.empty() && k.scan.back() > 1.05) k.scan.pop_back(); // the library's range
    } else if (k.effect == "drainage") {
      // a tenth of the shell's own volume compliance pi R0^4 / chi (docs/effects.md)
      const double own = M_PI * std::pow(c.shell.radius, 4) / detail::natural_scale(c, "area_dilatation_modulus");
      k.start = {{"drainage_compliance", 0.1 * own}};
      k.scan = {0.1 * own, 0.3 * own, own, 3 * own, 10 * own};
    } else if (k.effect == "plastic_bending") {
      k.start = {{"yield_stress", 5e7}};
      k.scan = {2.5e8, 1e8, 5e7, 2.5e7, 1e7}; // weakest first: a lower yield stress is a stronger effect
    }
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

struct Verdict {
  std::string verdict, reason;
  int best = -1;      ///< index into the ranking of the effect named, or -1
  double alpha = 0;   ///< the significance level used: 0.01 / the fitted candidates counted
};

/// The verdict from the ranking (best first) with `left_out` (an effect name, or "") removed
/// from the library: the first plausible candidate significant at the Bonferroni level 0.01 / m
/// over the m fitted candidates, named when it brings the residual to the noise floor.
Verdict decide_verdict(const std::vector<CandidateResult>& ranking, double base_chi2_dof, double base_lack_of_fit_p,
                       const std::string& left_out = "") {
  int fitted = 0;
  for (const CandidateResult& r : ranking) fitted += r.fitted && r.effect != left_out;
  Verdict v;
  const double alpha = v.alpha = 0.01 / std::max(fitted, 1);
  for (std::size_t i = 0; i < ranking.size(); ++i) {
    const CandidateResult& r = ranking[i];
    if (r.effect != left_out && (r.status == "converged" || r.status == "not-converged") && r.lrt_p < alpha && r.plausible) {
      v.best = static_cast<int>(i);
      break;
    }
  }
  constexpr double kFloor = 1.69;    // chi^2/dof of a residual within 1.3x the noise floor
  constexpr double kStructure = 0.01; // lack-of-fit p below which a smooth discrepancy is left
  char buf[360];
  const CandidateResult* best = v.best >= 0 ? &ranking[v.best] : nullptr;
  if (!best) {
    v.best = -1;
    if (base_chi2_dof <= kFloor && base_lack_of_fit_p >= kStructure) {
      v.verdict = "none";
      std::snprintf(buf, sizeof buf, "the base model fits to the noise floor (chi^2/dof = %.2f, no smooth "
                    "discrepancy left: lack-of-fit p = %.2g) and no candidate improves it significantly (LRT p < %.2g)",
                    base_chi2_dof, base_lack_of_fit_p, alpha);
    } else {
      v.verdict = "unexplained";
      std::snprintf(buf, sizeof buf, "the base fit leaves chi^2/dof = %.2f (lack-of-fit p = %.2g) and no plausible "
                    "candidate improves it significantly", base_chi2_dof, base_lack_of_fit_p);
    }
  } else if (best->chi2_dof <= kFloor && best->lack_of_fit_p >= kStructure) {
    v.verdict = best->effect;
    std::snprintf(buf, sizeof buf, "%s brings chi^2/dof from %.2f to %.2f (LRT p = %.2g, delta AIC = %.1f) and leaves "
                  "no smooth discrepancy (lack-of-fit p = %.2g)%s",
                  best->effect.c_str(), base_chi2_dof, best->chi2_dof, best->lrt_p, best->delta_aic, best->lack_of_fit_p,
                  best->separable ? "" : "; not separable from the base parameters on this curve");
  } else {
    v.verdict = "unexplained";
    if (best->chi2_dof > kFloor)
      std::snprintf(buf, sizeof buf, "the best candidate (%s) leaves chi^2/dof = %.2f, above 1.69 (1.3x the noise floor)",
                    best->effect.c_str(), best->chi2_dof);
    else
      std::snprintf(buf, sizeof buf, "the best candidate (%s) reaches chi^2/dof = %.2f but leaves a smooth discrepancy "
                    "(lack-of-fit p = %.2g < %.2g): it does not explain the gap", best->effect.c_str(), best->chi2_dof,
                    best->lack_of_fit_p, kStructure);
  }
  v.reason = buf;
  return v;
}

} // namespace

std::vector<std::string> default_free_keys(const model::Case& c) {
  if (c.shell.area_dilatation_modulus) return {"area_dilatation_modulus", "bending_modulus"};
  return {"youngs_modulus"};
}

Diagnosis diagnose(const DeformationData& data, const model::Case& c0, const DiagnoseOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  Diagnosis d;
  std::mutex say_mutex;
  auto say = [&](const std::string& s) {
    std::lock_guard<std::mutex> lock(say_mutex);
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
  double probe_seconds = 0;
  int probe_solves = 0;
  {
    model::Case probe = c;
    probe.run.max_deformation = 1.1 * dmax;
    const auto tp = std::chrono::steady_clock::now();
    const sim::SimulatedCurve s = (*measured)(probe);
    probe_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tp).count();
    probe_solves = s.curve.solves;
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
  std::vector<double> xs, rs;
  for (std::size_t i = 0; i < data.delta_c.size(); ++i) {
    if (data.delta_c[i] < 0 || prediction.delta_c_m.empty()) continue;
    const auto f = model_at(prediction, data.delta_c[i]);
    if (!f) continue;
    xs.push_back(data.delta_c[i]), rs.push_back(data.force[i] - *f);
  }
  // The prediction's own uncertainty: the trusted fit's covariance C of the base keys carried to
  // the rows by the curve's derivatives G, cov = sigma^2 I + G C G^T, and the change point read
  // by generalised least squares against it. Keys that the trusted part cannot fix well (both
  // lipid moduli on a Reissner-only start, where only their product counts) then leave a
  // prediction that drifts coherently along the curve without opening a gap: a per-row band
  // (z_i = r_i / sqrt(cov_ii)) treats that drift as independent in every row and read a gap of
  // delta chi^2 ~120 into the blind lipid controls (docs/diagnosis.md).
  if (!xs.empty()) {
    const std::size_t nb = base_keys.size();
    bool known = d.trusted.values.size() >= nb && d.trusted.correlation.size() >= nb;
    for (std::size_t j = 0; known && j < nb; ++j) known = d.trusted.values[j].stderr_.has_value();
    std::vector<std::vector<double>> g;
    std::string why;
    if (known) {
      say("the prediction's uncertainty (" + std::to_string(nb) + " curves)");
      known = finite_difference_derivatives(source.simulate, 1e-3)(pred, d.trusted.free, prediction, xs, g, why);
    }
    if (!known) {
      d.notes.push_back("the trusted part does not fix the base keys (" + (why.empty() ? "singular covariance" : why) +
                        "): no onset is read from its prediction");
      d.change = hinge_change_point(xs, std::vector<double>(xs.size(), 0.0));
    } else {
      const auto n_rows = static_cast<Eigen::Index>(xs.size());
      Eigen::MatrixXd G(n_rows, static_cast<Eigen::Index>(nb)), C(G.cols(), G.cols());
      for (std::size_t a = 0; a < nb; ++a) {
        for (Eigen::Index i = 0; i < n_rows; ++i) G(i, Eigen::Index(a)) = g[a][std::size_t(i)];
        for (std::size_t b = 0; b < nb; ++b)
          C(Eigen::Index(a), Eigen::Index(b)) = *d.trusted.values[a].stderr_ * *d.trusted.values[b].stderr_ *
                                                d.trusted.correlation[a][b];
      }
      const Eigen::MatrixXd cov = s2 * Eigen::MatrixXd::Identity(n_rows, n_rows) + G * C * G.transpose();
      d.change = hinge_change_point(xs, rs, cov);
    }
  } else {
    d.change = hinge_change_point(xs, rs);
  }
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
    // The region that carries the force at the onset (the paper's Fig. 3b), from the predicted
    // shell nearest to it: the contact zone where the inner overpressure over it carries most
    // of the force (F ~ P_over pi a^2, the pressure-dominated load path), else the transition
    // region next to the contact, whose bending and stretching carry it (Reissner, and after
    // the buckle the ring around the dimple).
    const path::CurvePoint* at = nullptr;
    const double L = prediction.model.scales.length;
    for (const path::CurvePoint& p : prediction.curve.points)
      if (!at || std::abs(p.delta_c * L - x) < std::abs(at->delta_c * L - x)) at = &p;
    if (at && at->obs.force > 0) {
      d.pressure_share = at->obs.overpressure * M_PI * at->obs.contact_radius * at->obs.contact_radius / at->obs.force;
      d.region = *d.pressure_share > 0.5 ? "contact" : "transition";
      d.region_detail = (*d.pressure_share > 0.5 ? "the overpressure over the contact zone carries " : "the overpressure "
                         "over the contact zone carries only ") + std::to_string(int(std::lround(100 * *d.pressure_share))) +
                        " % of the force" + (at->obs.ring_contact ? "; the contact is a ring around a dimple" : "");
    } else {
      d.region = "not determined (no predicted shell in contact near the onset)";
    }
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
  // One candidate's refit and its statistics; independent of every other candidate, so they
  // run on o.threads threads and the result does not depend on the order.
  auto run_candidate = [&](const Candidate& k, std::vector<std::string>& notes) {
    CandidateResult r;
    r.effect = k.effect, r.kind = k.kind;
    r.rms_before_N = rms_of(before), r.max_before_N = max_abs(before);
    if (!k.skip.empty()) {
      r.reason = k.skip;
      return r;
    }
    model::Case ck = d.base.fitted;
    // A candidate's trial curve that takes many times the case's own has left the region where
    // the candidate could explain the data (a stiff prestress, a yield that stops the buckle):
    // it ends on its budget and the fit counts it as a failed step.
    const int solves = std::max(kCandidateCurveFloorSolves, kCandidateCurveSolveFactor * probe_solves);
    if (ck.run.max_solves <= 0 || ck.run.max_solves > solves) ck.run.max_solves = solves;
    const double wall = std::max(kCandidateCurveFloorSeconds, kCandidateCurveWallFactor * probe_seconds);
    if (ck.run.time_limit <= 0 || ck.run.time_limit > wall) ck.run.time_limit = wall;
    FitOptions fk = fb;
    fk.fit_contact = k.contact;
    // a candidate whose chi^2 still falls by less than 0.1 over three iterations cannot become
    // significant (the bar is Lambda ~ 10): its parameter is running to where it has no effect
    fk.stall_rss = 0.1 * s2;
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
      return r;
    }
    say("candidate " + k.effect);
    const auto tc = std::chrono::steady_clock::now();
    if (k.scan.size() > 1 && k.start.size() == 1) {
      // with the base keys at the base fit and at the case's own values: the base fit's have
      // absorbed what they could of the effect (a stiffer E for a prestress), so a large value
      // of the effect overshoots there and is only seen to fit with the claimed moduli
      double best_rss = std::numeric_limits<double>::infinity(), best = k.start.front().second;
      const model::Case* best_base = &ck;
      model::Case claimed = ck;
      for (const std::string& key : base_keys) sim::set_key(claimed, key, sim::get_key(c0, key));
      std::size_t tried = 0;
      for (const model::Case* base : {&ck, &claimed}) {
        const ScanResult sr = scan_weakest_first(k.scan, [&](double v) {
          model::Case cs = *base;
          sim::set_key(cs, k.start.front().first, v);
          double rss = 0;
          try {
            const sim::SimulatedCurve sc = (*measured)(cs);
            for (std::size_t i = 0; i < data.delta_c.size() && std::isfinite(rss); ++i) {
              if (!d.base.fitted_row[i]) continue;
              const auto f = model_at(sc, data.delta_c[i]);
              rss = f ? rss + (data.force[i] - *f) * (data.force[i] - *f) : std::numeric_limits<double>::infinity();
            }
          } catch (const std::exception&) {
            rss = std::numeric_limits<double>::infinity();
          }
          return rss;
        }, 4.0, 100 * s2);
        tried += sr.tried;
        if (sr.rss < best_rss) best_rss = sr.rss, best = k.scan[sr.best], best_base = base;
      }
      if (best_base != &ck) ck = claimed;
      sim::set_key(ck, k.start.front().first, best);
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s: started at %s = %.6g with the %s base keys, the best of %zu values across its range",
                    k.effect.c_str(), k.start.front().first.c_str(), best, best_base == &ck ? "fitted" : "case's",
                    tried);
      notes.push_back(buf);
    }
    FitResult fr;
    try {
      fr = fit(data, ck, fk);
    } catch (const std::invalid_argument& e) {
      r.status = "failed", r.reason = e.what();
      return r;
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tc).count();
    r.iterations = fr.iterations, r.curves = fr.curves;
    say("candidate " + k.effect + ": " + fr.status + ", " + std::to_string(fr.iterations) + " iterations, " +
        std::to_string(fr.curves) + " curves, " + std::to_string(int(r.seconds)) + " s");
    r.status = fr.status, r.reason = fr.reason;
    if (fr.stats.n == 0) return r;
    r.fitted = true;
    if (fr.stats.n != n) notes.push_back(k.effect + ": " + std::to_string(fr.stats.n) + " rows, the base fit " + std::to_string(n));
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
    return r;
  };
  std::vector<CandidateResult> results(cands.size());
  std::vector<std::vector<std::string>> cand_notes(cands.size());
  {
    const int nt = std::max(1, std::min<int>(o.threads > 0 ? o.threads : 1, static_cast<int>(cands.size())));
    std::atomic<std::size_t> next{0};
    auto worker = [&]() {
      for (std::size_t i; (i = next++) < cands.size();) results[i] = run_candidate(cands[i], cand_notes[i]);
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < nt; ++t) pool.emplace_back(worker);
    worker();
    for (std::thread& t : pool) t.join();
  }
  for (std::size_t i = 0; i < cands.size(); ++i) {
    d.ranking.push_back(std::move(results[i]));
    d.notes.insert(d.notes.end(), cand_notes[i].begin(), cand_notes[i].end());
  }
  std::stable_sort(d.ranking.begin(), d.ranking.end(), [](const CandidateResult& a, const CandidateResult& b) {
    const bool ua = a.status == "converged" || a.status == "not-converged";
    const bool ub = b.status == "converged" || b.status == "not-converged";
    if (ua != ub) return ua;
    return ua && a.delta_aic < b.delta_aic;
  });

  // 4. verdict, and what it would be with each fitted candidate left out of the library (the
  // candidates' fits do not depend on each other, so this is the verdict of --exclude EFFECT).
  const Verdict v = decide_verdict(d.ranking, d.base_chi2_dof, d.base_lack_of_fit_p);
  d.verdict = v.verdict, d.verdict_reason = v.reason;
  const CandidateResult* best = v.best >= 0 ? &d.ranking[v.best] : nullptr;
  const double alpha = v.alpha;
  for (const CandidateResult& r : d.ranking)
    if (r.fitted) d.leave_one_out.emplace_back(r.effect, decide_verdict(d.ranking, d.base_chi2_dof, d.base_lack_of_fit_p, r.effect).verdict);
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

// diagnosis.json (issue 13 item 2), diagnosis.md and diagnosis.csv.
#include <cmath>
#include <cstdio>
#include <sstream>

#include "analysis/diagnose.hpp"

namespace afm::analysis {
namespace {

nlohmann::json finite(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string g(double v, const char* f = "%.4g") {
  if (!std::isfinite(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

const CandidateResult* top(const Diagnosis& d) {
  for (const CandidateResult& r : d.ranking)
    if (r.effect == d.verdict) return &r;
  return nullptr;
}

} // namespace

nlohmann::json diagnosis_json(const Diagnosis& d) {
  nlohmann::json j;
  j["verdict"] = d.verdict;
  j["verdict_reason"] = d.verdict_reason;
  j["status"] = d.status;
  j["reason"] = d.reason;
  j["noise_floor_N"] = finite(d.noise_N);
  j["noise_source"] = d.noise_source;
  j["base_chi2_dof"] = finite(d.base_chi2_dof);
  j["base_lack_of_fit_p"] = finite(d.base_lack_of_fit_p);
  j["gap"] = {{"onset_m", d.change.found ? finite(d.change.onset) : nlohmann::json(nullptr)},
              {"onset_interval_m", d.change.found ? nlohmann::json{d.change.lo, d.change.hi} : nlohmann::json(nullptr)},
              {"change_point_delta_chi2", finite(d.change.delta_chi2)},
              {"change_point_threshold", finite(d.change.threshold)},
              {"range_m", {d.gap_range_m[0], d.gap_range_m[1]}},
              {"regime", d.regime},
              {"region", d.region},
              {"region_detail", d.region_detail},
              {"pressure_share", d.pressure_share ? finite(*d.pressure_share) : nlohmann::json(nullptr)}};
  nlohmann::json ranking = nlohmann::json::array();
  for (const CandidateResult& r : d.ranking) {
    nlohmann::json e{{"effect", r.effect}, {"kind", r.kind}, {"status", r.status}, {"reason", r.reason},
                     {"parameters", r.parameters}};
    if (r.status != "skipped" && r.status != "failed" && r.model.size()) {
      e["delta_aic"] = finite(r.delta_aic);
      e["delta_bic"] = finite(r.delta_bic);
      e["lrt"] = finite(r.lrt);
      e["lrt_p"] = finite(r.lrt_p);
      e["chi2_dof"] = finite(r.chi2_dof);
      e["lack_of_fit_p"] = finite(r.lack_of_fit_p);
      e["rms_before_N"] = finite(r.rms_before_N);
      e["rms_after_N"] = finite(r.rms_after_N);
      e["max_before_N"] = finite(r.max_before_N);
      e["max_after_N"] = finite(r.max_after_N);
      e["rms_after_over_noise"] = finite(r.rms_after_N / d.noise_N);
      e["separable"] = r.separable;
      e["plausible"] = r.plausible;
      if (!r.confounded_with.empty()) e["confounded_with"] = r.confounded_with;
      e["iterations"] = r.iterations;
      e["curves"] = r.curves;
      e["seconds"] = finite(r.seconds);
    }
    ranking.push_back(e);
  }
  j["ranking"] = ranking;
  j["trusted_fit"] = fit_json(d.trusted);
  j["base_fit"] = fit_json(d.base);
  j["notes"] = d.notes;
  j["absorbed_by_base"] = d.absorbed_by_base;
  nlohmann::json loo = nlohmann::json::object();
  for (const auto& [effect, verdict] : d.leave_one_out) loo[effect] = verdict;
  j["leave_one_out"] = loo;
  j["seconds"] = finite(d.seconds);
  return j;
}

std::string diagnosis_markdown(const Diagnosis& d) {
  std::ostringstream s;
  s << "# Gap diagnosis\n\n**Verdict: " << d.verdict << "**. " << d.verdict_reason << ".\n\n";
  for (const auto& [effect, verdict] : d.leave_one_out)
    if (effect == d.verdict) s << "Were " << effect << " left out of the library, the verdict would be **" << verdict << "**.\n\n";
  if (!d.absorbed_by_base.empty()) {
    s << "This verdict does not exclude:";
    for (const std::string& e : d.absorbed_by_base) s << " " << e;
    s << " (not separable from the base parameters on this curve: the fitted base values would carry them).\n\n";
  }
  if (const CandidateResult* t = top(d)) {
    s << "In the gap range the residual rms goes from " << g(t->rms_before_N) << " N (" << g(t->rms_before_N / d.noise_N, "%.2f")
      << "x the noise floor) to " << g(t->rms_after_N) << " N (" << g(t->rms_after_N / d.noise_N, "%.2f")
      << "x); the largest residual from " << g(t->max_before_N) << " N to " << g(t->max_after_N) << " N.\n";
    for (auto it = t->parameters.begin(); it != t->parameters.end(); ++it)
      s << "- " << it.key() << " = " << g(it.value()["value"].get<double>())
        << (it.value()["stderr"].is_null() ? std::string() : " +- " + g(it.value()["stderr"].get<double>()))
        << (it.value()["plausible"].get<bool>() ? " (within the physical range)" : " (OUTSIDE the physical range)") << "\n";
    s << "\n";
  }
  s << "Noise floor " << g(d.noise_N) << " N (" << d.noise_source << "); base fit chi^2/dof = " << g(d.base_chi2_dof, "%.3f")
    << ", lack-of-fit p = " << g(d.base_lack_of_fit_p, "%.2g") << " (a cubic fitted to the residual; small: a smooth discrepancy is left).\n\n";
  if (d.change.found)
    s << "Where: the trusted fit's prediction departs from the data at Delta_C = " << g(d.change.onset * 1e9, "%.1f") << " nm ("
      << g(d.change.lo * 1e9, "%.1f") << " - " << g(d.change.hi * 1e9, "%.1f") << " nm), regime: " << d.regime << "; region: " << d.region << (d.region_detail.empty() ? "" : " (" + d.region_detail + ")") << ".\n\n";
  else
    s << "Where: no significant change point in the trusted fit's residual (Delta chi^2 = " << g(d.change.delta_chi2, "%.1f")
      << " below " << g(d.change.threshold, "%.1f") << ").\n\n";
  s << "![diagnosis](diagnosis.png)\n\n";
  s << "| effect | kind | status | delta AIC | delta BIC | LRT p | chi2/dof | lack-of-fit p | rms after / noise | separable | parameters |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const CandidateResult& r : d.ranking) {
    std::string params;
    for (auto it = r.parameters.begin(); it != r.parameters.end(); ++it)
      params += it.key() + " = " + g(it.value()["value"].get<double>()) + (it.value()["plausible"].get<bool>() ? "" : " (implausible)") + "; ";
    const bool done = r.status != "skipped" && r.status != "failed" && !r.model.empty();
    s << "| " << r.effect << " | " << r.kind << " | " << r.status << " | " << (done ? g(r.delta_aic, "%.1f") : "-") << " | "
      << (done ? g(r.delta_bic, "%.1f") : "-") << " | " << (done ? g(r.lrt_p, "%.2g") : "-") << " | "
      << (done ? g(r.chi2_dof, "%.2f") : "-") << " | " << (done ? g(r.lack_of_fit_p, "%.2g") : "-") << " | "
      << (done ? g(r.rms_after_N / d.noise_N, "%.2f") : "-") << " | "
      << (done ? (r.separable ? "yes" : "no (" + r.confounded_with + ")") : "-") << " | " << (done ? params : r.reason) << " |\n";
  }
  if (!d.notes.empty()) {
    s << "\nNotes:\n";
    for (const auto& n : d.notes) s << "- " << n << "\n";
  }
  return s.str();
}

std::string diagnosis_csv(const Diagnosis& d) {
  std::ostringstream s;
  s.precision(10);
  s << "delta_c_m,force_N,base_N,corrected_N,in_gap\n";
  const CandidateResult* t = top(d);
  if (!t)
    for (const CandidateResult& r : d.ranking)
      if (!r.model.empty()) {
        t = &r;
        break;
      }
  const auto& b = d.base;
  for (std::size_t i = 0; i < b.delta_c.size(); ++i) {
    s << b.delta_c[i] << "," << b.force[i] << ",";
    if (i < b.model.size() && b.model[i]) s << *b.model[i];
    s << ",";
    if (t && i < t->model.size() && t->model[i]) s << *t->model[i];
    s << "," << (b.delta_c[i] >= d.gap_range_m[0] && b.delta_c[i] <= d.gap_range_m[1] && d.change.found ? 1 : 0) << "\n";
  }
  return s.str();
}

} // namespace afm::analysis

// fit.json and fit.csv (issue 11 item 7's contract; docs/fitting.md).
#include <cmath>
#include <cstdio>

#include "analysis/fit.hpp"

namespace afm::analysis {
namespace {

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
nlohmann::json number(const std::optional<double>& v) { return v ? number(*v) : nlohmann::json(nullptr); }

std::string cell(const std::optional<double>& v) {
  if (!v || !std::isfinite(*v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", *v);
  return buf;
}

} // namespace

nlohmann::json fit_json(const FitResult& r) {
  nlohmann::json j;
  const bool have_stats = r.stats.n > 0; // false: nothing was fitted (the start curve failed)
  bool contact = false;
  for (const FitValue& v : r.values) {
    j[v.name] = {{"value", have_stats ? number(v.value) : nullptr}, {"stderr", number(v.stderr_)},
                 {"start", number(v.start)}};
    contact = contact || v.name == "contact_offset_m";
  }
  if (!contact) j["contact_offset_m"] = {{"value", 0.0}, {"stderr", nullptr}, {"fixed", true}};
  j["free"] = r.free;
  j["route"] = r.start.contains("route") ? r.start["route"] : nlohmann::json(nullptr);
  j["range_m"] = have_stats ? nlohmann::json{number(r.range_m[0]), number(r.range_m[1])} : nlohmann::json(nullptr);
  j["points"] = r.stats.n;
  j["parameters"] = r.stats.k;
  j["r2"] = have_stats ? number(r.stats.r2) : nullptr;
  j["aic"] = have_stats ? number(r.stats.aic) : nullptr;
  j["bic"] = have_stats ? number(r.stats.bic) : nullptr;
  j["rms_N"] = have_stats ? number(r.stats.rms) : nullptr;
  j["rss_N2"] = have_stats ? number(r.stats.rss) : nullptr;
  j["noise_N"] = have_stats ? number(r.noise_N) : nullptr;
  j["noise_source"] = have_stats ? nlohmann::json(r.noise_source) : nullptr;
  j["reduced_chi2"] = have_stats && r.noise_source == "baseline" && r.noise_N > 0
                          ? number(r.stats.s2 / (r.noise_N * r.noise_N)) : nlohmann::json(nullptr);
  if (!r.correlation.empty()) {
    nlohmann::json names = nlohmann::json::array(), m = nlohmann::json::array();
    for (const FitValue& v : r.values) names.push_back(v.name);
    for (const auto& row : r.correlation) {
      nlohmann::json jr = nlohmann::json::array();
      for (double x : row) jr.push_back(number(x));
      m.push_back(jr);
    }
    j["correlation"] = {{"names", names}, {"matrix", m}};
  } else {
    j["correlation"] = nullptr;
  }
  j["start"] = r.start;
  j["iterations"] = r.iterations;
  j["curves"] = r.curves;
  j["failed_curves"] = r.failed_curves;
  j["status"] = r.status;
  j["reason"] = r.reason;
  j["profile"] = r.profile;
  j["spring_constant"] = r.spring_constant;
  j["notes"] = r.notes;
  return j;
}

std::string fit_csv(const FitResult& r) {
  std::string out = "delta_c_m,force_N,model_N,residual_N,fitted\n";
  for (std::size_t i = 0; i < r.delta_c.size(); ++i) {
    const auto& m = r.model[i];
    out += cell(r.delta_c[i]) + "," + cell(r.force[i]) + "," + cell(m) + "," +
           cell(m ? std::optional<double>(*m - r.force[i]) : std::nullopt) + "," + (r.fitted_row[i] ? "1" : "0") + "\n";
  }
  return out;
}

} // namespace afm::analysis

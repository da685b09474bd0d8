#include <cmath>

#include "analysis/estimate.hpp"

namespace afm::analysis {
namespace {

nlohmann::json number_or_null(std::optional<double> v) {
  return v && std::isfinite(*v) ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json value_json(const EstimatedValue& v) {
  return {{"value", number_or_null(v.value)}, {"stderr", number_or_null(v.stderr_)}};
}

} // namespace

nlohmann::json estimate_json(const EstimateResult& r) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [k, v] : r.properties) j[k] = value_json(v);
  j["route"] = r.route;
  j["status"] = r.status;
  j["reason"] = r.reason;
  j["range_m"] = r.fits.empty() ? nlohmann::json(nullptr) : nlohmann::json{r.range_m[0], r.range_m[1]};
  j["r2"] = number_or_null(r.r2);
  j["aic"] = number_or_null(r.aic);
  j["bic"] = number_or_null(r.bic);
  j["rms_N"] = number_or_null(r.rms_N);
  j["noise_N"] = number_or_null(r.noise_N);
  j["noise_source"] = r.noise_source.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.noise_source);
  if (r.correlation.empty()) {
    j["correlation"] = nullptr;
  } else {
    nlohmann::json m = nlohmann::json::array();
    for (const auto& row : r.correlation) {
      nlohmann::json jr = nlohmann::json::array();
      for (double x : row) jr.push_back(number_or_null(x));
      m.push_back(jr);
    }
    j["correlation"] = {{"names", r.correlation_names}, {"matrix", m}};
  }
  j["estimated"] = nlohmann::json::array();
  for (const auto& [k, v] : r.properties) j["estimated"].push_back(k);
  j["fits"] = nlohmann::json::array();
  for (const auto& f : r.fits) {
    nlohmann::json fj{{"law", f.law}, {"form", f.form}, {"rule", f.rule}, {"range_m", {f.range_m[0], f.range_m[1]}},
                      {"points", f.points}, {"r2", number_or_null(f.r2)},
                      {"rms_N", f.rss_N2 && f.points > 0 ? number_or_null(std::sqrt(*f.rss_N2 / f.points)) : nlohmann::json(nullptr)}};
    fj["parameters"] = nlohmann::json::object();
    for (const auto& [k, v] : f.parameters) fj["parameters"][k] = value_json(v);
    j["fits"].push_back(fj);
  }
  j["groups"] = r.groups;
  j["notes"] = r.notes;
  return j;
}

} // namespace afm::analysis

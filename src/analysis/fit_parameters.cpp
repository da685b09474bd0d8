// The fit's internal parameters: free keys in their logarithm where the case file fixes their
// sign, linear otherwise (analysis/fit.hpp).
#include <cmath>
#include <stdexcept>

#include "analysis/fit.hpp"
#include "analysis/fit_problem.hpp"
#include "sim/case_keys.hpp"

namespace afm::analysis {

namespace detail {

double natural_scale(const model::Case& c, const std::string& key) {
  const sim::CaseKey& k = sim::find_key(key);
  if (k.dimension == io::Dimension::Tension) {
    const auto& s = c.shell;
    if (s.area_dilatation_modulus) return *s.area_dilatation_modulus;
    if (s.youngs_modulus && s.thickness) return *s.youngs_modulus * *s.thickness;
  }
  return 1.0;
}

} // namespace detail

FreeParameter free_parameter(const model::Case& c, const std::string& key) {
  std::string name = key;
  for (const char* p : {"shell.", "fluid."})
    if (name.starts_with(p)) name = name.substr(std::string(p).size());
  const sim::CaseKey& k = sim::find_key(name); // unknown: lists the allowed keys
  double v = 0;
  try {
    v = sim::get_key(c, name);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--free ") + key + ": " + e.what());
  }
  FreeParameter p;
  p.key = name;
  if (k.sign == sim::Sign::Positive || k.sign == sim::Sign::Negative) {
    if (!(v != 0) || !std::isfinite(v))
      throw std::invalid_argument("--free " + key + ": the start value is 0, and the fit works in its logarithm");
    p.transform = k.sign == sim::Sign::Positive ? Transform::Log : Transform::NegativeLog;
    p.scale = std::abs(v);
  } else if (k.sign == sim::Sign::AtLeastOne) {
    if (!(v > 1) || !std::isfinite(v))
      throw std::invalid_argument("--free " + key + ": the start value is " + std::to_string(v) +
                                  "; allowed: > 1 (the fit works in ln(value - 1))");
    p.transform = Transform::LogAboveOne;
    p.scale = v - 1;
  } else {
    p.transform = Transform::Linear;
    p.scale = v != 0 ? std::abs(v) : detail::natural_scale(c, name);
  }
  return p;
}

double to_internal(const FreeParameter& p, double value) {
  switch (p.transform) {
  case Transform::Log: return std::log(value / p.scale);
  case Transform::NegativeLog: return std::log(-value / p.scale);
  case Transform::LogAboveOne: return std::log((value - 1) / p.scale);
  case Transform::Linear: break;
  }
  return value / p.scale;
}

double to_value(const FreeParameter& p, double x) {
  switch (p.transform) {
  case Transform::Log: return p.scale * std::exp(x);
  case Transform::NegativeLog: return -p.scale * std::exp(x);
  case Transform::LogAboveOne: return 1 + p.scale * std::exp(x);
  case Transform::Linear: break;
  }
  return p.scale * x;
}

double value_per_internal(const FreeParameter& p, double x) {
  if (p.transform == Transform::LogAboveOne) return p.scale * std::exp(x);
  return p.transform == Transform::Linear ? p.scale : to_value(p, x);
}

} // namespace afm::analysis

// The fit's residual functor: the model force at the fitted rows for internal parameters x,
// from one simulated curve re-interpolated at Delta_C + d0, and its Jacobian.
#include "analysis/fit_problem.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/case_keys.hpp"

namespace afm::analysis::detail {

std::optional<double> model_force_at(const sim::SimulatedCurve& curve, double t) {
  if (const auto f = curve.force_at(t)) return f;
  double first = curve.delta_c_m.empty() ? 0.0 : curve.delta_c_m.front();
  if (!curve.approach_delta_c_m.empty() && curve.approach_delta_c_m.front() < first)
    first = curve.approach_delta_c_m.front();
  if (t < first) return curve.force_at(first);
  return std::nullopt;
}

FitProblem::FitProblem(model::Case start, std::vector<FreeParameter> keys, bool contact, double contact_scale,
                       std::vector<double> delta_c, std::vector<double> force, CurveFn simulate,
                       DerivativeFn derivatives)
    : start_(std::move(start)), keys_(std::move(keys)), contact_(contact), contact_scale_(contact_scale),
      delta_c_(std::move(delta_c)), force_(std::move(force)), simulate_(std::move(simulate)),
      derivatives_(std::move(derivatives)) {
  start_.run.max_force.reset(); // the rows decide where the curve ends
  start_.run.snapshots.clear();
}

double FitProblem::contact_offset(const std::vector<double>& x) const {
  return contact_ ? x[keys_.size()] * contact_scale_ : 0.0;
}

std::vector<double> FitProblem::key_values(const std::vector<double>& x) const {
  std::vector<double> v;
  for (std::size_t k = 0; k < keys_.size(); ++k) v.push_back(to_value(keys_[k], x[k]));
  return v;
}

model::Case FitProblem::case_at(const std::vector<double>& x) const {
  model::Case c = start_;
  const std::vector<double> v = key_values(x);
  for (std::size_t k = 0; k < keys_.size(); ++k) sim::set_key(c, keys_[k].key, v[k]);
  const double top = *std::max_element(delta_c_.begin(), delta_c_.end());
  const double d0 = contact_offset(x);
  // 10 % past the largest shifted row, so that the contact shift can move without a new curve.
  c.run.max_deformation = std::max(top + d0, 0.0) + 0.1 * std::abs(top) + 1e-12;
  return c;
}

const sim::SimulatedCurve* FitProblem::curve(const std::vector<double>& x, std::string& why) {
  const Cached* e = cached(x, why);
  return e ? e->curve.get() : nullptr;
}

const FitProblem::Cached* FitProblem::cached(const std::vector<double>& x, std::string& why) {
  const std::vector<double> v = key_values(x);
  const double need = *std::max_element(delta_c_.begin(), delta_c_.end()) + contact_offset(x);
  for (auto it = cache_.rbegin(); it != cache_.rend(); ++it)
    if (it->values == v && it->reach >= need) {
      if (!it->failure.empty()) {
        why = it->failure;
        return nullptr;
      }
      return &*it;
    }
  Cached entry;
  entry.values = v;
  try {
    entry.c = case_at(x);
    entry.reach = entry.c.run.max_deformation;
    entry.curve = std::make_shared<sim::SimulatedCurve>(simulate_(entry.c));
    if (!model_force_at(*entry.curve, need))
      entry.failure = "the curve stops at Delta_C = " + std::to_string(entry.curve->monotone_end_m() * 1e9) +
                      " nm before the rows' " + std::to_string(need * 1e9) + " nm: " + entry.curve->reason;
  } catch (const std::exception& e) {
    entry.reach = need;
    entry.failure = e.what();
  }
  cache_.push_back(std::move(entry));
  if (cache_.size() > 4) cache_.erase(cache_.begin());
  if (!cache_.back().failure.empty()) {
    why = cache_.back().failure;
    return nullptr;
  }
  return &cache_.back();
}

bool FitProblem::model_forces(const std::vector<double>& x, std::vector<double>& F, std::string& why) {
  const sim::SimulatedCurve* s = curve(x, why);
  if (!s) return false;
  const double d0 = contact_offset(x);
  F.resize(rows());
  for (std::size_t i = 0; i < rows(); ++i) {
    const auto f = model_force_at(*s, delta_c_[i] + d0);
    if (!f) {
      why = "the curve does not reach Delta_C = " + std::to_string((delta_c_[i] + d0) * 1e9) + " nm";
      return false;
    }
    F[i] = *f;
  }
  return true;
}

bool FitProblem::jacobian(const std::vector<double>& x, std::vector<std::vector<double>>& J, std::string& why) {
  const Cached* e = cached(x, why);
  if (!e) return false;
  // Held here: the derivative source may trace curves that evict the entry. The case is the one
  // traced, so that stepped curves end where the base curve ends (the same points' layout).
  const std::shared_ptr<const sim::SimulatedCurve> held = e->curve;
  const sim::SimulatedCurve& base = *held;
  const model::Case c = e->c;
  const double d0 = contact_offset(x);
  std::vector<double> t(rows());
  for (std::size_t i = 0; i < rows(); ++i) t[i] = delta_c_[i] + d0;
  std::vector<std::string> names;
  for (const auto& k : keys_) names.push_back(k.key);
  std::vector<std::vector<double>> dF;
  if (!derivatives_(c, names, base, t, dF, why)) return false;
  J.assign(rows(), std::vector<double>(size(), 0.0));
  for (std::size_t k = 0; k < keys_.size(); ++k) {
    const double dv = value_per_internal(keys_[k], x[k]);
    for (std::size_t i = 0; i < rows(); ++i) J[i][k] = dF[k][i] * dv;
  }
  if (!contact_) return true;
  // dF/dd0 = F'(Delta_C + d0) of the interpolant: central where both sides lie on the curve.
  const double h = 1e-6 * contact_scale_;
  for (std::size_t i = 0; i < rows(); ++i) {
    const auto fp = model_force_at(base, t[i] + h), fm = model_force_at(base, t[i] - h), f0 = model_force_at(base, t[i]);
    double slope = 0;
    if (fp && fm) slope = (*fp - *fm) / (2 * h);
    else if (fm && f0) slope = (*f0 - *fm) / h;
    J[i][keys_.size()] = slope * contact_scale_;
  }
  return true;
}

void FitProblem::keep_rows(const std::vector<bool>& keep) {
  std::vector<double> d, f;
  for (std::size_t i = 0; i < rows(); ++i)
    if (keep[i]) d.push_back(delta_c_[i]), f.push_back(force_[i]);
  delta_c_ = std::move(d);
  force_ = std::move(f);
}

} // namespace afm::analysis::detail

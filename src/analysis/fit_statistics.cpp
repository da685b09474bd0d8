// Goodness of fit: R^2, AIC, BIC, residual RMS (analysis/fit.hpp, docs/fitting.md).
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "analysis/fit.hpp"

namespace afm::analysis {

FitStatistics fit_statistics(const std::vector<double>& data, const std::vector<double>& model, int k) {
  if (data.size() != model.size())
    throw std::invalid_argument("fit_statistics: " + std::to_string(data.size()) + " data and " +
                                std::to_string(model.size()) + " model values");
  if (k < 0 || data.size() <= static_cast<std::size_t>(k))
    throw std::invalid_argument("fit_statistics: " + std::to_string(data.size()) + " points for " + std::to_string(k) +
                                " parameters; more points than parameters needed");
  FitStatistics s;
  s.n = static_cast<int>(data.size());
  s.k = k;
  double mean = 0;
  for (double y : data) mean += y;
  mean /= s.n;
  double tss = 0;
  for (std::size_t i = 0; i < data.size(); ++i) {
    s.rss += (model[i] - data[i]) * (model[i] - data[i]);
    tss += (data[i] - mean) * (data[i] - mean);
  }
  const double n = s.n;
  s.rms = std::sqrt(s.rss / n);
  s.s2 = s.rss / (n - k);
  s.r2 = tss > 0 ? 1 - s.rss / tss : 0.0;
  // -2 ln L at the maximum over sigma^2 (= rss / n) of Gaussian errors: n ln(2 pi rss / n) + n.
  const double m2lnL = n * std::log(2 * std::numbers::pi * s.rss / n) + n;
  s.aic = m2lnL + 2.0 * (k + 1);
  s.bic = m2lnL + (k + 1) * std::log(n);
  return s;
}

} // namespace afm::analysis

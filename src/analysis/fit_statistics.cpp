// Goodness of fit: R^2, AIC, BIC, residual RMS (analysis/fit.hpp, docs/fitting.md).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "analysis/fit.hpp"

namespace afm::analysis {

FitStatistics fit_statistics(const std::vector<double>& data, const std::vector<double>& model, int k) {
  if (data.size() != model.size())
    throw std::invalid_argument("fit_statistics: " + std::to_string(data.size()) + " data and " +
                                std::to_string(model.size()) + " model values");
  double mean = 0;
  for (double y : data) mean += y;
  mean /= std::max<double>(1.0, static_cast<double>(data.size()));
  double rss = 0, tss = 0;
  for (std::size_t i = 0; i < data.size(); ++i) {
    rss += (model[i] - data[i]) * (model[i] - data[i]);
    tss += (data[i] - mean) * (data[i] - mean);
  }
  return fit_statistics(static_cast<int>(data.size()), k, rss, tss);
}

FitStatistics fit_statistics(int n_points, int k, double rss, double tss) {
  if (k < 0 || n_points <= k)
    throw std::invalid_argument("fit_statistics: " + std::to_string(n_points) + " points for " + std::to_string(k) +
                                " parameters; more points than parameters needed");
  FitStatistics s;
  s.n = n_points;
  s.k = k;
  s.rss = rss;
  const double n = n_points;
  s.rms = std::sqrt(rss / n);
  s.s2 = rss / (n - k);
  s.r2 = tss > 0 ? 1 - rss / tss : 0.0;
  // -2 ln L at the maximum over sigma^2 (= rss / n) of Gaussian errors: n ln(2 pi rss / n) + n.
  const double m2lnL = n * std::log(2 * std::numbers::pi * rss / n) + n;
  s.aic = m2lnL + 2.0 * (k + 1);
  s.bic = m2lnL + (k + 1) * std::log(n);
  return s;
}

} // namespace afm::analysis

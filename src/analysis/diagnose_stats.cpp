// The diagnosis's statistics on residuals: the noise floor from first differences and the
// hinge change point (analysis/diagnose.hpp, docs/diagnosis.md).
#include <cmath>
#include <stdexcept>

#include "analysis/diagnose.hpp"

namespace afm::analysis {

std::optional<double> difference_noise(const std::vector<double>& v) {
  if (v.size() < 3) return std::nullopt;
  double s = 0;
  for (std::size_t i = 1; i < v.size(); ++i) s += (v[i] - v[i - 1]) * (v[i] - v[i - 1]);
  return std::sqrt(s / (v.size() - 1) / 2.0);
}

ChangePoint hinge_change_point(const std::vector<double>& x, const std::vector<double>& z) {
  if (x.size() != z.size()) throw std::invalid_argument("hinge_change_point: sizes differ");
  ChangePoint cp;
  const std::size_t n = x.size();
  cp.threshold = 2 * std::log(std::max<std::size_t>(n, 2)) + 6;
  if (n < 6) return cp;
  // Delta chi^2(k) = (sum z_i h_i)^2 / sum h_i^2, h_i = (x_i - x_k)_+: the drop of sum z^2.
  std::vector<double> gain(n, -1);
  for (std::size_t k = 0; k + 3 < n; ++k) {
    double num = 0, den = 0;
    for (std::size_t i = k + 1; i < n; ++i) {
      const double h = x[i] - x[k];
      num += z[i] * h, den += h * h;
    }
    if (den > 0) gain[k] = num * num / den;
  }
  std::size_t best = 0;
  for (std::size_t k = 0; k < n; ++k)
    if (gain[k] > gain[best]) best = k;
  cp.index = best;
  cp.onset = x[best];
  cp.delta_chi2 = std::max(gain[best], 0.0);
  cp.found = cp.delta_chi2 > cp.threshold;
  cp.lo = cp.hi = cp.onset;
  for (std::size_t k = 0; k < n; ++k)
    if (gain[k] >= 0 && gain[best] - gain[k] <= 2.0) cp.lo = std::min(cp.lo, x[k]), cp.hi = std::max(cp.hi, x[k]);
  return cp;
}

} // namespace afm::analysis

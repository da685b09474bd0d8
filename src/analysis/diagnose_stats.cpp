// The diagnosis's statistics on residuals: the noise floor from first differences and the
// hinge change point (analysis/diagnose.hpp, docs/diagnosis.md).
#include <cmath>
#include <limits>
#include <stdexcept>
#include <Eigen/Dense>
#include <gsl/gsl_cdf.h>

#include "analysis/diagnose.hpp"

namespace afm::analysis {

NoiseEstimate pooled_noise(const std::vector<double>& baseline, const std::vector<double>& x,
                           const std::vector<double>& r) {
  if (x.size() != r.size()) throw std::invalid_argument("pooled_noise: sizes differ");
  // Terms t with E[t] = sigma^2 under white noise: (b_i - b_{i-1})^2 / 2 on the baseline, and
  // e_i^2 / (1 + a^2 + c^2) on the residual, e_i = r_i - (a r_{i-1} + c r_{i+1}), the weights
  // of linear interpolation between the neighbours (a smooth gap drops out to second order).
  std::vector<double> t;
  for (std::size_t i = 1; i < baseline.size(); ++i) t.push_back(0.5 * std::pow(baseline[i] - baseline[i - 1], 2));
  const std::size_t nb = t.size();
  for (std::size_t i = 1; i + 1 < x.size(); ++i) {
    const double h = x[i + 1] - x[i - 1];
    if (!(h > 0)) continue;
    const double a = (x[i + 1] - x[i]) / h, c = (x[i] - x[i - 1]) / h;
    t.push_back(std::pow(r[i] - a * r[i - 1] - c * r[i + 1], 2) / (1 + a * a + c * c));
  }
  NoiseEstimate e;
  if (t.size() < 4) return e;
  // two passes: terms above (4 sigma)^2 of the first pass (a jump, an outlier) are left out
  double s = 0;
  for (double v : t) s += v;
  const double bar = 16.0 * s / t.size();
  s = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] > bar) {
      ++e.clipped;
      continue;
    }
    s += t[i];
    ++(i < nb ? e.baseline_terms : e.residual_terms);
  }
  const int n = e.baseline_terms + e.residual_terms;
  if (n < 4) return e;
  e.sigma = std::sqrt(s / n);
  return e;
}

LackOfFit lack_of_fit(const std::vector<double>& x, const std::vector<double>& r, double sigma, int degree) {
  if (x.size() != r.size()) throw std::invalid_argument("lack_of_fit: sizes differ");
  LackOfFit l;
  l.degree = degree;
  const int n = int(x.size()), p = degree + 1;
  if (n < 2 * p || !(sigma > 0)) return l;
  double lo = x[0], hi = x[0];
  for (double v : x) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!(hi > lo)) return l;
  // Legendre polynomials of t in [-1, 1]: a well-conditioned basis
  Eigen::MatrixXd A(n, p);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) {
    const double t = 2 * (x[i] - lo) / (hi - lo) - 1;
    double p0 = 1, p1 = t;
    A(i, 0) = 1;
    if (p > 1) A(i, 1) = t;
    for (int k = 2; k < p; ++k) {
      const double pk = ((2 * k - 1) * t * p1 - (k - 1) * p0) / k;
      A(i, k) = pk, p0 = p1, p1 = pk;
    }
    b(i) = r[i] / sigma;
  }
  const Eigen::VectorXd c = A.colPivHouseholderQr().solve(b);
  l.delta_chi2 = std::max(0.0, b.squaredNorm() - (b - A * c).squaredNorm());
  l.p = gsl_cdf_chisq_Q(l.delta_chi2, p);
  l.tested = true;
  return l;
}

namespace {
/// The best hinge of a scan: gain[k] = Delta chi^2 of a hinge at x_k (-1 where none was tried).
ChangePoint best_hinge(const std::vector<double>& x, const std::vector<double>& gain) {
  ChangePoint cp;
  const std::size_t n = x.size();
  cp.threshold = 2 * std::log(std::max<std::size_t>(n, 2)) + 6;
  if (n < 6) return cp;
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
} // namespace

ChangePoint hinge_change_point(const std::vector<double>& x, const std::vector<double>& z) {
  if (x.size() != z.size()) throw std::invalid_argument("hinge_change_point: sizes differ");
  const std::size_t n = x.size();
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
  return best_hinge(x, gain);
}

ChangePoint hinge_change_point(const std::vector<double>& x, const std::vector<double>& r,
                               const Eigen::MatrixXd& cov) {
  const auto n = static_cast<Eigen::Index>(x.size());
  if (r.size() != x.size() || cov.rows() != n || cov.cols() != n)
    throw std::invalid_argument("hinge_change_point: sizes differ");
  std::vector<double> gain(x.size(), -1);
  if (n < 6) return best_hinge(x, gain);
  const Eigen::LLT<Eigen::MatrixXd> llt(cov);
  if (llt.info() != Eigen::Success) throw std::invalid_argument("hinge_change_point: covariance not positive definite");
  const Eigen::VectorXd w = llt.solve(Eigen::Map<const Eigen::VectorXd>(r.data(), n)); // cov^-1 r
  Eigen::VectorXd h(n);
  for (Eigen::Index k = 0; k + 3 < n; ++k) {
    for (Eigen::Index i = 0; i < n; ++i) h(i) = i > k ? x[std::size_t(i)] - x[std::size_t(k)] : 0.0;
    const double den = h.dot(llt.solve(h));
    if (den > 0) gain[std::size_t(k)] = std::pow(h.dot(w), 2) / den;
  }
  return best_hinge(x, gain);
}

ScanResult scan_weakest_first(const std::vector<double>& values, const std::function<double(double)>& rss,
                              double factor, double margin) {
  ScanResult r;
  r.rss = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double s = rss(values[i]);
    ++r.tried;
    const bool worse = std::isfinite(r.rss) && s > factor * r.rss && s > r.rss + margin;
    if (s < r.rss) r.rss = s, r.best = i;
    if (worse) break;
  }
  return r;
}

} // namespace afm::analysis

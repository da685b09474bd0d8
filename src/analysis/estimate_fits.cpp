#include "analysis/estimate_fits.hpp"

#include <algorithm>
#include <stdexcept>

namespace afm::analysis::estimate_detail {

LinearFit fit_linear(std::span<const double> x, std::span<const double> y, std::size_t from, std::size_t to,
                     const Basis& basis) {
  const int n = static_cast<int>(to - from), m = static_cast<int>(basis.size());
  if (n <= m) throw std::logic_error("fit_linear: fewer points than parameters");
  Eigen::MatrixXd X(n, m);
  Eigen::VectorXd Y(n);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < m; ++k) X(i, k) = basis[k](x[from + i]);
    Y(i) = y[from + i];
  }
  // Columns scaled to unit norm: Delta_C^3 and Delta_C differ by 12 orders of magnitude in SI.
  Eigen::VectorXd scale(m);
  for (int k = 0; k < m; ++k) {
    scale(k) = X.col(k).norm();
    if (!(scale(k) > 0)) scale(k) = 1;
    X.col(k) /= scale(k);
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(X);
  const Eigen::VectorXd ps = qr.solve(Y);
  const Eigen::VectorXd r = Y - X * ps;
  LinearFit f;
  f.n = n;
  const double rss = r.squaredNorm();
  const double tss = (Y.array() - Y.mean()).square().sum();
  f.r2 = tss > 0 ? 1.0 - rss / tss : 1.0;
  f.rms = std::sqrt(rss / n);
  const Eigen::MatrixXd inv = (X.transpose() * X).inverse();
  const double s2 = rss / (n - m);
  f.p = ps.cwiseQuotient(scale);
  f.cov = s2 * inv.cwiseQuotient(scale * scale.transpose());
  return f;
}

Eigen::MatrixXd propagate(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                          const Eigen::VectorXd& p, const Eigen::MatrixXd& cov) {
  const Eigen::VectorXd q0 = f(p);
  Eigen::MatrixXd J(q0.size(), p.size());
  for (int k = 0; k < p.size(); ++k) {
    const double h = 1e-6 * std::max(std::abs(p(k)), std::sqrt(std::abs(cov(k, k))));
    if (!(h > 0)) {
      J.col(k).setZero();
      continue;
    }
    Eigen::VectorXd a = p, b = p;
    a(k) += h;
    b(k) -= h;
    J.col(k) = (f(a) - f(b)) / (2 * h);
  }
  return J * cov * J.transpose();
}

double noise_from_scatter(std::span<const double> x, std::span<const double> y) {
  const std::size_t n = x.size();
  if (n < 6) return 0;
  std::vector<double> d;
  d.reserve(n - 3);
  for (std::size_t i = 0; i + 3 < n; ++i) {
    // Third divided difference of four points: weights w_j = 1 / prod_{k != j} (x_j - x_k)
    // annihilate any quadratic; sum w_j y_j / |w| has the variance sigma^2 of iid noise.
    double w[4], num = 0, norm = 0;
    bool ok = true;
    for (int j = 0; j < 4 && ok; ++j) {
      double p = 1;
      for (int k = 0; k < 4; ++k)
        if (k != j) p *= x[i + j] - x[i + k];
      ok = p != 0;
      w[j] = ok ? 1.0 / p : 0.0;
    }
    if (!ok) continue;
    for (int j = 0; j < 4; ++j) num += w[j] * y[i + j], norm += w[j] * w[j];
    d.push_back(std::abs(num) / std::sqrt(norm));
  }
  if (d.empty()) return 0;
  auto mid = d.begin() + d.size() / 2;
  std::nth_element(d.begin(), mid, d.end());
  return 1.4826 * *mid;
}

} // namespace afm::analysis::estimate_detail

#pragma once
// Least-squares pieces of the estimators (analysis/estimate.hpp): linear models in a few basis
// functions with their covariance, the delta method for derived quantities, the noise of a
// curve without a baseline.
#include <cmath>
#include <functional>
#include <span>
#include <vector>
#include <Eigen/Dense>

namespace afm::analysis::estimate_detail {

/// y = sum_k p_k phi_k(x), least squares (unweighted: AFM force noise is additive).
struct LinearFit {
  Eigen::VectorXd p;     ///< parameters
  Eigen::MatrixXd cov;   ///< s^2 (X^T X)^-1, s^2 = RSS / (n - p); zero when n == p
  double r2 = 0;         ///< 1 - RSS / TSS, TSS about the mean of y
  double rms = 0;        ///< sqrt(RSS / n)
  int n = 0;
  double stderr_of(int k) const { return std::sqrt(cov(k, k)); }
};

using Basis = std::vector<std::function<double(double)>>;

/// The fit of y against the basis over x[from..to) (indices). Needs to - from > basis size.
LinearFit fit_linear(std::span<const double> x, std::span<const double> y, std::size_t from, std::size_t to,
                     const Basis& basis);

/// Delta method: the covariance of q = f(p) from cov(p), with the Jacobian by central
/// differences (relative step 1e-6).
Eigen::MatrixXd propagate(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                          const Eigen::VectorXd& p, const Eigen::MatrixXd& cov);

/// The force noise sigma [N] of a curve from its own points: the robust spread (1.4826 x the
/// median absolute value) of the normalised third divided differences of consecutive four
/// points, which a smooth curve's curvature does not enter; 0 for fewer than 6 points.
double noise_from_scatter(std::span<const double> x, std::span<const double> y);

} // namespace afm::analysis::estimate_detail

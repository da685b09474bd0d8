// The fit's uncertainty report: covariance, the chi^2 profile along the weakest direction and
// the spring constant's effect (docs/fitting.md).
#include "analysis/fit_report.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace afm::analysis::detail {
namespace {

Eigen::MatrixXd matrix(const std::vector<std::vector<double>>& J) {
  Eigen::MatrixXd A(J.size(), J.empty() ? 0 : J[0].size());
  for (std::size_t i = 0; i < J.size(); ++i)
    for (std::size_t j = 0; j < J[i].size(); ++j) A(i, j) = J[i][j];
  return A;
}

double rss_of(const std::vector<double>& F, const std::vector<double>& data) {
  double s = 0;
  for (std::size_t i = 0; i < F.size(); ++i) s += (F[i] - data[i]) * (F[i] - data[i]);
  return s;
}

/// Gauss-Newton on the contact shift alone, the free keys held at x's: the same curve, no new one.
bool refit_contact(FitProblem& problem, std::vector<double>& x, std::string& why) {
  const std::size_t j = problem.keys().size();
  std::vector<double> F, Fp, Fm;
  const double h = 1e-6;
  for (int it = 0; it < 30; ++it) {
    std::vector<double> xp = x, xm = x;
    xp[j] += h, xm[j] -= h;
    if (!problem.model_forces(x, F, why) || !problem.model_forces(xp, Fp, why) || !problem.model_forces(xm, Fm, why))
      return false;
    double a = 0, b = 0;
    for (std::size_t i = 0; i < F.size(); ++i) {
      const double g = (Fp[i] - Fm[i]) / (2 * h);
      a += g * g;
      b += g * (F[i] - problem.force()[i]);
    }
    if (!(a > 0)) return true;
    const double step = -b / a;
    x[j] += step;
    if (std::abs(step) < 1e-10) return true;
  }
  return true;
}

nlohmann::json finite(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

} // namespace

std::vector<std::vector<double>> internal_covariance(const std::vector<std::vector<double>>& J,
                                                     const std::vector<double>& residual) {
  const Eigen::MatrixXd A = matrix(J);
  const auto n = A.rows(), p = A.cols();
  if (n <= p || p == 0) return {};
  const Eigen::MatrixXd JtJ = A.transpose() * A;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(JtJ);
  if (!(eig.eigenvalues().minCoeff() > 1e-14 * eig.eigenvalues().maxCoeff())) return {};
  double rss = 0;
  for (double r : residual) rss += r * r;
  const Eigen::MatrixXd C = rss / static_cast<double>(n - p) * JtJ.inverse();
  std::vector<std::vector<double>> out(p, std::vector<double>(p));
  for (Eigen::Index i = 0; i < p; ++i)
    for (Eigen::Index k = 0; k < p; ++k) out[i][k] = C(i, k);
  return out;
}

nlohmann::json profile_weakest_direction(FitProblem& problem, const LmOutcome& lm,
                                         const std::vector<std::vector<double>>& covariance, int points) {
  const std::size_t m = problem.keys().size();
  if (covariance.empty() || points <= 0 || m == 0) return nullptr;
  Eigen::MatrixXd C = matrix(covariance);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(C.topLeftCorner(m, m));
  const Eigen::Index top = m - 1; // eigenvalues ascend
  Eigen::VectorXd v = eig.eigenvectors().col(top);
  Eigen::Index big = 0;
  v.cwiseAbs().maxCoeff(&big);
  if (v(big) < 0) v = -v;
  const double sigma = std::sqrt(eig.eigenvalues()(top));
  nlohmann::json j;
  nlohmann::json dir = nlohmann::json::object();
  for (std::size_t k = 0; k < m; ++k) dir[problem.keys()[k].key] = v(k);
  j["direction"] = dir;
  j["direction_space"] = "ln|value| of keys held in their logarithm, value / scale of the others";
  j["sigma"] = sigma;
  j["eigenvalue_ratio"] = m > 1 ? nlohmann::json(eig.eigenvalues()(top) / eig.eigenvalues()(0)) : nlohmann::json(nullptr);
  auto index = [&](const std::string& key) -> int {
    for (std::size_t k = 0; k < m; ++k)
      if (problem.keys()[k].key == key && problem.keys()[k].transform == Transform::Log) return static_cast<int>(k);
    return -1;
  };
  if (const int iE = index("youngs_modulus"), ih = index("thickness"); iE >= 0 && ih >= 0) {
    // E h^2 fixed: d ln E = -2 d ln h, the direction (2, -1) / sqrt(5) in (ln E, ln h).
    const double dot = (2 * v(iE) - v(ih)) / std::sqrt(5.0) / std::hypot(v(iE), v(ih));
    j["angle_to_E_h2_constant_deg"] = std::acos(std::min(1.0, std::abs(dot))) * 180.0 / M_PI;
  }
  const double rss0 = rss_of(lm.F, problem.force());
  const double s2 = rss0 / static_cast<double>(problem.rows() - problem.size());
  // The contact shift's conditional mean given the keys: the start of its re-fit.
  Eigen::VectorXd gain;
  if (problem.contact()) gain = C.topLeftCorner(m, m).ldlt().solve(C.topRightCorner(m, 1));
  nlohmann::json pts = nlohmann::json::array();
  const int half = (points + 1) / 2;
  for (int s = -half; s <= half; ++s) {
    if (s == 0) continue;
    const double t = static_cast<double>(s) * (half > 2 ? 2.0 / half : 1.0);
    std::vector<double> x = lm.x;
    for (std::size_t k = 0; k < m; ++k) x[k] += t * sigma * v(k);
    if (problem.contact()) x[m] += t * sigma * v.dot(gain);
    nlohmann::json p;
    p["t_sigma"] = t;
    std::string why;
    std::vector<double> F;
    const bool ok = (!problem.contact() || refit_contact(problem, x, why)) && problem.model_forces(x, F, why);
    nlohmann::json vals = nlohmann::json::object();
    const auto kv = problem.key_values(x);
    for (std::size_t k = 0; k < m; ++k) vals[problem.keys()[k].key] = kv[k];
    p["values"] = vals;
    p["contact_offset_m"] = problem.contact_offset(x);
    if (ok) {
      const double rss = rss_of(F, problem.force());
      p["rss_N2"] = rss;
      p["delta_chi2"] = finite((rss - rss0) / s2);
    } else {
      p["rss_N2"] = nullptr;
      p["delta_chi2"] = nullptr;
      p["failure"] = why;
    }
    pts.push_back(p);
  }
  j["points"] = pts;
  j["note"] = "delta_chi2 = (rss - rss_min) / s^2 with the contact shift re-fitted; a model linear in the parameters "
              "gives t_sigma^2";
  return j;
}

nlohmann::json spring_constant_effect(const FitProblem& problem, const LmOutcome& lm, const DeformationData& data,
                                      double eps) {
  const Eigen::MatrixXd A = matrix(lm.J);
  const std::size_t n = problem.rows(), m = problem.keys().size();
  Eigen::VectorXd dy(n);
  for (std::size_t i = 0; i < n; ++i) dy(i) = eps * problem.force()[i];
  const Eigen::MatrixXd JtJ = A.transpose() * A;
  const Eigen::VectorXd dx = JtJ.ldlt().solve(A.transpose() * dy);
  nlohmann::json effect = nlohmann::json::object();
  auto entry = [&](double lo, double hi, double v) {
    return nlohmann::json{{"value_at_k_low", finite(lo)}, {"value_at_k_high", finite(hi)},
                          {"relative_change", v != 0 ? finite((hi - lo) / (2 * std::abs(v))) : nlohmann::json(nullptr)}};
  };
  for (std::size_t k = 0; k < m; ++k) {
    const FreeParameter& p = problem.keys()[k];
    effect[p.key] = entry(to_value(p, lm.x[k] - dx(k)), to_value(p, lm.x[k] + dx(k)), to_value(p, lm.x[k]));
  }
  if (problem.contact()) {
    const double s = problem.contact_scale();
    effect["contact_offset_m"] = {{"value_at_k_low", finite((lm.x[m] - dx(m)) * s)},
                                  {"value_at_k_high", finite((lm.x[m] + dx(m)) * s)}};
  }
  nlohmann::json j;
  j["relative_uncertainty"] = eps;
  j["spring_constant_N_per_m"] = data.spring_constant ? nlohmann::json(*data.spring_constant) : nlohmann::json(nullptr);
  j["how"] = "first order in eps: the forces F = k x deflection scale by 1 +- eps, Delta_C = travel - deflection "
             "does not change; dx = (J^T J)^-1 J^T (eps F)";
  if (data.spring_constant) {
    j["assessed"] = true;
    j["effect"] = effect;
  } else {
    j["assessed"] = false;
    j["reason"] = "two-column DATA carries no spring constant and does not say how its Delta_C was formed; "
                  "force_scale_effect is the effect of a force scale 1 +- eps, which is the spring constant's "
                  "where F was k x deflection";
    j["force_scale_effect"] = effect;
  }
  return j;
}

} // namespace afm::analysis::detail

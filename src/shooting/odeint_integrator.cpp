// Boost.Odeint implementation of SegmentIntegrator: the explicit Runge-Kutta-Fehlberg 7(8)
// pair with step-size control, applied to the state together with its variational equations
//   Phi' = J Phi + [0 | df/dparams],  Phi(s_a) = [I | 0],
// so the sensitivities come out of the same error-controlled integration as the state.
// Variables are scaled by sigma_i = atol_i / rtol, so one absolute and relative tolerance
// (rtol) serves every component; quadratures ride along scaled out of the error control.
// Suited to the shell equations, whose fundamental solutions grow and decay like
// exp(+-s/l_B) without being stiff at the step sizes accuracy needs.
#include <boost/numeric/odeint.hpp>

#include <cmath>
#include <stdexcept>

#include "shooting/segment_integrator.hpp"

namespace afm::shooting {
namespace {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;

/// Thrown inside the odeint right-hand side when the model leaves its domain; caught by the
/// integrator, never beyond it.
struct DomainExit {
  int status;
  double s;
};

constexpr double kQuadratureScale = 1e-30; ///< takes quadratures out of the error control

class OdeintIntegrator final : public SegmentIntegrator {
 public:
  explicit OdeintIntegrator(IntegratorSettings s) : set_(std::move(s)) {}

  SegmentResult integrate_sensitivities(const SegmentProblem& p, double s_a, double s_b,
                                        const Eigen::VectorXd& y0, Eigen::VectorXd& y_end,
                                        Eigen::MatrixXd& Phi) override {
    const int n = p.n_states(), np = p.n_params(), m = n + np;
    scales(p);
    State x(static_cast<size_t>(n + n * m), 0.0);
    for (int i = 0; i < n; ++i) x[static_cast<size_t>(i)] = y0[i] / sigma_[i];
    for (int j = 0; j < n; ++j) x[static_cast<size_t>(n + j * n + j)] = 1.0; // scaled Phi(:, j)
    Eigen::VectorXd y(n), f(n);
    Eigen::MatrixXd J(n, n), Jp(n, std::max(1, np));
    // In scaled variables the Jacobian is Js = diag(1/sigma) J diag(sigma), and the scaled
    // sensitivity columns are Phit(:, j) = Phi(:, j) c_j / sigma, c_j = sigma_j (states), 1 (params).
    auto rhs_scaled = [&](const State& xs, State& dx, double s) {
      for (int i = 0; i < n; ++i) y[i] = sigma_[i] * xs[static_cast<size_t>(i)];
      if (int st = p.rhs_jacobian(s, y.data(), f.data(), J.data(), Jp.data())) throw DomainExit{st, s};
      Js_ = sigma_.cwiseInverse().asDiagonal() * J * sigma_.asDiagonal();
      for (int i = 0; i < n; ++i) dx[static_cast<size_t>(i)] = f[i] / sigma_[i];
      for (int j = 0; j < m; ++j) {
        Eigen::Map<const Eigen::VectorXd> col(&xs[static_cast<size_t>(n + j * n)], n);
        Eigen::Map<Eigen::VectorXd> out(&dx[static_cast<size_t>(n + j * n)], n);
        out.noalias() = Js_ * col;
        if (j >= n) out += Jp.col(j - n).cwiseQuotient(sigma_);
      }
    };
    SegmentResult res;
    if (!run(rhs_scaled, x, s_a, s_b, res)) return res;
    y_end.resize(n);
    Phi.resize(n, m);
    for (int i = 0; i < n; ++i) y_end[i] = sigma_[i] * x[static_cast<size_t>(i)];
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < n; ++i)
        Phi(i, j) = x[static_cast<size_t>(n + j * n + i)] * sigma_[i] / (j < n ? sigma_[j] : 1.0);
    return res;
  }

  SegmentResult integrate_state(const SegmentProblem& p, double s_a, double s_b, const Eigen::VectorXd& y0,
                                Eigen::VectorXd& y_end) override {
    const int n = p.n_states();
    scales(p);
    State x(static_cast<size_t>(n), 0.0);
    for (int i = 0; i < n; ++i) x[static_cast<size_t>(i)] = y0[i] / sigma_[i];
    Eigen::VectorXd y(n), f(n);
    auto rhs = [&](const State& xs, State& dx, double s) {
      for (int i = 0; i < n; ++i) y[i] = sigma_[i] * xs[static_cast<size_t>(i)];
      if (int st = p.rhs(s, y.data(), f.data())) throw DomainExit{st, s};
      for (int i = 0; i < n; ++i) dx[static_cast<size_t>(i)] = f[i] / sigma_[i];
    };
    SegmentResult res;
    if (!run(rhs, x, s_a, s_b, res)) return res;
    y_end.resize(n);
    for (int i = 0; i < n; ++i) y_end[i] = sigma_[i] * x[static_cast<size_t>(i)];
    return res;
  }

  SegmentResult integrate_observe(const SegmentProblem& p, double s_a, double s_b,
                                  const Eigen::VectorXd& y0, const std::vector<double>& samples,
                                  Eigen::MatrixXd& states, Eigen::VectorXd& q) override {
    const int n = p.n_states(), nq = p.n_quadratures();
    scales(p);
    State x(static_cast<size_t>(n + nq), 0.0);
    for (int i = 0; i < n; ++i) x[static_cast<size_t>(i)] = y0[i] / sigma_[i];
    Eigen::VectorXd y(n), f(n), qd(std::max(1, nq));
    auto rhs = [&](const State& xs, State& dx, double s) {
      for (int i = 0; i < n; ++i) y[i] = sigma_[i] * xs[static_cast<size_t>(i)];
      if (int st = p.rhs(s, y.data(), f.data())) throw DomainExit{st, s};
      if (int st = p.integrands(s, y.data(), qd.data())) throw DomainExit{st, s};
      for (int i = 0; i < n; ++i) dx[static_cast<size_t>(i)] = f[i] / sigma_[i];
      for (int k = 0; k < nq; ++k) dx[static_cast<size_t>(n + k)] = qd[k] * kQuadratureScale;
    };
    states.resize(static_cast<Eigen::Index>(samples.size()), n);
    SegmentResult res;
    const double dir = s_b >= s_a ? 1.0 : -1.0;
    double s = s_a, carry = 0.0;
    for (size_t j = 0; j <= samples.size(); ++j) {
      const double target = j < samples.size() ? samples[j] : s_b;
      if (dir * (target - s) > 0) {
        if (!run(rhs, x, s, target, res, &carry)) return res;
        s = target;
      }
      if (j < samples.size())
        for (int i = 0; i < n; ++i) states(static_cast<Eigen::Index>(j), i) = sigma_[i] * x[static_cast<size_t>(i)];
    }
    q.resize(nq);
    for (int k = 0; k < nq; ++k) q[k] = x[static_cast<size_t>(n + k)] / kQuadratureScale;
    return res;
  }

 private:
  void scales(const SegmentProblem& p) {
    const int n = p.n_states();
    sigma_.resize(n);
    for (int i = 0; i < n; ++i)
      sigma_[i] = set_.atol.empty() ? 1.0 : set_.atol[static_cast<size_t>(i)] / set_.rtol;
  }

  /// Adaptive steps from s_a to s_b (exactly), at most max_steps accepted or rejected trials.
  /// `carry` (observe passes, which stop at every sample): the step size to start with, and on
  /// return the step the controller proposed last, so that a stop does not restart the step
  /// size from 1e-3 (a restart at each of 24 samples per segment made observe 15x a residual).
  template <class Rhs>
  bool run(Rhs& rhs, State& x, double s_a, double s_b, SegmentResult& res, double* carry = nullptr) {
    auto stepper = odeint::make_controlled(set_.rtol, set_.rtol, odeint::runge_kutta_fehlberg78<State>());
    const double dir = s_b >= s_a ? 1.0 : -1.0;
    double s = s_a, h = dir * std::min(1e-3, 0.1 * std::abs(s_b - s_a));
    if (carry && *carry != 0.0) h = dir * std::abs(*carry);
    double proposed = h;
    const long budget = step_budget(set_, span_budget_);
    const double h_min = collapsed_step(s_a, s_b);
    try {
      long trials = 0;
      while (dir * (s_b - s) > 1e-14 * std::max(1.0, std::abs(s_b))) {
        if (++trials > budget) {
          res.status = 1;
          res.s_fail = s;
          res.message = "odeint: more than " + std::to_string(budget) + " steps in one segment";
          return false;
        }
        const bool clipped = dir * (s + h - s_b) > 0.0;
        const double unclipped = h;
        if (clipped) h = s_b - s;
        if (stepper.try_step(rhs, x, s, h) == odeint::success) {
          ++res.steps;
          proposed = clipped ? unclipped : h;
        } else {
          proposed = h;
          if (std::abs(h) < h_min) {
            res.status = 1;
            res.s_fail = s;
            res.message = "odeint: the step size collapsed (h = " + std::to_string(h) + " at s0 = " + std::to_string(s) + ")";
            return false;
          }
        }
      }
      if (carry) *carry = proposed;
    } catch (const DomainExit& e) {
      res.status = e.status > 0 ? 1 : -1;
      res.s_fail = e.s;
      res.message = "the shell left its physical domain (no stretch gives the tension, or r <= 0)";
      return false;
    } catch (const std::exception& e) {
      res.status = 1;
      res.s_fail = s_a;
      res.message = std::string("odeint: ") + e.what();
      return false;
    }
    for (double v : x)
      if (!std::isfinite(v)) {
        res.status = 1;
        res.s_fail = s_b;
        res.message = "odeint: non-finite state";
        return false;
      }
    return true;
  }

  IntegratorSettings set_;
  Eigen::VectorXd sigma_;
  Eigen::MatrixXd Js_;
};

} // namespace

std::unique_ptr<SegmentIntegrator> make_odeint_integrator(const IntegratorSettings& settings) {
  return std::make_unique<OdeintIntegrator>(settings);
}

} // namespace afm::shooting

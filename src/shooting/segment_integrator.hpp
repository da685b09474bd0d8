#pragma once
// Integration of one shooting segment [s_a, s_b], with the sensitivity matrix
// Phi = d y(s_b) / d (y(s_a), params) for the multiple-shooting Jacobian, or with quadratures
// and samples for the observables; s_b < s_a integrates backward (towards a pole's start from
// the inside is unstable, so the south cap is integrated backward from its series start).
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>
#include <Eigen/Dense>
#include "shooting/segment_problem.hpp"

namespace afm::shooting {

/// Linear multistep family of CVODES (Boost.Odeint ignores it: always Runge-Kutta-Fehlberg 7(8)).
enum class Multistep { Bdf, Adams };

struct IntegratorSettings {
  double rtol = 1e-8;
  std::vector<double> atol;  ///< per state; empty: rtol for every state
  long max_steps = 20000;    ///< per segment; more is a failure (recoverable: Newton backs off)
  /// CVODES: the family for residual passes (states, quadratures) and for the Jacobian pass
  /// (states with forward sensitivities), and the largest order (0: the family's own, 5 / 12).
  /// Adams for the Jacobian passes too (fixed-point iteration on the states and sensitivities,
  /// error control on both): 1.2-2x faster than BDF with the dense solver on every benchmark
  /// case, the Jacobians as accurate (docs/benchmarks.md, issue 9 item 5).
  Multistep state_method = Multistep::Adams;
  Multistep sensitivity_method = Multistep::Adams;
  /// The fixed-point corrector's convergence coefficient in the Adams Jacobian passes
  /// (CVodeSetNonlinConvCoef). CVODES's 0.1 leaves a lipid shell's d F / d w0 1.5e-4 off the
  /// central difference of two curves (tests/test_curve_derivatives.cpp, limit 1e-4); 0.03 gives
  /// 3e-5 (BDF: 9e-5) for 7 % more time than 0.1.
  double sensitivity_nonlin_coef = 0.03;
  int max_order = 0;
  /// CVODES, Adams Jacobian passes: the sensitivities integrated in the state vector (one CVODES
  /// vector of n (1 + n + n_params) components, the error and convergence tests on the largest
  /// block's norm, as CVODES's own simultaneous corrector with sensitivity error control) instead
  /// of CVODES's forward-sensitivity module: 14-17 % less CPU per curve, curves the same to 2e-8
  /// of F_max (docs/benchmarks.md, issue 9 third round). Off until test_newton_reuse's tangent
  /// check, which holds only when the last solve happens to refresh its Jacobian, is settled.
  bool augmented_sensitivities = false;
  /// Tolerances of the residual passes relative to rtol / atol.
  double state_tolerance_ratio = 1.0;
  /// CVODES, Adams: integrate_states_batch integrates the segments of a pass in groups, each as
  /// one ODE in tau = (s - s_a) / (s_b - s_a) in [0, 1] (one vector of |G| n components, one
  /// start-up per group, each segment's error test on its own block's WRMS norm), the groups
  /// from the segments' steps in the last Jacobian pass (a pole segment that needs far more
  /// steps than the others runs alone). Off: the batch entry points loop over the per-segment
  /// ones.
  bool batch_segments = false;
  /// The same for integrate_sensitivities_batch (the Jacobian passes). Off: with one step
  /// sequence for all, every segment takes the steps of the most demanding one (the pole's, 4x
  /// the others' on a lipid shell), which costs more than the start-ups it saves
  /// (docs/benchmarks.md, issue 9 fourth round).
  bool batch_sensitivities = false;
};

/// One segment of a batch, integrated from s_a to s_b (s_b < s_a: backward).
struct SegmentSpan {
  double s_a = 0.0, s_b = 0.0;
  /// This segment's step budget (0: IntegratorSettings::max_steps; never above it). A batch
  /// integrated as one ODE takes the largest budget of its segments (0 if any has none).
  long max_steps = 0;
};

struct SegmentResult {
  int status = 0;            ///< 0 ok, > 0 recoverable failure, < 0 fatal
  std::string message;
  double s_fail = 0.0;       ///< where it failed
  long steps = 0;
  int segment = -1;          ///< batch: the segment that failed (-1: none, or not known)
  /// Batch passes that succeeded: each segment's steps (a group integrated as one ODE: the
  /// group's steps for each of its segments).
  std::vector<long> segment_steps;
};

/// The step budget of a span under the settings (see SegmentSpan::max_steps).
inline long step_budget(const IntegratorSettings& set, long span_budget) {
  return span_budget > 0 && span_budget < set.max_steps ? span_budget : set.max_steps;
}

/// The step-size collapse guard of every integration from s_a to s_b: a step shorter than
/// kCollapsedSteps units in the last place of the independent variable (16 eps max(|s_a|, |s_b|))
/// no longer moves s by a meaningful amount. An integrator whose step falls below it, which
/// happens when a trial state drives the solution towards a point where the right-hand side
/// blows up or leaves the model's domain (CVODES then cuts the step at every domain exit and
/// creeps towards the exit point until max_steps), fails at once, recoverably, instead.
inline double collapsed_step(double s_a, double s_b) {
  constexpr double kCollapsedSteps = 16.0;
  return kCollapsedSteps * std::numeric_limits<double>::epsilon() * std::max(std::abs(s_a), std::abs(s_b));
}

/// Runs one(i) -> SegmentResult for the segments i = 0..N-1 one after the other, summing their
/// steps (and keeping each segment's in segment_steps); the first failure ends the pass, naming
/// its segment, with the steps taken so far.
template <class One>
SegmentResult one_after_another(size_t N, One&& one) {
  SegmentResult total;
  total.segment_steps.assign(N, 0);
  for (size_t i = 0; i < N; ++i) {
    SegmentResult r = one(i);
    total.steps += r.steps;
    if (r.status != 0) {
      r.segment = static_cast<int>(i);
      r.steps = total.steps;
      return r;
    }
    total.segment_steps[i] = r.steps;
  }
  return total;
}

class SegmentIntegrator {
 public:
  virtual ~SegmentIntegrator() = default;
  /// y_end = y(s_b) from y(s_a) = y0 alone: what a residual evaluation needs.
  virtual SegmentResult integrate_state(const SegmentProblem& p, double s_a, double s_b,
                                        const Eigen::VectorXd& y0, Eigen::VectorXd& y_end) = 0;
  /// y_end = y(s_b) from y(s_a) = y0; Phi (n x (n + n_params)) = d y_end / d (y0, params).
  virtual SegmentResult integrate_sensitivities(const SegmentProblem& p, double s_a, double s_b,
                                                const Eigen::VectorXd& y0, Eigen::VectorXd& y_end,
                                                Eigen::MatrixXd& Phi) = 0;
  /// y(s) at each s of `samples` (between s_a and s_b, ordered from s_a; one row each) and
  /// the quadratures q = int_{s_a}^{s_b} integrands ds (negative lengths for backward runs).
  virtual SegmentResult integrate_observe(const SegmentProblem& p, double s_a, double s_b,
                                          const Eigen::VectorXd& y0,
                                          const std::vector<double>& samples,
                                          Eigen::MatrixXd& states, Eigen::VectorXd& q) = 0;
  /// The segments of one pass, each from its own start y0[i] (independent initial-value
  /// problems): y_end[i] = y_i(spans[i].s_b). The first failure fails the batch (status, segment,
  /// s_fail). This default integrates them one after the other with integrate_state.
  virtual SegmentResult integrate_states_batch(const SegmentProblem& p, const std::vector<SegmentSpan>& spans,
                                               const std::vector<Eigen::VectorXd>& y0,
                                               std::vector<Eigen::VectorXd>& y_end);
  /// As integrate_states_batch, with Phi[i] = d y_end[i] / d (y0[i], params) (n x (n + n_params));
  /// the default loops over integrate_sensitivities.
  virtual SegmentResult integrate_sensitivities_batch(const SegmentProblem& p, const std::vector<SegmentSpan>& spans,
                                                      const std::vector<Eigen::VectorXd>& y0,
                                                      std::vector<Eigen::VectorXd>& y_end,
                                                      std::vector<Eigen::MatrixXd>& Phi);

 protected:
  /// The step budget of the per-segment integration under way (SegmentSpan::max_steps, 0: none),
  /// set by the batch entry points around each segment they integrate alone.
  long span_budget_ = 0;
  class BudgetScope {
   public:
    BudgetScope(long& budget, long value) : budget_(budget) { budget_ = value; }
    ~BudgetScope() { budget_ = 0; }
    BudgetScope(const BudgetScope&) = delete;
    BudgetScope& operator=(const BudgetScope&) = delete;

   private:
    long& budget_;
  };
};

std::unique_ptr<SegmentIntegrator> make_cvodes_integrator(const IntegratorSettings& settings);
std::unique_ptr<SegmentIntegrator> make_odeint_integrator(const IntegratorSettings& settings);

/// "cvodes": Adams-Moulton with fixed-point iteration (or BDF with a dense direct solver), analytic
/// sensitivity right-hand side.
/// "odeint": Boost.Odeint Runge-Kutta-Fehlberg 7(8) on the state and variational equations.
std::unique_ptr<SegmentIntegrator> make_integrator(const std::string& name,
                                                   const IntegratorSettings& settings);

} // namespace afm::shooting

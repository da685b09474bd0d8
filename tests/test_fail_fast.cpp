// Integrations that cannot finish fail fast and recoverably, with both integrators: a solution
// running into a domain exit or a blow-up ends at the step-size collapse guard
// (shooting::collapsed_step) instead of creeping towards the singular point for max_steps steps,
// and a span's step budget (SegmentSpan::max_steps, the shooting solver's trial budget) ends a
// pass that needs more steps.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "model/model.hpp"
#include "problems/cases.hpp"
#include "shooting/segment_integrator.hpp"
#include "shooting/shell_equations.hpp"

using namespace afm;

namespace {

/// y' = y^2 (y(0) = 1: y = 1 / (1 - s), singular at s = 1), with the domain y < y_max: beyond
/// it the right-hand side fails recoverably, as the shell's closure does where r <= 0.
class BlowUp final : public shooting::SegmentProblem {
 public:
  explicit BlowUp(double y_max) : y_max_(y_max) {}
  int n_states() const override { return 1; }
  int n_params() const override { return 0; }
  int n_quadratures() const override { return 0; }
  int rhs(double, const double* y, double* ydot) const override {
    if (!(y[0] < y_max_)) return 1;
    ydot[0] = y[0] * y[0];
    return 0;
  }
  int jacobian(double, const double* y, double* J, double*) const override {
    if (!(y[0] < y_max_)) return 1;
    J[0] = 2.0 * y[0];
    return 0;
  }
  int integrands(double, const double*, double*) const override { return 0; }

 private:
  double y_max_;
};

/// y'' = -w^2 y as a first-order system: ~w / (2 pi) oscillations per unit length to resolve.
class Oscillator final : public shooting::SegmentProblem {
 public:
  explicit Oscillator(double w) : w_(w) {}
  int n_states() const override { return 2; }
  int n_params() const override { return 0; }
  int n_quadratures() const override { return 0; }
  int rhs(double, const double* y, double* ydot) const override {
    ydot[0] = y[1];
    ydot[1] = -w_ * w_ * y[0];
    return 0;
  }
  int jacobian(double, const double*, double* J, double*) const override {
    J[0] = 0.0;
    J[1] = -w_ * w_;
    J[2] = 1.0;
    J[3] = 0.0;
    return 0;
  }
  int integrands(double, const double*, double*) const override { return 0; }

 private:
  double w_;
};

const char* const kIntegrators[] = {"cvodes", "odeint"};

} // namespace

TEST(FailFast, ADomainExitEndsTheIntegrationRecoverablyAndSoon) {
  // the domain ends at y = 1e6, s = 1 - 1e-6: CVODES cuts its step at every exit and used to
  // creep towards it until max_steps (20000)
  const BlowUp p(1e6);
  for (const char* name : kIntegrators) {
    shooting::IntegratorSettings is;
    auto integ = shooting::make_integrator(name, is);
    Eigen::VectorXd y0 = Eigen::VectorXd::Ones(1), y_end;
    const shooting::SegmentResult r = integ->integrate_state(p, 0.0, 2.0, y0, y_end);
    EXPECT_GT(r.status, 0) << name;
    EXPECT_NEAR(r.s_fail, 1.0, 1e-3) << name;
    EXPECT_LT(r.steps, 2000) << name << ": " << r.message;
  }
}

TEST(FailFast, ABlowUpInsideTheDomainEndsAtTheStepSizeCollapseGuard) {
  const BlowUp p(HUGE_VAL); // no domain exit: y -> inf at s = 1
  for (const char* name : kIntegrators) {
    shooting::IntegratorSettings is;
    auto integ = shooting::make_integrator(name, is);
    Eigen::VectorXd y0 = Eigen::VectorXd::Ones(1), y_end;
    const shooting::SegmentResult r = integ->integrate_state(p, 0.0, 2.0, y0, y_end);
    EXPECT_GT(r.status, 0) << name;
    EXPECT_NEAR(r.s_fail, 1.0, 1e-3) << name;
    EXPECT_LT(r.steps, 2000) << name << ": " << r.message;
  }
}

TEST(FailFast, ASpanStepBudgetFailsThePassRecoverably) {
  const Oscillator p(200.0); // ~30 oscillations on [0, 1]
  for (const char* name : kIntegrators) {
    for (bool batched : {false, true}) {
      shooting::IntegratorSettings is;
      is.batch_segments = batched;
      auto integ = shooting::make_integrator(name, is);
      const std::vector<Eigen::VectorXd> y0 = {Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(0.0, 1.0)};
      std::vector<Eigen::VectorXd> y_end;
      std::vector<shooting::SegmentSpan> spans = {{0.0, 1.0}, {1.0, 0.0}};
      const shooting::SegmentResult free = integ->integrate_states_batch(p, spans, y0, y_end);
      ASSERT_EQ(free.status, 0) << name;
      ASSERT_EQ(free.segment_steps.size(), 2u) << name;
      EXPECT_GT(free.segment_steps[1], 100) << name; // the budget below is far too small
      EXPECT_NEAR(y_end[0](0), std::cos(200.0), 1e-5) << name;
      for (auto& sp : spans) sp.max_steps = 50;
      const shooting::SegmentResult capped = integ->integrate_states_batch(p, spans, y0, y_end);
      EXPECT_GT(capped.status, 0) << name << (batched ? " batched" : "");
      EXPECT_LE(capped.steps, 50) << name << (batched ? " batched" : "");
    }
  }
}

TEST(FailFast, AMeridionalTensionBeyondTheBoundIsADomainExit) {
  // a state on the unloaded sphere at s0 = 0.7 whose n_r gives tau_s + g = tau: inside the bound
  // the closure holds (and gives that tension), beyond it the state is a domain exit, on double
  // and on the Jacobian passes' Dual<9> alike
  const model::Model m = model::make_model(testcases::soft_shell(model::LawKind::MooneyRivlin));
  using D = Dual<shooting::N_STATES + shooting::N_PARAMS>;
  const double s0 = 0.7;
  for (double tau : {0.5 * shooting::max_tension_hat, -0.5 * shooting::max_tension_hat,
                     2.0 * shooting::max_tension_hat, -2.0 * shooting::max_tension_hat, 1e7, -1e7}) {
    double y[shooting::N_STATES] = {std::sin(s0), 1.0 + std::cos(s0), s0, 0.0, 0.0, 0.0, 1.0};
    y[shooting::NR] = tau * y[shooting::R] / std::cos(s0);
    const bool inside = std::abs(tau) <= shooting::max_tension_hat;
    shooting::Closure<double> c;
    const double zcs = 2.2;
    ASSERT_EQ(shooting::close_state<double>(m, s0, y, zcs, c), inside ? 0 : 1) << tau;
    if (inside) EXPECT_NEAR(c.tau_s + c.g, tau, 1e-12 * std::abs(tau)) << tau;
    D yd[shooting::N_STATES];
    for (int i = 0; i < shooting::N_STATES; ++i) yd[i] = D::variable(y[i], i);
    shooting::Closure<D> cd;
    EXPECT_EQ(shooting::close_state<D>(m, s0, yd, D::variable(zcs, shooting::N_STATES + 1), cd), inside ? 0 : 1)
        << tau;
  }
}

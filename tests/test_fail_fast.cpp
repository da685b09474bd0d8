// Integrations that cannot finish fail fast and recoverably, with both integrators: a solution
// running into a domain exit or a blow-up ends at the step-size collapse guard
// (shooting::collapsed_step) instead of creeping towards the singular point for max_steps steps,
// and a span's step budget (SegmentSpan::max_steps, the shooting solver's trial budget) ends a
// pass that needs more steps.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "shooting/segment_integrator.hpp"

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

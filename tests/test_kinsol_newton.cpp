// The Newton driver around KINSOL (shooting/kinsol_newton.hpp) on equations whose Newton
// iterations are known in closed form: a divergence test that ends a runaway attempt early, and
// leaves alone an iteration whose residual grows before it converges; Broyden's updates of a
// stale Jacobian, which end a linear system's iteration within 2n steps.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "shooting/kinsol_newton.hpp"

using namespace afm;

namespace {

/// f(x) = 0 for one unknown, with its exact derivative; no cached Jacobian (full Newton).
class Scalar final : public shooting::NewtonSystem {
 public:
  Scalar(std::function<double(double)> f, std::function<double(double)> df) : f_(std::move(f)), df_(std::move(df)) {}
  int residual(const Eigen::VectorXd& x, Eigen::VectorXd& F) override {
    F.resize(1);
    F(0) = f_(x(0));
    return 0;
  }
  int jacobian(const Eigen::VectorXd& x, bool, Eigen::MatrixXd& J) override {
    J.resize(1, 1);
    J(0, 0) = df_(x(0));
    return 0;
  }
  bool has_cached_jacobian() const override { return false; }

 private:
  std::function<double(double)> f_, df_;
};

shooting::NewtonSettings trial_settings(double divergence_factor) {
  shooting::NewtonSettings s;
  s.fnormtol = 1e-10;
  s.line_search_last = false; // as for a trial: full Newton steps only
  s.divergence_factor = divergence_factor;
  return s;
}

} // namespace

TEST(KinsolNewton, ARunawayAttemptEndsAtTheDivergenceFactor) {
  // f = cbrt(x): Newton maps x to -2 x, so |f| grows by 2^(1/3) per iteration from x0 = 1 and
  // passes 2 |f(x0)| at the 4th iterate (2^(4/3) = 2.52); without the test all 12 run
  Scalar cube_root([](double x) { return std::cbrt(x); },
                   [](double x) { return 1.0 / (3.0 * std::cbrt(x) * std::cbrt(x)); });
  for (double factor : {0.0, 2.0}) {
    shooting::NewtonFactorisation fz;
    Eigen::VectorXd x = Eigen::VectorXd::Constant(1, 1.0);
    const path::SolveSummary r = shooting::kinsol_solve(cube_root, x, trial_settings(factor), fz, nullptr);
    EXPECT_FALSE(r.ok);
    if (factor > 0.0) {
      EXPECT_LE(r.iterations, 4) << r.message;
      EXPECT_NE(r.message.find("diverging"), std::string::npos) << r.message;
    } else {
      EXPECT_EQ(r.iterations, shooting::NewtonSettings{}.full_step_iterations) << r.message;
    }
  }
}

TEST(KinsolNewton, AResidualThatGrowsLessThanTheFactorBeforeConvergingIsKept) {
  // f = x^3 - 8 from x0 = 1: the first Newton step lands at 10/3, where |f| = 29.0, 4.1 x its
  // start, and the iteration then converges to 2; a factor of 10 lets it, a factor of 2 not
  Scalar cubic([](double x) { return x * x * x - 8.0; }, [](double x) { return 3.0 * x * x; });
  for (double factor : {10.0, 2.0}) {
    shooting::NewtonFactorisation fz;
    Eigen::VectorXd x = Eigen::VectorXd::Constant(1, 1.0);
    const path::SolveSummary r = shooting::kinsol_solve(cubic, x, trial_settings(factor), fz, nullptr);
    EXPECT_EQ(r.ok, factor == 10.0) << factor << ": " << r.message;
    if (r.ok) EXPECT_NEAR(x(0), 2.0, 1e-9);
  }
}

namespace {

/// F(x) = A x - b, linear, whose cached Jacobian is a wrong one, B0: modified Newton from B0
/// alone converges linearly with the rate of I - B0^-1 A; good Broyden ends in at most 2n
/// iterations on a linear system (Gay, SIAM J. Numer. Anal. 16, 1979).
class StaleLinear final : public shooting::NewtonSystem {
 public:
  StaleLinear(Eigen::MatrixXd A, Eigen::MatrixXd B0, Eigen::VectorXd b)
      : A_(std::move(A)), B0_(std::move(B0)), b_(std::move(b)) {}
  int residual(const Eigen::VectorXd& x, Eigen::VectorXd& F) override {
    F = A_ * x - b_;
    return 0;
  }
  int jacobian(const Eigen::VectorXd&, bool fresh, Eigen::MatrixXd& J) override {
    J = fresh ? A_ : B0_;
    return 0;
  }
  bool has_cached_jacobian() const override { return true; }
  Eigen::VectorXd root() const { return A_.lu().solve(b_); }

 private:
  Eigen::MatrixXd A_, B0_;
  Eigen::VectorXd b_;
};

} // namespace

TEST(KinsolNewton, BroydenUpdatesEndAStaleLinearIterationWithin2nSteps) {
  const int n = 4;
  Eigen::MatrixXd A(n, n);
  A << 4, 1, 0, 0.5, 1, 3, 0.5, 0, 0, 0.5, 2, 0.3, 0.5, 0, 0.3, 1;
  // B0 = A with its diagonal off by +-20 %: the iteration on B0 alone gains a factor ~0.3 a step
  Eigen::MatrixXd B0 = A;
  for (int i = 0; i < n; ++i) B0(i, i) *= (i % 2 ? 0.8 : 1.2);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, 1.0, -2.0);
  StaleLinear sys(A, B0, b);
  shooting::NewtonSettings s;
  s.fnormtol = 1e-10;
  s.reuse_iterations = 60;
  s.reuse_setup_interval = 1000; // B0 throughout: no refresh by count
  s.refresh_reduction = 0.95;    // nor by the residual monitor while an iteration gains 5 %
  s.full_steps_first = false;
  s.line_search_last = false;
  int its[2] = {0, 0};
  for (bool broyden : {false, true}) {
    s.broyden = broyden;
    shooting::NewtonFactorisation fz;
    shooting::NewtonReport report;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    const path::SolveSummary r = shooting::kinsol_solve(sys, x, s, fz, &report);
    ASSERT_TRUE(r.ok) << broyden << ": " << r.message;
    EXPECT_EQ(report.jacobians, 0) << "the attempt ran on B0 and its updates alone";
    EXPECT_LT((x - sys.root()).cwiseAbs().maxCoeff(), 1e-9);
    // attempt 1 iterates on to reuse_target x fnormtol
    EXPECT_LE(r.residual, s.reuse_target * s.fnormtol);
    its[broyden] = r.iterations;
    std::printf("broyden %d: %d iterations, %d fresh Jacobians, residual %.2e\n", broyden, r.iterations, report.jacobians, r.residual);
  }
  EXPECT_GT(its[0], 2 * n) << "the premise: the stale iteration alone is slow";
  EXPECT_LE(its[1], 2 * n);
}

namespace {

/// StaleLinear's equations with a deterministic noise of amplitude eps on every residual, its
/// phase changing completely between iterates 1e-13 apart (a residual pass's integration
/// noise): below ~eps no iteration gains anything.
class NoisyStaleLinear final : public shooting::NewtonSystem {
 public:
  NoisyStaleLinear(StaleLinear& base, double eps) : base_(base), eps_(eps) {}
  int residual(const Eigen::VectorXd& x, Eigen::VectorXd& F) override {
    base_.residual(x, F);
    for (Eigen::Index i = 0; i < F.size(); ++i) F(i) += eps_ * std::sin(1e14 * x.sum() + 1.7 * static_cast<double>(i));
    return 0;
  }
  int jacobian(const Eigen::VectorXd& x, bool fresh, Eigen::MatrixXd& J) override { return base_.jacobian(x, fresh, J); }
  bool has_cached_jacobian() const override { return true; }

 private:
  StaleLinear& base_;
  double eps_;
};

} // namespace

TEST(KinsolNewton, IteratingPastTheToleranceEndsAtTheNoiseFloorWithoutAFreshJacobian) {
  // Noise 3e-11 against fnormtol 1e-10 and reuse_target 0.1: the target 1e-11 is below the
  // noise, so attempt 1 must end at its best iterate (under the tolerance) once an iteration
  // fails to halve the residual, before the residual monitor asks for a fresh Jacobian
  // (refresh_reduction 0.95) or the iteration limit is reached.
  const int n = 4;
  Eigen::MatrixXd A(n, n);
  A << 4, 1, 0, 0.5, 1, 3, 0.5, 0, 0, 0.5, 2, 0.3, 0.5, 0, 0.3, 1;
  Eigen::MatrixXd B0 = A;
  for (int i = 0; i < n; ++i) B0(i, i) *= (i % 2 ? 0.8 : 1.2);
  StaleLinear exact(A, B0, Eigen::VectorXd::LinSpaced(n, 1.0, -2.0));
  NoisyStaleLinear sys(exact, 3e-11);
  shooting::NewtonSettings s;
  s.fnormtol = 1e-10;
  s.reuse_iterations = 60;
  s.reuse_setup_interval = 1000;
  s.refresh_reduction = 0.95;
  s.full_steps_first = false;
  s.line_search_last = false;
  shooting::NewtonFactorisation fz;
  shooting::NewtonReport report;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  const path::SolveSummary r = shooting::kinsol_solve(sys, x, s, fz, &report);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_GT(r.residual, s.reuse_target * s.fnormtol) << "the premise: the target is below the noise";
  EXPECT_EQ(report.jacobians, 0) << "ended before the residual monitor's refresh";
  EXPECT_LE(r.residual, s.fnormtol);
  EXPECT_LT(r.iterations, s.reuse_iterations);
  Eigen::VectorXd F;
  sys.residual(x, F);
  EXPECT_DOUBLE_EQ(F.cwiseAbs().maxCoeff(), r.residual) << "the returned point is the best iterate";
  EXPECT_LT((x - exact.root()).cwiseAbs().maxCoeff(), 1e-9);
  std::printf("noise floor: %d iterations, residual %.2e\n", r.iterations, r.residual);
}

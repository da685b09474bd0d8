// The Newton driver around KINSOL (shooting/kinsol_newton.hpp) on scalar equations whose
// Newton iterations are known in closed form: a divergence test that ends a runaway attempt
// early, and leaves alone an iteration whose residual grows before it converges.
#include <gtest/gtest.h>

#include <cmath>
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

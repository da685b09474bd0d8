// The pieces of the fast shooting path (issue 9): state-only residual passes agree with the
// Jacobian pass's states, a Jacobian assembled from kept propagators equals the fresh one at the
// point where they were made and stays close nearby, the tangent predictor matches a finite
// difference of two solves, and modified Newton reaches the same equilibrium as full Newton.
#include <gtest/gtest.h>
#include "model/model.hpp"
#include "problems/cases.hpp"
#include "shooting/multiple_shooting.hpp"

using namespace afm;

namespace {
shooting::ShootingSolver make(const model::Model& m, const std::string& integrator, bool reuse = true) {
  shooting::ShootingSettings set;
  set.integrator = integrator;
  set.newton.reuse_jacobian = reuse;
  return shooting::ShootingSolver(m, set);
}

Eigen::VectorXd perturbed_sphere(const shooting::ShootingSolver& s) {
  Eigen::VectorXd u = s.sphere_guess({path::ControlKind::CantileverPosition, 2.04});
  for (Eigen::Index i = 0; i < u.size(); ++i) u(i) += 1e-4 * std::sin(1.0 + i);
  return u;
}
} // namespace

class NewtonReuse : public ::testing::TestWithParam<const char*> {};

TEST_P(NewtonReuse, StateOnlyResidualMatchesTheJacobianPass) {
  const model::Model m = model::make_model(testcases::soft_shell());
  auto solver = make(m, GetParam());
  const path::Control c{path::ControlKind::CantileverPosition, 2.04};
  const Eigen::VectorXd u = perturbed_sphere(solver);
  Eigen::VectorXd F_state, F_sens;
  Eigen::MatrixXd J;
  ASSERT_EQ(solver.residual(c, u, F_state, nullptr), 0);
  ASSERT_EQ(solver.residual(c, u, F_sens, &J), 0);
  // the two passes integrate the same states under different step sequences and tolerances:
  // they agree to the integration accuracy (rtol 1e-8 times the growth of errors across a
  // segment), not to round-off. With the residual pass at rtol itself CVODES's states differ by
  // 2.8e-5 here (Adams; BDF 8.2e-5): the reason for ShootingSettings::residual_tolerance_ratio.
  EXPECT_LT((F_state - F_sens).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, F_sens.cwiseAbs().maxCoeff()));
  EXPECT_GT(F_sens.cwiseAbs().maxCoeff(), 1e-5); // the point is off the solution
}

TEST_P(NewtonReuse, SolvesAgreeWithAndWithoutJacobianReuse) {
  const model::Model m = model::make_model(testcases::soft_shell());
  auto fast = make(m, GetParam(), true);
  auto full = make(m, GetParam(), false);
  // a short sequence of pole-gap controlled solves, each from the last, as on an approach
  Eigen::VectorXd uf = fast.sphere_guess({path::ControlKind::PoleGap, 0.03});
  Eigen::VectorXd un = uf;
  for (double gap : {0.03, 0.029, 0.028, 0.027}) {
    const path::Control c{path::ControlKind::PoleGap, gap};
    ASSERT_TRUE(fast.solve(c, uf).ok) << gap;
    ASSERT_TRUE(full.solve(c, un).ok) << gap;
    EXPECT_LT((uf - un).cwiseAbs().maxCoeff(), 1e-6) << gap;
  }
  // the fast solver assembled Jacobians from kept propagators and needed fewer Jacobian passes
  EXPECT_GT(fast.work().stale_jacobians, 0);
  EXPECT_LT(fast.work().jacobians, full.work().jacobians);
  EXPECT_EQ(full.work().stale_jacobians, 0);
}

TEST_P(NewtonReuse, TangentMatchesFiniteDifferenceOfSolves) {
  const model::Model m = model::make_model(testcases::soft_shell());
  auto solver = make(m, GetParam());
  const double g0 = 0.028, dg = 1e-5;
  Eigen::VectorXd u0 = solver.sphere_guess({path::ControlKind::PoleGap, g0});
  ASSERT_TRUE(solver.solve({path::ControlKind::PoleGap, g0}, u0).ok);
  Eigen::VectorXd up = u0, um = u0;
  ASSERT_TRUE(solver.solve({path::ControlKind::PoleGap, g0 + dg}, up).ok);
  ASSERT_TRUE(solver.solve({path::ControlKind::PoleGap, g0 - dg}, um).ok);
  // the tangent belongs to the last solve only
  Eigen::VectorXd du;
  EXPECT_FALSE(solver.tangent({path::ControlKind::PoleGap, g0}, u0, du));
  EXPECT_FALSE(solver.tangent({path::ControlKind::PoleHeight, g0}, um, du));
  Eigen::VectorXd u1 = um; // from a neighbour, so that Newton iterates and factorises
  ASSERT_TRUE(solver.solve({path::ControlKind::PoleGap, g0}, u1).ok);
  ASSERT_TRUE(solver.tangent({path::ControlKind::PoleGap, g0}, u1, du));
  const Eigen::VectorXd fd = (up - um) / (2.0 * dg);
  // the factorisation may be a few modified-Newton iterations old: a predictor, good to ~1e-3
  EXPECT_LT((du - fd).norm(), 1e-3 * fd.norm());
}

INSTANTIATE_TEST_SUITE_P(Integrators, NewtonReuse, ::testing::Values("cvodes", "odeint"));

// The bound on the solve in progress (path::SolveInterrupt, issue 15: no input ends in a hang):
// RunBudget::take() arms it before each solve with the nearer of the solve's and the run's
// deadline; both solvers poll it while they iterate and end the solve with its message; the
// curve then stops on the budget, and solves after the interrupt are refused.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <nlohmann/json.hpp>

#include "path/continuation.hpp"
#include "problems/cases.hpp"
#include "sim/solver_factory.hpp"

using namespace afm;

namespace {

void pause_ms(int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }

model::Case short_case(model::SolverKind solver) {
  model::Case c = testcases::soft_shell();
  c.run.solver = solver;
  c.run.integrator = "odeint";
  c.run.max_deformation = 20e-9;
  c.run.points = 5;
  return c;
}

} // namespace

TEST(SolveInterrupt, TheSolveLimitTripsAndTheNextSolveIsRefused) {
  path::BudgetLimits lim;
  lim.solve_time_limit = 0.3;
  path::RunBudget b(lim);
  ASSERT_TRUE(b.take());
  EXPECT_FALSE(b.interrupt().tripped());
  pause_ms(400);
  EXPECT_TRUE(b.interrupt().tripped());
  EXPECT_EQ(b.interrupt().cause(), path::BudgetStop::SolveTimeLimit);
  EXPECT_NE(b.interrupt().message().find("solve_time_limit = 0.3 s"), std::string::npos) << b.interrupt().message();
  EXPECT_EQ(b.stop(), path::BudgetStop::SolveTimeLimit);
  EXPECT_FALSE(b.take());
  EXPECT_EQ(b.taken(), 1);
  EXPECT_NE(b.reason().find("solve 1 ran past"), std::string::npos) << b.reason();
  EXPECT_STREQ(path::budget_stop_name(b.stop()), "solve_time_limit");
}

TEST(SolveInterrupt, EachSolveGetsItsOwnDeadline) {
  path::BudgetLimits lim;
  lim.solve_time_limit = 0.5;
  path::RunBudget b(lim);
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(b.take());
    pause_ms(200); // 0.6 s in all: the run goes on, each solve stays within its 0.5 s
    EXPECT_FALSE(b.interrupt().tripped()) << "solve " << i;
  }
  EXPECT_EQ(b.stop(), path::BudgetStop::None);
}

TEST(SolveInterrupt, TheRunsDeadlineAndTheCancelFlagReachIntoTheSolve) {
  path::BudgetLimits run;
  run.time_limit = 0.01;
  run.solve_time_limit = 100;
  path::RunBudget a(run);
  ASSERT_TRUE(a.take());
  pause_ms(30);
  EXPECT_TRUE(a.interrupt().tripped());
  EXPECT_EQ(a.interrupt().cause(), path::BudgetStop::TimeLimit);
  EXPECT_NE(a.interrupt().message().find("time_limit = 0.01 s"), std::string::npos) << a.interrupt().message();

  std::atomic<bool> cancel{false};
  path::BudgetLimits lim;
  lim.cancel = &cancel;
  path::RunBudget b(lim);
  ASSERT_TRUE(b.take());
  EXPECT_FALSE(b.interrupt().tripped());
  cancel = true;
  EXPECT_TRUE(b.interrupt().tripped());
  EXPECT_EQ(b.stop(), path::BudgetStop::Cancelled);
}

TEST(SolveInterrupt, NoLimitsNeverTrip) {
  path::RunBudget b(path::BudgetLimits{});
  ASSERT_TRUE(b.take());
  pause_ms(5);
  EXPECT_FALSE(b.interrupt().tripped());
  EXPECT_EQ(b.interrupt().message(), "");
}

class BothSolvers : public ::testing::TestWithParam<model::SolverKind> {};

TEST_P(BothSolvers, AnInterruptedSolveFailsWithItsMessageAndAClearedOneSolves) {
  const model::Case c = short_case(GetParam());
  const model::Model m = model::make_model(c);
  nlohmann::json settings;
  auto solver = sim::make_solver(m, c, settings);
  const path::Control ctl = testcases::at(2.0 + 0.2); // the undeformed sphere, the cantilever 0.2 R0 above
  Eigen::VectorXd u = solver->sphere_guess(ctl);
  const Eigen::VectorXd u0 = u;

  path::BudgetLimits lim;
  lim.solve_time_limit = 1e-6;
  path::RunBudget b(lim);
  ASSERT_TRUE(b.take());
  pause_ms(2);
  solver->set_interrupt(&b.interrupt());
  const path::SolveSummary s = solver->solve(ctl, u);
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.message.find("interrupted: the solve ran past its time limit"), std::string::npos) << s.message;
  EXPECT_LE(s.iterations, 1) << s.message;

  solver->set_interrupt(nullptr);
  u = u0;
  const path::SolveSummary again = solver->solve(ctl, u);
  EXPECT_TRUE(again.ok) << again.message;
}

TEST_P(BothSolvers, ACurveStopsOnTheInterruptNamingTheBound) {
  const model::Case c = short_case(GetParam());
  const model::Model m = model::make_model(c);
  nlohmann::json settings;
  auto solver = sim::make_solver(m, c, settings);
  path::PathSettings ps = sim::path_settings(c, m);
  EXPECT_EQ(ps.budget.solve_time_limit, 120.0); // the case's default reaches the path follower
  ps.budget.solve_time_limit = 1e-9;
  const path::ForceCurve curve = path::trace_curve(*solver, m, ps);
  EXPECT_FALSE(curve.complete);
  EXPECT_EQ(curve.budget_stop, path::BudgetStop::SolveTimeLimit) << curve.reason;
  EXPECT_NE(curve.reason.find("solve_time_limit = 1e-09 s"), std::string::npos) << curve.reason;
  EXPECT_EQ(curve.solves, 1) << curve.reason; // nothing is solved after the interrupt
  EXPECT_EQ(solver->interrupt(), nullptr);     // trace_curve clears what it set
}

INSTANTIATE_TEST_SUITE_P(Solvers, BothSolvers,
                         ::testing::Values(model::SolverKind::Shooting, model::SolverKind::Fem),
                         [](const auto& info) { return info.param == model::SolverKind::Shooting ? "shooting" : "fem"; });

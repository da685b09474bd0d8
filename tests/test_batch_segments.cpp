// CVODES's batched segment passes (IntegratorSettings::batch_segments: all segments of a pass
// as one ODE in tau in [0, 1]) against the same segments integrated one after the other: end
// states and propagators to rtol-level agreement, the backward segment included, and a failure
// in one segment reported as that segment's.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "model/model.hpp"
#include "problems/cases.hpp"
#include "shooting/multiple_shooting.hpp"
#include "shooting/segment_integrator.hpp"
#include "shooting/shell_system.hpp"

using namespace afm;

namespace {

/// Largest |a - b| / (|b| + scale) over the entries.
double rel_diff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& scale) {
  return ((a - b).cwiseAbs().array() / (b.cwiseAbs() + scale).array()).maxCoeff();
}

} // namespace

TEST(BatchSegments, SameEndStatesAndPropagatorsAsOneAfterTheOther) {
  const model::Model m = model::make_model(testcases::soft_shell());
  shooting::ShootingSettings set;
  set.force_pole_to_pole = true;
  const shooting::ShootingSolver solver(m, set);
  Eigen::VectorXd u = solver.sphere_guess({path::ControlKind::CantileverPosition, 2.04});
  for (Eigen::Index i = 0; i < u.size(); ++i) u(i) *= 1.0 + 1e-3 * std::sin(1.0 + i);
  shooting::ShellSystem sys(m);
  sys.set_parameters(u(3), u(4));
  // the interior segments from the guess's node states (the pole segments start from series
  // the solver keeps to itself), and the last one backward from its end node
  const auto& nodes = solver.nodes();
  const int N = static_cast<int>(nodes.size()) - 1;
  const Eigen::Index n_global = 8;
  std::vector<shooting::SegmentSpan> spans;
  std::vector<Eigen::VectorXd> y0;
  for (int k = 1; k + 1 < N; ++k) {
    spans.push_back({nodes[static_cast<size_t>(k)], nodes[static_cast<size_t>(k) + 1]});
    y0.push_back(u.segment(n_global + shooting::N_STATES * (k - 1), shooting::N_STATES));
  }
  spans.push_back({nodes[static_cast<size_t>(N) - 1], nodes[static_cast<size_t>(N) - 2]});
  y0.push_back(u.segment(n_global + shooting::N_STATES * (N - 2), shooting::N_STATES));
  ASSERT_GE(spans.size(), 3u);

  shooting::IntegratorSettings is;
  is.rtol = 1e-8;
  is.state_tolerance_ratio = 1e-3;
  auto one_by_one = shooting::make_cvodes_integrator(is);
  is.batch_segments = true;
  is.batch_sensitivities = true;
  auto batched = shooting::make_cvodes_integrator(is);

  std::vector<Eigen::VectorXd> ys, yb, ys_sens, yb_sens;
  std::vector<Eigen::MatrixXd> Phis, Phib;
  const shooting::SegmentResult rs = one_by_one->integrate_states_batch(sys, spans, y0, ys);
  ASSERT_EQ(rs.status, 0);
  ASSERT_EQ(one_by_one->integrate_sensitivities_batch(sys, spans, y0, ys_sens, Phis).status, 0);
  ASSERT_EQ(batched->integrate_sensitivities_batch(sys, spans, y0, yb_sens, Phib).status, 0);
  // after a batched Jacobian pass, all segments in one group
  const shooting::SegmentResult rb = batched->integrate_states_batch(sys, spans, y0, yb);
  ASSERT_EQ(rb.status, 0) << rb.message;
  EXPECT_LT(rb.steps, rs.steps);
  // and against a reference at 1e-13: the batch, whose steps serve its most demanding
  // segment, is no less accurate than the segments alone (measured 1.8e-9 against 4.2e-8)
  shooting::IntegratorSettings ref_set;
  ref_set.rtol = 1e-13;
  std::vector<Eigen::VectorXd> yr;
  ASSERT_EQ(shooting::make_cvodes_integrator(ref_set)->integrate_states_batch(sys, spans, y0, yr).status, 0);
  ASSERT_EQ(yb.size(), spans.size());
  ASSERT_EQ(Phib.size(), spans.size());
  double worst_state = 0.0, worst_sens_state = 0.0, worst_phi = 0.0, error_batched = 0.0, error_alone = 0.0;
  for (size_t i = 0; i < spans.size(); ++i) {
    const Eigen::VectorXd scale = Eigen::VectorXd::Constant(shooting::N_STATES, 1e-3);
    worst_state = std::max(worst_state, rel_diff(yb[i], ys[i], scale));
    error_batched = std::max(error_batched, rel_diff(yb[i], yr[i], scale));
    error_alone = std::max(error_alone, rel_diff(ys[i], yr[i], scale));
    worst_sens_state = std::max(worst_sens_state, rel_diff(yb_sens[i], ys_sens[i], scale));
    const Eigen::MatrixXd phi_scale = Eigen::MatrixXd::Constant(Phis[i].rows(), Phis[i].cols(), 1e-3 * Phis[i].cwiseAbs().maxCoeff());
    worst_phi = std::max(worst_phi, rel_diff(Phib[i], Phis[i], phi_scale));
  }
  // residual passes at 1e-11, Jacobian passes at 1e-8 (relative, errors grown across a segment;
  // measured 4.2e-8, 2.6e-9, 1.7e-7); a wrong tau scaling, block or direction is off by O(1)
  EXPECT_LT(worst_state, 2e-7);
  EXPECT_LT(worst_sens_state, 2e-8);
  EXPECT_LT(worst_phi, 1e-6);
  EXPECT_LE(error_batched, error_alone);

  // grouped by the steps of a Jacobian pass that integrated the segments alone
  is.batch_sensitivities = false;
  auto grouped = shooting::make_cvodes_integrator(is);
  std::vector<Eigen::VectorXd> yg, yg_sens;
  std::vector<Eigen::MatrixXd> Phig;
  // before any Jacobian pass: grouped by the steps of the segments alone
  ASSERT_EQ(grouped->integrate_states_batch(sys, spans, y0, yg).status, 0);
  EXPECT_NE(yg, ys);
  const shooting::SegmentResult rj = grouped->integrate_sensitivities_batch(sys, spans, y0, yg_sens, Phig);
  ASSERT_EQ(rj.status, 0);
  EXPECT_EQ(Phig, Phis);
  const shooting::SegmentResult rg = grouped->integrate_states_batch(sys, spans, y0, yg);
  ASSERT_EQ(rg.status, 0);
  EXPECT_LT(rg.steps, rs.steps);
  double worst_grouped = 0.0;
  for (size_t i = 0; i < spans.size(); ++i)
    worst_grouped = std::max(worst_grouped, rel_diff(yg[i], ys[i], Eigen::VectorXd::Constant(shooting::N_STATES, 1e-3)));
  EXPECT_LT(worst_grouped, 2e-7);
}

TEST(BatchSegments, ShootingResidualAndJacobianAsOneAfterTheOther) {
  const model::Model m = model::make_model(testcases::soft_shell());
  for (bool pole_to_pole : {false, true}) {
    shooting::ShootingSettings set;
    set.force_pole_to_pole = pole_to_pole;
    shooting::ShootingSolver solver(m, set);
    const path::Control c{path::ControlKind::CantileverPosition, 2.04};
    Eigen::VectorXd u = solver.sphere_guess(c);
    for (Eigen::Index i = 0; i < u.size(); ++i) u(i) += 1e-4 * std::sin(1.0 + i);
    Eigen::VectorXd Fs, Fb, Fjs, Fjb;
    Eigen::MatrixXd Js, Jb;
    solver.set_batch_segments(false, false);
    ASSERT_EQ(solver.residual(c, u, Fs, nullptr), 0);
    ASSERT_EQ(solver.residual(c, u, Fjs, &Js), 0);
    solver.set_batch_segments(true, true);
    ASSERT_EQ(solver.residual(c, u, Fjb, &Jb), 0);
    ASSERT_EQ(solver.residual(c, u, Fb, nullptr), 0); // grouped after the Jacobian pass
    // measured (symmetric / pole to pole): F 1.7e-8 / 5.4e-8 of |F|, F of the Jacobian pass
    // 3.3e-9 / 6.0e-9, J 3.1e-9 / 9.7e-9 of max |J|
    const double scale_F = std::max(1.0, Fs.cwiseAbs().maxCoeff());
    EXPECT_LT((Fb - Fs).cwiseAbs().maxCoeff(), 5e-7 * scale_F) << pole_to_pole;
    EXPECT_LT((Fjb - Fjs).cwiseAbs().maxCoeff(), 5e-8 * scale_F) << pole_to_pole;
    EXPECT_LT((Jb - Js).cwiseAbs().maxCoeff(), 1e-7 * Js.cwiseAbs().maxCoeff()) << pole_to_pole;
  }
}

namespace {
/// y' = y on s < 0.5; the right-hand side leaves its domain (recoverably) beyond.
class HalfLine final : public shooting::SegmentProblem {
 public:
  int n_states() const override { return 1; }
  int n_params() const override { return 0; }
  int n_quadratures() const override { return 0; }
  int rhs(double s, const double* y, double* ydot) const override {
    if (s > 0.5) return 1;
    ydot[0] = y[0];
    return 0;
  }
  int jacobian(double s, const double*, double* J, double*) const override {
    if (s > 0.5) return 1;
    J[0] = 1.0;
    return 0;
  }
  int integrands(double, const double*, double*) const override { return 0; }
};
} // namespace

TEST(BatchSegments, AFailingSegmentFailsThePassAndIsNamed) {
  shooting::IntegratorSettings is;
  is.batch_segments = true;
  is.batch_sensitivities = true;
  auto integ = shooting::make_cvodes_integrator(is);
  const HalfLine p;
  std::vector<Eigen::VectorXd> y0(3, Eigen::VectorXd::Ones(1)), y_end;
  std::vector<Eigen::MatrixXd> Phi;
  // exact where the domain holds: y(s_b) = exp(s_b - s_a), backward too
  const std::vector<shooting::SegmentSpan> good = {{0.0, 0.2}, {0.4, 0.1}, {0.3, 0.5}};
  ASSERT_EQ(integ->integrate_sensitivities_batch(p, good, y0, y_end, Phi).status, 0);
  for (size_t i = 0; i < good.size(); ++i) {
    EXPECT_NEAR(y_end[i](0), std::exp(good[i].s_b - good[i].s_a), 1e-6);
    EXPECT_NEAR(Phi[i](0, 0), std::exp(good[i].s_b - good[i].s_a), 1e-6);
  }
  const std::vector<shooting::SegmentSpan> bad = {{0.0, 0.2}, {0.4, 0.1}, {0.3, 0.7}};
  const shooting::SegmentResult r = integ->integrate_states_batch(p, bad, y0, y_end);
  EXPECT_GT(r.status, 0);
  EXPECT_EQ(r.segment, 2);
  EXPECT_NEAR(r.s_fail, 0.5, 0.05);
}

#include "shooting/multiple_shooting.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "observe/observables.hpp"
#include "shooting/pole_series.hpp"
#include "shooting/segment_layout.hpp"

namespace afm::shooting {
// Inside the solver's members observe() hides the namespace observe: ::afm::observe there.
namespace {
constexpr double kHalfPi = 1.5707963267948966;
}

ShootingSolver::ShootingSolver(const model::Model& m, ShootingSettings s)
    : m_(m), set_(std::move(s)), system_(m) {
  full_ = set_.force_pole_to_pole || !m_.symmetric();
  n_global_ = full_ ? 8 : 5;
  nodes_ = set_.nodes;
  if (nodes_.empty()) {
    LayoutRequest req;
    req.kb = m_.bending.kb;
    req.max_pole_deformation = set_.max_pole_deformation;
    req.eps = set_.eps;
    req.s_end = kHalfPi;
    req.segments = set_.segments > 0 && full_ ? std::max(1, set_.segments / 2) : set_.segments;
    nodes_ = segment_nodes(req);
    if (full_) { // the southern half mirrors the northern layout
      for (size_t k = nodes_.size() - 1; k-- > 0;) nodes_.push_back(M_PI - nodes_[k]);
    }
  }
  n_ = n_global_ + N_STATES * (n_segments() - 1);

  // Variable scaling (NUMERICS.md): tensions on a thin shell are ~1e-2 sqrt(kb^) near rest.
  tension_scale_ = std::clamp(1e-2 * std::sqrt(m_.bending.kb), 1e-7, 1e-2);
  sigma_y_.resize(N_STATES);
  sigma_y_ << 1.0, 1.0, 1.0, tension_scale_, tension_scale_, m_.bending.kb, 1.0;
  sigma_u_ = Eigen::VectorXd::Ones(n_);
  sigma_u_(G_P) = tension_scale_;
  for (int k = 1; k < n_segments(); ++k) sigma_u_.segment(block(k), N_STATES) = sigma_y_;
  rho_ = Eigen::VectorXd::Ones(n_);
  for (int k = 0; k + 1 < n_segments(); ++k) rho_.segment(N_STATES * k, N_STATES) = sigma_y_;
  const Eigen::Index e = N_STATES * (n_segments() - 1);
  if (full_) {
    rho_.segment(e, 6) = sigma_y_.head(6);                         // south-pole matching
    rho_(e + 6) = m_.fluid.incompressible() ? 1.0 : tension_scale_; // fluid law
  } else {
    rho_(e + 2) = tension_scale_;                                   // n_r at the equator
    rho_(e + 3) = m_.fluid.incompressible() ? 1.0 : tension_scale_; // fluid law
  }

  integrator_ = make_integrator(set_.integrator, integrator_settings());
  // Newton cannot resolve the residual below the integration error: tie the two.
  set_.newton.fnormtol = std::max(set_.newton.fnormtol, set_.rtol);
}

IntegratorSettings ShootingSolver::integrator_settings() const {
  IntegratorSettings is;
  is.rtol = set_.rtol;
  is.atol.resize(N_STATES);
  for (int i = 0; i < N_STATES; ++i) is.atol[static_cast<size_t>(i)] = set_.rtol * sigma_y_(i);
  is.state_tolerance_ratio = set_.residual_tolerance_ratio;
  is.batch_segments = set_.batch_segments;
  is.batch_sensitivities = set_.batch_sensitivities;
  return is;
}

void ShootingSolver::set_batch_segments(bool states, bool sensitivities) {
  set_.batch_segments = states;
  set_.batch_sensitivities = sensitivities;
  integrator_ = make_integrator(set_.integrator, integrator_settings());
}

Eigen::VectorXd ShootingSolver::sphere_guess(const path::Control& c) const {
  // The undeformed unit sphere with equal films at both poles, placed for the control. Pole to
  // pole with adhesive walls this starts the approach on the branch stretched between the two
  // films (a state unstable to vertical translation, but a regular root for Newton); it joins
  // the adhered zero-force state. A start with the south pole already in the substrate's well
  // is too far from the sphere for Newton (PLA, W0^ / kb^ ~ 140).
  const double Rc = m_.cantilever.apex_offset();
  double gap = 0.0; // film at each pole
  switch (c.kind) {
    case path::ControlKind::PoleGap: gap = c.value; break;
    case path::ControlKind::PoleHeight: gap = c.value - 2.0; break;
    case path::ControlKind::SouthPoleHeight: gap = c.value; break;
    case path::ControlKind::Arclength: return c.origin;
    case path::ControlKind::CantileverPosition: gap = 0.5 * (c.value - Rc - 2.0); break;
  }
  const double zeq = gap + 1.0;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(n_);
  u(G_ZP) = zeq + 1.0;
  u(G_LAM0) = 1.0;
  const double tension = m_.gamma + m_.unloaded_tension(); // Laplace: p = 2 (gamma + tau0)
  u(G_P) = 2.0 * tension;
  u(G_ZCS) = zeq + 1.0 + gap + Rc;
  if (full_) {
    u(G_ZS) = zeq - 1.0;
    u(G_LAMS) = 1.0;
  }
  for (int k = 1; k < n_segments(); ++k) {
    const double s = nodes_[static_cast<size_t>(k)];
    auto Y = u.segment(block(k), N_STATES);
    Y(R) = std::sin(s);
    Y(Z) = zeq + std::cos(s);
    Y(PSI) = s;
    Y(NR) = std::sin(s) * tension * std::cos(s);
    Y(NZ) = -std::sin(s) * tension * std::sin(s);
    Y(MOM) = 0.0;
    Y(VOL) = M_PI * (2.0 / 3.0 - std::cos(s) + std::pow(std::cos(s), 3) / 3.0);
  }
  return u;
}

Eigen::VectorXd ShootingSolver::start_state(const Eigen::VectorXd& u, int k, Eigen::MatrixXd* dstart) const {
  if (k > 0) {
    if (dstart) {
      dstart->setZero(N_STATES, n_);
      dstart->middleCols(block(k), N_STATES).setIdentity();
    }
    return u.segment(block(k), N_STATES);
  }
  using D = Dual<5>;
  D y[N_STATES];
  pole_start<D>(m_, Pole::North, nodes_[0], D::variable(u(G_ZP), 0), D::variable(u(G_LAM0), 1),
                D::variable(u(G_K0), 2), D::variable(u(G_P), 3), D::variable(u(G_ZCS), 4), y);
  const Eigen::Index cols[5] = {G_ZP, G_LAM0, G_K0, G_P, G_ZCS};
  Eigen::VectorXd y0(N_STATES);
  if (dstart) dstart->setZero(N_STATES, n_);
  for (int i = 0; i < N_STATES; ++i) {
    y0(i) = y[i].v;
    if (dstart)
      for (int j = 0; j < 5; ++j) (*dstart)(i, cols[j]) = y[i].d[j];
  }
  return y0;
}

Eigen::VectorXd ShootingSolver::south_state(const Eigen::VectorXd& u, Eigen::MatrixXd* dsouth) const {
  using D = Dual<5>;
  D y[N_STATES];
  pole_start<D>(m_, Pole::South, M_PI - nodes_.back(), D::variable(u(G_ZS), 0), D::variable(u(G_LAMS), 1),
                D::variable(u(G_KS), 2), D::variable(u(G_P), 3), D::variable(u(G_ZCS), 4), y);
  const Eigen::Index cols[5] = {G_ZS, G_LAMS, G_KS, G_P, G_ZCS};
  Eigen::VectorXd ys(N_STATES);
  if (dsouth) dsouth->setZero(N_STATES, n_);
  for (int i = 0; i < N_STATES; ++i) {
    ys(i) = y[i].v;
    if (dsouth)
      for (int j = 0; j < 5; ++j) (*dsouth)(i, cols[j]) = y[i].d[j];
  }
  return ys;
}

double ShootingSolver::total_volume(const Eigen::VectorXd& u, const Eigen::VectorXd& y_end,
                                    const Eigen::MatrixXd* dend, Eigen::RowVectorXd* dV) const {
  if (!full_) {
    if (dV) *dV = 2.0 * dend->row(VOL);
    return 2.0 * y_end(VOL);
  }
  // y_end is the backward run's state at node N-1: its V is minus the volume south of it
  const Eigen::Index yv = block(n_segments() - 1) + VOL;
  if (dV) { *dV = -dend->row(VOL); (*dV)(yv) += 1.0; }
  return u(yv) - y_end(VOL);
}

void ShootingSolver::end_conditions(const path::Control& c, const Eigen::VectorXd& u, const Eigen::VectorXd& y_end,
                                    const Eigen::MatrixXd* dend, Eigen::Index e, Eigen::VectorXd& F,
                                    Eigen::MatrixXd* J) const {
  const double p = u(G_P), zcs = u(G_ZCS);
  Eigen::Index row = e;
  if (full_) { // the backward run from the south pole meets Y_{N-1} in everything but V
    const Eigen::Index yb = block(n_segments() - 1);
    for (int i = 0; i < 6; ++i, ++row) {
      F(row) = u(yb + i) - y_end(i);
      if (J) { J->row(row) = -dend->row(i); (*J)(row, yb + i) += 1.0; }
    }
  } else {       // mirror symmetry at the equator
    F(row) = y_end(PSI) - kHalfPi;
    if (J) J->row(row) = dend->row(PSI);
    ++row;
    F(row) = y_end(Z) - 0.5 * zcs;
    if (J) { J->row(row) = dend->row(Z); (*J)(row, G_ZCS) -= 0.5; }
    ++row;
    F(row) = y_end(NR);
    if (J) J->row(row) = dend->row(NR);
    ++row;
  }
  // fluid law (8a) or (8b)
  Eigen::RowVectorXd dV;
  const double V = total_volume(u, y_end, dend, J ? &dV : nullptr);
  if (m_.fluid.incompressible()) {
    F(row) = m_.fluid.volume_condition(V, p);
    if (J) {
      J->row(row) = dV;
      if (m_.fluid.drainage != 0.0) (*J)(row, G_P) += m_.fluid.dvolume_condition_dp();
    }
  } else {
    F(row) = p - m_.fluid.overpressure(V);
    if (J) { J->row(row) = -m_.fluid.doverpressure_dV(V) * dV; (*J)(row, G_P) += 1.0; }
  }
  ++row;
  // control
  switch (c.kind) {
    case path::ControlKind::CantileverPosition:
      F(row) = zcs - c.value;
      if (J) (*J)(row, G_ZCS) = 1.0;
      break;
    case path::ControlKind::PoleHeight:
      F(row) = u(G_ZP) - c.value;
      if (J) (*J)(row, G_ZP) = 1.0;
      break;
    case path::ControlKind::Arclength: {
      const Eigen::VectorXd d = c.direction.cwiseQuotient(sigma_u_);
      const double norm = d.norm();
      const Eigen::VectorXd w = d.cwiseQuotient(sigma_u_) / norm; // d/|d| in scaled x, as a row in u
      F(row) = w.dot(u - c.origin);
      if (J) J->row(row) = w.transpose();
      break;
    }
    case path::ControlKind::SouthPoleHeight:
      if (full_) {
        F(row) = u(G_ZS) - c.value;
        if (J) (*J)(row, G_ZS) = 1.0;
      } else { // the mirror image of the north pole
        F(row) = zcs - u(G_ZP) - c.value;
        if (J) { (*J)(row, G_ZCS) = 1.0; (*J)(row, G_ZP) = -1.0; }
      }
      break;
    case path::ControlKind::PoleGap: {
      using D = Dual<2>;
      D delta, dr, dz;
      m_.cantilever.gap(D(0.0), D::variable(u(G_ZP), 0), D::variable(zcs, 1), delta, dr, dz);
      F(row) = delta.v - c.value;
      if (J) { (*J)(row, G_ZP) = delta.d[0]; (*J)(row, G_ZCS) = delta.d[1]; }
      break;
    }
  }
}

int ShootingSolver::evaluate(const path::Control& c, const Eigen::VectorXd& u, Eigen::VectorXd& F,
                             Eigen::MatrixXd* J, bool fresh, bool trial) {
  F.setZero(n_);
  if (J) J->setZero(n_, n_);
  const double p = u(G_P), zcs = u(G_ZCS);
  if (!(u(G_LAM0) > 0.0) || (full_ && !(u(G_LAMS) > 0.0))) return 1;
  system_.set_parameters(p, zcs);
  const int N = n_segments();
  if (J && !fresh && !have_propagators_) fresh = true;
  const bool sensitivities = J && fresh;
  const bool reuse_pass = J && !fresh && pass_u_.size() == u.size() && (pass_u_ - u).cwiseAbs().maxCoeff() == 0.0;
  // The segments' starts (and their derivatives with respect to u), then one pass over all
  // segments (independent initial-value problems), then the assembly.
  std::vector<SegmentSpan> spans(static_cast<size_t>(N));
  std::vector<Eigen::VectorXd> y0(static_cast<size_t>(N)), y_ends;
  std::vector<Eigen::MatrixXd> dstarts(J ? static_cast<size_t>(N) : 0);
  for (int k = 0; k < N; ++k) {
    const auto ks = static_cast<size_t>(k);
    // pole to pole: the last segment runs backward from the south-pole start to node N-1
    const bool backward = full_ && k == N - 1;
    Eigen::MatrixXd* ds = J ? &dstarts[ks] : nullptr;
    y0[ks] = backward ? south_state(u, ds) : start_state(u, k, ds);
    spans[ks] = {nodes_[backward ? ks + 1 : ks], nodes_[backward ? ks : ks + 1]};
    if (trial && set_.trial_step_factor > 0.0 && jacobian_steps_.size() == static_cast<size_t>(N))
      spans[ks].max_steps = static_cast<long>(std::ceil(set_.trial_step_factor * static_cast<double>(std::max(1L, jacobian_steps_[ks]))));
  }
  SegmentResult r;
  if (sensitivities) r = integrator_->integrate_sensitivities_batch(system_, spans, y0, y_ends, propagators_);
  else if (reuse_pass) y_ends = pass_end_;
  else r = integrator_->integrate_states_batch(system_, spans, y0, y_ends);
  if (r.status != 0) {
    if (sensitivities) have_propagators_ = false;
    if (!J) pass_u_.resize(0);
    return r.status > 0 ? 1 : -1;
  }
  if (!J) pass_end_ = y_ends;
  Eigen::MatrixXd dend;
  for (int k = 0; k < N; ++k) {
    const auto ks = static_cast<size_t>(k);
    const Eigen::VectorXd& y_end = y_ends[ks];
    if (J) {
      const Eigen::MatrixXd& Phi = propagators_[ks];
      dend = Phi.leftCols(N_STATES) * dstarts[ks];
      dend.col(G_P) += Phi.col(N_STATES + P_OVER);
      dend.col(G_ZCS) += Phi.col(N_STATES + ZCS);
    }
    if (k + 1 < N) {
      const Eigen::Index row = N_STATES * k;
      F.segment(row, N_STATES) = y_end - u.segment(block(k + 1), N_STATES);
      if (J) {
        J->middleRows(row, N_STATES) = dend;
        J->block(row, block(k + 1), N_STATES, N_STATES) -= Eigen::MatrixXd::Identity(N_STATES, N_STATES);
      }
      continue;
    }
    end_conditions(c, u, y_end, J ? &dend : nullptr, N_STATES * k, F, J);
  }
  if (sensitivities) {
    have_propagators_ = true;
    jacobian_steps_ = r.segment_steps;
  }
  if (!J) pass_u_ = u;
  // Row scaling by rho, column scaling by sigma_u: the Newton variables are u / sigma_u.
  F = F.cwiseQuotient(rho_);
  if (J) {
    for (Eigen::Index i = 0; i < n_; ++i) J->row(i) /= rho_(i);
    for (Eigen::Index j = 0; j < n_; ++j) J->col(j) *= sigma_u_(j);
  }
  return 0;
}

namespace {
/// The shooting equations at one control, in Newton's scaled unknowns x = u / sigma. In the
/// fast mode residuals integrate the states alone and Jacobians may be assembled from kept
/// propagators; in the accurate mode every residual is a Jacobian pass (its states integrated
/// under the sensitivities' error control too) and the Jacobian comes with it.
class ShootingEquations final : public NewtonSystem {
 public:
  /// (u, F, J, fresh, trial): the residual, and with J its Jacobian; trial for Newton's residuals.
  using Evaluate = std::function<int(const Eigen::VectorXd&, Eigen::VectorXd&, Eigen::MatrixXd*, bool, bool)>;
  ShootingEquations(Evaluate f, const Eigen::VectorXd& sigma, const bool& cached, bool accurate)
      : f_(std::move(f)), sigma_(sigma), cached_(cached), accurate_(accurate) {}
  int residual(const Eigen::VectorXd& x, Eigen::VectorXd& F) override {
    if (!accurate_) return f_(x.cwiseProduct(sigma_), F, nullptr, true, true);
    const int st = f_(x.cwiseProduct(sigma_), F, &J_, true, true);
    x_ = x;
    have_J_ = st == 0;
    return st;
  }
  int jacobian(const Eigen::VectorXd& x, bool fresh, Eigen::MatrixXd& J) override {
    if (accurate_ && have_J_ && x_.size() == x.size() && (x_ - x).cwiseAbs().maxCoeff() == 0.0) {
      J = J_;
      return 0;
    }
    Eigen::VectorXd F;
    return f_(x.cwiseProduct(sigma_), F, &J, fresh || accurate_, false);
  }
  bool has_cached_jacobian() const override { return cached_ && !accurate_; }

 private:
  Evaluate f_;
  const Eigen::VectorXd& sigma_;
  const bool& cached_;
  bool accurate_;
  Eigen::VectorXd x_;
  Eigen::MatrixXd J_;
  bool have_J_ = false;
};
} // namespace

path::SolveSummary ShootingSolver::solve(const path::Control& c, Eigen::VectorXd& u) {
  const double Rc = m_.cantilever.apex_offset();
  if (c.kind == path::ControlKind::CantileverPosition && !(c.value - Rc > 0.0)) {
    path::SolveSummary bad;
    bad.message = "the cantilever (z_cs = " + std::to_string(c.value) + " R0, its lowest point at z = " +
                  std::to_string(c.value - Rc) + " R0) would lie below the substrate z = 0";
    return bad;
  }
  if (c.kind == path::ControlKind::Arclength &&
      (c.origin.size() != n_ || c.direction.size() != n_ || !(c.direction.cwiseQuotient(sigma_u_).norm() > 0.0))) {
    path::SolveSummary bad;
    bad.message = "arclength control needs an origin and a non-zero direction of " + std::to_string(n_) + " unknowns";
    return bad;
  }
  // An interrupt is fatal to KINSOL (< 0): the solve ends at this pass, in either mode.
  auto evaluate_at = [&](const Eigen::VectorXd& us, Eigen::VectorXd& F, Eigen::MatrixXd* J, bool fresh, bool trial) {
    return interrupted() ? -1 : evaluate(c, us, F, J, fresh, trial);
  };
  // The fast mode first; where it fails, the accurate mode from the same guess. A residual pass
  // is accurate to its own tolerance times the growth of errors across a segment (thin shells:
  // 1e2-1e3), and Newton stalls where that exceeds its tolerance; after a few such rescues the
  // solver stays accurate.
  Eigen::VectorXd x = u.cwiseQuotient(sigma_u_);
  NewtonFactorisation fz;
  path::SolveSummary s;
  // A trial (path::Control::trial) runs the first mode's modified and full Newton steps only:
  // no line search, no accurate mode after a failed fast one, and an attempt whose residual
  // grows beyond trial_divergence_factor times its start ends there.
  NewtonSettings first = set_.newton;
  if (c.trial) {
    first.line_search_last = false;
    first.divergence_factor = set_.trial_divergence_factor;
  }
  const bool accurate_after_fast = !c.trial;
  if (!always_accurate_) {
    ShootingEquations fast(evaluate_at, sigma_u_, have_propagators_, false);
    s = kinsol_solve(fast, x, first, fz, &work_);
  }
  if (!s.ok && interrupted()) {
    s.message = interrupt()->message();
    return s;
  }
  if (!s.ok && (always_accurate_ || accurate_after_fast)) {
    const std::string fast_message = s.message;
    const int fast_iterations = s.iterations;
    x = u.cwiseQuotient(sigma_u_);
    ShootingEquations accurate(evaluate_at, sigma_u_, have_propagators_, true);
    NewtonSettings ns = always_accurate_ ? first : set_.newton;
    ns.reuse_jacobian = false;
    s = kinsol_solve(accurate, x, ns, fz, &work_);
    s.iterations += fast_iterations;
    if (s.ok) s.flags |= path::kSolveRescued;
    if (s.ok && !always_accurate_) {
      ++work_.accurate_rescues;
      if (work_.accurate_rescues >= set_.accurate_after_rescues) always_accurate_ = true;
    }
    if (!s.ok && interrupted()) s.message = interrupt()->message();
    else if (!s.ok && !always_accurate_) s.message += "; residuals of the states alone before: " + fast_message;
  }
  if (s.ok) {
    u = x.cwiseProduct(sigma_u_);
    factors_ = std::move(fz);
    factors_kind_ = c.kind;
    factors_u_ = u;
  }
  return s;
}

bool ShootingSolver::tangent(const path::Control& c, const Eigen::VectorXd& u, Eigen::VectorXd& du) const {
  // At a solution, F(x(c), c) = 0 with only the control row depending on c, through
  // (g(u) - c) / rho: dx/dc = J^-1 e_control / rho_control (the implicit-function theorem),
  // from the converged solve's factorisation. Under arclength control the same solve gives the
  // branch's tangent: the null direction of the equilibrium rows, with a positive component
  // along that solve's hyperplane normal.
  if (!factors_.valid || factors_kind_ != c.kind ||
      factors_u_.size() != u.size() || (factors_u_ - u).cwiseAbs().maxCoeff() != 0.0)
    return false;
  Eigen::VectorXd e = Eigen::VectorXd::Zero(n_);
  e(n_ - 1) = 1.0 / rho_(n_ - 1);
  du = factors_.lu.solve(e).cwiseProduct(sigma_u_);
  return du.allFinite();
}

bool ShootingSolver::residual_at(const path::Control& c, const Eigen::VectorXd& u, Eigen::VectorXd& R) {
  if (evaluate(c, u, R, nullptr, true) != 0) return false;
  R = R.cwiseProduct(rho_);
  return R.allFinite();
}

namespace {
/// J_u = diag(rho) J_x diag(1 / sigma) for the scaled Jacobian J_x of evaluate():
/// J_u du = r  <=>  J_x (du / sigma) = r / rho.
class ShootingLinearisation final : public path::Linearisation {
 public:
  ShootingLinearisation(const Eigen::MatrixXd& Jx, Eigen::VectorXd sigma, Eigen::VectorXd rho)
      : lu_(Jx), sigma_(std::move(sigma)), rho_(std::move(rho)) {}
  Eigen::VectorXd solve(const Eigen::VectorXd& r) const override {
    return lu_.solve(r.cwiseQuotient(rho_)).cwiseProduct(sigma_);
  }

 private:
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  Eigen::VectorXd sigma_, rho_;
};
} // namespace

std::unique_ptr<path::Linearisation> ShootingSolver::linearise(const path::Control& c, const Eigen::VectorXd& u) {
  Eigen::VectorXd F;
  Eigen::MatrixXd J;
  if (evaluate(c, u, F, &J, true) != 0 || !J.allFinite()) return nullptr;
  return std::make_unique<ShootingLinearisation>(J, sigma_u_, rho_);
}

ShootingSolver::Pass ShootingSolver::integrate_all(const Eigen::VectorXd& u) {
  Pass pass;
  pass.ok = true;
  system_.set_parameters(u(G_P), u(G_ZCS));
  const int N = n_segments();
  const int ns = std::max(2, set_.samples_per_segment);
  std::vector<Eigen::MatrixXd> blocks;
  for (int k = 0; k < N; ++k) {
    const double a = nodes_[static_cast<size_t>(k)], b = nodes_[static_cast<size_t>(k) + 1];
    std::vector<double> samples;
    for (int j = 0; j < ns; ++j) samples.push_back(a + (b - a) * j / ns);
    if (k == N - 1) samples.push_back(b);
    Eigen::MatrixXd st;
    Eigen::VectorXd q;
    const bool backward = full_ && k == N - 1;
    if (backward) std::reverse(samples.begin(), samples.end());
    const SegmentResult r =
        backward ? integrator_->integrate_observe(system_, b, a, south_state(u, nullptr), samples, st, q)
                 : integrator_->integrate_observe(system_, a, b, start_state(u, k, nullptr), samples, st, q);
    if (backward) { // back to increasing s0; the backward quadratures are negative
      st = st.colwise().reverse().eval();
      std::reverse(samples.begin(), samples.end());
      q = -q;
    }
    if (r.status != 0) {
      pass.ok = false;
      pass.why = "integration of segment " + std::to_string(k) + " failed at s0 = " +
                 std::to_string(r.s_fail) + ": " + r.message;
      return pass;
    }
    pass.quad.emplace_back(1.0, q);
    pass.s.insert(pass.s.end(), samples.begin(), samples.end());
    blocks.push_back(st);
  }
  // The polar cap [0, eps] is not integrated: every integrand vanishes linearly at the pole,
  // so its share is integrand(eps) * eps / 2 (to O(eps^3)).
  Eigen::VectorXd q_eps(N_QUADS);
  if (system_.integrands(nodes_[0], start_state(u, 0, nullptr).data(), q_eps.data()) == 0)
    pass.quad.emplace_back(0.5 * nodes_[0], q_eps);
  Eigen::Index rows = 0;
  for (const auto& b : blocks) rows += b.rows();
  pass.samples.resize(rows, N_STATES);
  rows = 0;
  for (const auto& b : blocks) {
    pass.samples.middleRows(rows, b.rows()) = b;
    rows += b.rows();
  }
  pass.y_end = pass.samples.row(rows - 1).transpose();
  if (full_) { // the south cap [pi - eps, pi]; the state at node N-1 from the backward run
    pass.y_end = blocks.back().row(0).transpose();
    const Eigen::VectorXd ys = south_state(u, nullptr);
    if (system_.integrands(nodes_.back(), ys.data(), q_eps.data()) == 0)
      pass.quad.emplace_back(0.5 * (M_PI - nodes_.back()), q_eps);
  }
  return pass;
}

observe::MeridianPoint ShootingSolver::pole_point(double s0, double z, double lam, double K, double n_z) const {
  ::afm::observe::MeridianPoint p;
  p.s0 = s0;
  p.z = z;
  p.psi = n_z > 0.0 ? 0.0 : M_PI;
  p.n_r = 0.0;
  p.n_z = n_z;
  p.lam_s = p.lam_phi = lam;
  p.K_s = p.K_phi = K;
  p.kappa_s = p.kappa_phi = (1.0 + K) / lam;
  p.tau_s = p.tau_phi = m_.law.tension_s(lam, lam);
  p.m_s = m_.bending.moment_s(K, K);
  p.m_phi = m_.bending.moment_phi(K, K);
  return p;
}

// The shooting solution is sampled where its segments are integrated: the states at evenly
// spaced s0 of each segment, and the integrals as the integrator's own quadratures (adaptive
// steps along with the states, more accurate than any rule on the samples), one node per
// segment of weight 1 plus the two polar caps. The volume is the V state of the ODEs.
observe::Meridian ShootingSolver::meridian(const Eigen::VectorXd& u) {
  const Pass pass = integrate_all(u);
  if (!pass.ok) throw std::runtime_error(pass.why);
  ::afm::observe::Meridian mr;
  mr.z_cs = u(G_ZCS);
  mr.overpressure = u(G_P);
  mr.volume = total_volume(u, pass.y_end, nullptr, nullptr);
  mr.mirrored = !full_;
  for (const auto& [w, q] : pass.quad) {
    ::afm::observe::Densities d;
    std::copy(q.data(), q.data() + N_QUADS, d.begin());
    mr.add_node(w, d);
  }
  mr.points.push_back(pole_point(0.0, u(G_ZP), u(G_LAM0), u(G_K0), 1.0));
  for (Eigen::Index i = 0; i < pass.samples.rows(); ++i) {
    const Eigen::VectorXd y = pass.samples.row(i).transpose();
    const double s0 = pass.s[static_cast<size_t>(i)];
    ::afm::observe::MeridianPoint p;
    if (meridian_point(m_, s0, y.data(), mr.z_cs, p) != 0)
      throw std::runtime_error("the shell's closure fails at the sample s0 = " + std::to_string(s0));
    mr.points.push_back(p);
  }
  if (full_) mr.points.push_back(pole_point(M_PI, u(G_ZS), u(G_LAMS), u(G_KS), -1.0));
  else mr.equator_n_z = pass.y_end(NZ);
  return mr;
}

path::Observables ShootingSolver::observe(const Eigen::VectorXd& u) {
  return ::afm::observe::observables(meridian(u), m_);
}

path::Profile ShootingSolver::profile(const Eigen::VectorXd& u) {
  return ::afm::observe::profile(meridian(u), m_);
}

double ShootingSolver::control_value(path::ControlKind kind, const Eigen::VectorXd& u) const {
  switch (kind) {
    case path::ControlKind::CantileverPosition: return u(G_ZCS);
    case path::ControlKind::PoleHeight: return u(G_ZP);
    case path::ControlKind::SouthPoleHeight: return full_ ? u(G_ZS) : u(G_ZCS) - u(G_ZP);
    case path::ControlKind::Arclength: return 0.0; // not a function of u alone
    case path::ControlKind::PoleGap: {
      double d, dr, dz;
      m_.cantilever.gap(0.0, u(G_ZP), u(G_ZCS), d, dr, dz);
      return d;
    }
  }
  return 0.0;
}

} // namespace afm::shooting

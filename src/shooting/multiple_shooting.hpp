#pragma once
// Multiple shooting for the shell between the walls, in one of two arrangements:
//  - symmetric (same flat wall with the same potential on both sides): segments from the
//    north-pole start to the equator, where mirror symmetry gives psi = pi/2, z = z_cs/2,
//    n_r = 0; the gas law uses twice the half volume;
//  - pole to pole (any walls: spherical tip, different wetting): segments from the north-pole
//    start to s0 = pi - eps, matched there (r, z, psi, n_r, n_z, M) to the south-pole series
//    with its own unknowns; V = V(pi - eps) + south cap. The south cap balance n_z(pi) = 0 is the
//    vertical force balance of the whole shell.
// In both, the fluid law closes the overpressure and one control equation fixes the load
// (z_cs, pole gap or pole height); the segment states are matched across the nodes.
//
// Unknowns u = (z_N, lambda_N, K_N, p, z_cs, [z_S, lambda_S, K_S], Y_1, ..., Y_{N-1}).
// Residual evaluations integrate the states alone; the segment propagators (the Jacobians of
// each segment's end state with respect to its start and the parameters) come from forward
// sensitivities only when Newton asks for a fresh Jacobian, and are kept, so that later
// Jacobians can be assembled from them at new points (modified Newton, kinsol_newton.hpp).
#include <algorithm>
#include <memory>
#include <vector>
#include "model/model.hpp"
#include "path/equilibrium_solver.hpp"
#include "shooting/kinsol_newton.hpp"
#include "shooting/segment_integrator.hpp"
#include "shooting/shell_system.hpp"

namespace afm::shooting {

struct ShootingSettings {
  double rtol = 1e-8;
  double eps = 1e-4;                 ///< pole start s0
  std::vector<double> nodes;         ///< segment nodes; empty: segment_nodes() of the model
  double max_pole_deformation = 0.05;///< for the automatic layout
  int segments = 0;                  ///< > 0: equal segments
  std::string integrator = "cvodes";
  NewtonSettings newton;
  int samples_per_segment = 24;      ///< for profiles and contact measures
  bool force_pole_to_pole = false;   ///< solve pole to pole even when the walls are symmetric
  /// Residual passes: tolerances relative to rtol (IntegratorSettings::state_tolerance_ratio).
  /// A state integrated alone is off by ~1e3 rtol on thin shells where the Jacobian pass, whose
  /// steps the sensitivities' error control shortens, is within rtol (test_newton_reuse).
  double residual_tolerance_ratio = 1e-3;
  /// Solves that needed the accurate mode (residuals from Jacobian passes) before the solver
  /// keeps to it.
  int accurate_after_rescues = 3;
  /// CVODES: the segments of a residual pass integrated together as one ODE, in groups of
  /// similar step counts (IntegratorSettings::batch_segments). The batched passes are more
  /// accurate at the same tolerance (each segment takes the steps of its group's most demanding
  /// one), so modified Newton fails less: 1.07-3x less CPU per curve, curves the same to 4e-8
  /// of F_max (docs/benchmarks.md, issue 9 fourth round).
  bool batch_segments = true;
  /// The Jacobian passes batched too (IntegratorSettings::batch_sensitivities): slower, off.
  bool batch_sensitivities = false;
  /// Trial residuals (every residual Newton or its line search asks for; not the Jacobian
  /// passes at its iterates, nor observing passes) give each segment a step budget of this many
  /// times the steps that segment took in the solver's last Jacobian pass (at the last iterate
  /// or converged point, so a nearby good state); more steps fail the trial recoverably and the
  /// line search backs off. A trial state far from the curve drives the ODEs into solutions with
  /// tensions orders of magnitude off, whose integration takes 10^2-10^3 x a good one's steps
  /// before it reaches the end or IntegratorSettings::max_steps. Good residual passes take
  /// 1-4 x the Jacobian pass's steps (tighter tolerance, shared steps in a group); see
  /// docs/formulation.md, "Fail-fast trials". 0: max_steps alone.
  double trial_step_factor = 20.0;
  /// A trial solve (path::Control::trial: an arclength step the tracer can still halve) gives up
  /// an attempt as soon as the residual's max-norm exceeds this times its value at the guess
  /// (NewtonSettings::divergence_factor); the tracer then halves the step. 0: off.
  double trial_divergence_factor = 10.0;
};

class ShootingSolver final : public path::EquilibriumSolver {
 public:
  ShootingSolver(const model::Model& m, ShootingSettings s);
  std::string name() const override { return "shooting"; }
  Eigen::VectorXd sphere_guess(const path::Control& c) const override;
  path::SolveSummary solve(const path::Control& c, Eigen::VectorXd& u) override;
  path::Observables observe(const Eigen::VectorXd& u) override;
  path::Profile profile(const Eigen::VectorXd& u) override;
  ::afm::observe::Meridian meridian(const Eigen::VectorXd& u) override;
  double control_value(path::ControlKind kind, const Eigen::VectorXd& u) const override;
  void shift_cantilever(Eigen::VectorXd& u, double dz) const override { u(G_ZCS) += dz; }
  bool tangent(const path::Control& c, const Eigen::VectorXd& u, Eigen::VectorXd& du) const override;
  bool residual_at(const path::Control& c, const Eigen::VectorXd& u, Eigen::VectorXd& R) override;
  std::unique_ptr<path::Linearisation> linearise(const path::Control& c, const Eigen::VectorXd& u) override;
  /// Newton's settings as used (the tolerance tied to the integration's, see the constructor).
  const NewtonSettings& newton_settings() const { return set_.newton; }
  void set_newton_settings(const NewtonSettings& n) {
    set_.newton = n;
    set_.newton.fnormtol = std::max(n.fnormtol, set_.rtol);
  }
  /// Counts of the work done so far (Jacobian passes, assembled Jacobians, residual passes).
  const NewtonReport& work() const { return work_; }
  /// Switches the batched residual (and Jacobian) passes on or off: a new integrator with the
  /// same settings otherwise; the kept propagators stay valid.
  void set_batch_segments(bool states, bool sensitivities = false);

  const std::vector<double>& nodes() const { return nodes_; }
  bool pole_to_pole() const { return full_; }
  int n_unknowns() const { return n_; }
  /// Scales sigma of the unknowns: the Newton variables are u / sigma.
  const Eigen::VectorXd& unknown_scales() const { return sigma_u_; }
  /// Scaled residual (and its exact Jacobian) at physical unknowns u; exposed for tests.
  int residual(const path::Control& c, const Eigen::VectorXd& u, Eigen::VectorXd& F, Eigen::MatrixXd* J) {
    return evaluate(c, u, F, J, true);
  }

 private:
  enum Global { G_ZP = 0, G_LAM0, G_K0, G_P, G_ZCS, G_ZS, G_LAMS, G_KS };
  Eigen::Index block(int k) const { return n_global_ + N_STATES * (k - 1); } ///< column of Y_k
  int n_segments() const { return static_cast<int>(nodes_.size()) - 1; }
  Eigen::VectorXd start_state(const Eigen::VectorXd& u, int k, Eigen::MatrixXd* dstart) const;
  /// South-pole series state (V without V_total) and its derivative with respect to u.
  Eigen::VectorXd south_state(const Eigen::VectorXd& u, Eigen::MatrixXd* dsouth) const;
  void end_conditions(const path::Control& c, const Eigen::VectorXd& u, const Eigen::VectorXd& y_end,
                      const Eigen::MatrixXd* dend, Eigen::Index e, Eigen::VectorXd& F, Eigen::MatrixXd* J) const;
  /// Total enclosed volume from the last segment's end state (and its row of derivatives).
  double total_volume(const Eigen::VectorXd& u, const Eigen::VectorXd& y_end, const Eigen::MatrixXd* dend,
                      Eigen::RowVectorXd* dV) const;
  /// The residual (and with J the Jacobian: from fresh sensitivities, or else assembled from
  /// the kept propagators with this point's start conditions and end rows).
  /// trial: a residual Newton asks for (its segments get the trial step budget).
  int evaluate(const path::Control& c, const Eigen::VectorXd& u, Eigen::VectorXd& F, Eigen::MatrixXd* J, bool fresh,
               bool trial = false);
  /// One observing pass: the states at the samples, and the quadratures as (weight, value)
  /// nodes summed in order (the segments' integrals with weight 1, then the polar caps).
  struct Pass {
    Eigen::MatrixXd samples;
    std::vector<double> s;
    std::vector<std::pair<double, Eigen::VectorXd>> quad;
    Eigen::VectorXd y_end;
    bool ok;
    std::string why;
  };
  Pass integrate_all(const Eigen::VectorXd& u);
  /// A pole of the sampled meridian (r = 0) from its series unknowns: height, stretch, strain.
  ::afm::observe::MeridianPoint pole_point(double s0, double z, double lam, double K, double n_z) const;

  const model::Model& m_;
  ShootingSettings set_;
  std::vector<double> nodes_;
  bool full_ = false;   ///< pole to pole (else the symmetric half shell)
  int n_global_ = 5;
  int n_ = 0;
  Eigen::VectorXd sigma_u_, sigma_y_, rho_;
  double tension_scale_ = 1e-3;
  ShellSystem system_;
  IntegratorSettings integrator_settings() const;
  std::unique_ptr<SegmentIntegrator> integrator_;
  std::vector<Eigen::MatrixXd> propagators_;    ///< per segment, from the last Jacobian pass
  std::vector<long> jacobian_steps_;            ///< per segment, in the last Jacobian pass
  bool have_propagators_ = false;
  Eigen::VectorXd pass_u_;                      ///< the last residual pass: its u and end states
  std::vector<Eigen::VectorXd> pass_end_;
  NewtonFactorisation factors_;                 ///< of the last converged solve
  path::ControlKind factors_kind_ = path::ControlKind::CantileverPosition;
  Eigen::VectorXd factors_u_;
  NewtonReport work_;
  bool always_accurate_ = false;
};

} // namespace afm::shooting

#pragma once
// The one interface every equilibrium solver (multiple shooting, spline FEM) offers to the
// path-following code: equilibrium at a given control value from a guess, returning the
// solution vector (opaque to the caller, but of fixed layout so that it can be extrapolated)
// and the observables. Expected failures are values (SolveSummary), never exceptions.
#include <memory>
#include <string>
#include <vector>
#include <Eigen/Dense>
#include "observe/meridian.hpp"
#include "path/run_budget.hpp"

namespace afm::path {

/// What is held fixed while the rest of the equilibrium adjusts (NUMERICS.md).
enum class ControlKind {
  CantileverPosition, ///< z_cs
  PoleGap,            ///< film thickness at the north pole
  PoleHeight,         ///< height of the north pole
  SouthPoleHeight,    ///< height of the south pole above the substrate (its film, flat substrate)
  Arclength,          ///< pseudo-arclength: the solution lies on a hyperplane (see Control)
};
/// What the equilibrium is solved for. For ControlKind::Arclength, `value` is unused and the
/// control equation (Keller's pseudo-arclength condition, in the solver's scaled unknowns
/// x = u / sigma) is
///     (x - x_origin) . d / |d| = 0,   d = direction / sigma,
/// so the load (z_cs is one of the unknowns) is free and folds in it are passed.
struct Control {
  ControlKind kind = ControlKind::CantileverPosition;
  double value = 0.0;
  Eigen::VectorXd origin, direction; ///< Arclength only: predicted point and secant direction
  /// A trial the caller can replace by a cheaper one (an arclength step that can still be
  /// halved): the solver may give up after its first strategy fails instead of running its
  /// fallbacks (multiple shooting: the line search and the accurate mode), and the tracer does
  /// not solve again from the last point.
  bool trial = false;
};

/// Dimensionless observables of one equilibrium (FORMULATION.md section 7), computed from the
/// solver's sampled meridian by observe::observables (src/observe/observables.hpp).
struct Observables {
  double z_cs = 0, z_pole = 0, pole_gap = 0;
  double force = 0;          ///< on the cantilever, positive when repulsive; eqn (6) traction
  double force_equator = 0;  ///< the same from the vertical balance across the equator
  double overpressure = 0;   ///< P_G - P_A
  double volume = 0;
  double W_stretch = 0, W_bend = 0, W_int = 0, W_gas = 0, W_surface = 0;
  double total_energy() const { return W_stretch + W_bend + W_int + W_gas + W_surface; }
  double pole_curvature = 0; ///< meridional curvature at the north pole
  double south_pole_curvature = 0, south_pole_height = 0; ///< the same at the substrate
  double contact_radius = 0; ///< radial extent of the repulsive contact zone at the cantilever
  double min_gap = 0, min_gap_r = 0; ///< smallest cantilever gap and where it is
  /// smallest substrate gap and where it is (off the south pole: a dimple at the substrate)
  double substrate_min_gap = 0, substrate_min_gap_r = 0;
  bool ring_contact = false; ///< contact is a ring around a dimple (pole lifted off)
};

/// A sampled meridian, for shapes and disjoining-pressure profiles (whole shell, pole to pole).
struct Profile {
  std::vector<double> s0, r, z, tau_s, tau_phi;
  std::vector<double> Pi_cantilever, Pi_substrate; ///< disjoining pressure, eqn (5)
};

/// The Jacobian dR/du of a solver's equations at one point, factorised: solve(r) returns the
/// du with J du = r. Residuals r are in the units of EquilibriumSolver::residual_at (unscaled),
/// du in the solver's unknowns; the solver's own scaling stays inside.
class Linearisation {
 public:
  virtual ~Linearisation() = default;
  virtual Eigen::VectorXd solve(const Eigen::VectorXd& r) const = 0;
};

/// How an accepted solve got there, a sum of these bits (curve.csv `solve_flags`; 0: a clean
/// solve at the nominal tolerance from the predicted guess).
enum SolveFlag : unsigned {
  kSolveLoosened = 1, ///< accepted with its residual above the nominal tolerance, inside the
                      ///< solver's acceptance band (shooting: <= 10 fnormtol after KINSOL
                      ///< stalled; FEM: at the residual's roundoff floor)
  kSolveRetried = 2,  ///< the predicted guess failed; solved again from the last point itself
  kSolveRescued = 4,  ///< solved only by the solver's fallback mode (multiple shooting: residuals
                      ///< from Jacobian passes)
};

struct SolveSummary {
  bool ok = false;
  unsigned flags = 0; ///< SolveFlag bits of an accepted solve
  std::string message;
  int iterations = 0;
  double residual = 0;
  long integration_steps = 0;
};

class EquilibriumSolver {
 public:
  virtual ~EquilibriumSolver() = default;
  virtual std::string name() const = 0;
  /// The undeformed sphere placed for the given control (a starting guess).
  virtual Eigen::VectorXd sphere_guess(const Control& c) const = 0;
  /// Solves in place from the guess in u.
  virtual SolveSummary solve(const Control& c, Eigen::VectorXd& u) = 0;
  /// The solution u sampled for the observable layer (src/observe/): observe() and profile()
  /// are observe::observables() and observe::profile() of it.
  virtual ::afm::observe::Meridian meridian(const Eigen::VectorXd& u) = 0;
  virtual Observables observe(const Eigen::VectorXd& u) = 0;
  virtual Profile profile(const Eigen::VectorXd& u) = 0;
  /// Value of the given control quantity at the solution u.
  virtual double control_value(ControlKind kind, const Eigen::VectorXd& u) const = 0;
  /// Moves the cantilever position unknown z_cs of u by dz (nothing else), so that a state can
  /// start a solve on a model whose tip places z_cs differently (path/wall_homotopy.hpp).
  virtual void shift_cantilever(Eigen::VectorXd& u, double dz) const = 0;
  /// du/d(c.value) at u, the solution of the solver's last successful solve under c.kind, from
  /// that solve's factorised Jacobian (the tangent predictor of natural continuation); under
  /// arclength control the branch's tangent, up to its length and sign (the retry of an
  /// arclength step whose secant failed, branch_arclength.cpp); false where the solver has none
  /// for u and c.kind (the caller then extrapolates by secant).
  virtual bool tangent(const Control& /*c*/, const Eigen::VectorXd& /*u*/, Eigen::VectorXd& /*du*/) const {
    return false;
  }
  /// The equations' residual R(u) under c, unscaled (its value does not depend on how the
  /// solver scales rows), so that residuals of solvers on different models with the same
  /// unknowns' layout can be subtracted (parameter derivatives, sim/curve_derivatives.hpp).
  /// False where the equations cannot be evaluated at u (a domain exit) or the solver has none.
  virtual bool residual_at(const Control& /*c*/, const Eigen::VectorXd& /*u*/, Eigen::VectorXd& /*R*/) {
    return false;
  }
  /// The exact Jacobian of residual_at at u, freshly computed and factorised; nullptr where the
  /// solver has none or it cannot be evaluated.
  virtual std::unique_ptr<Linearisation> linearise(const Control& /*c*/, const Eigen::VectorXd& /*u*/) {
    return nullptr;
  }
  /// The bound on the solve in progress that solve() polls (path/run_budget.hpp); nullptr: none.
  /// The caller keeps it alive while set (path::trace_curve sets and clears it).
  void set_interrupt(const SolveInterrupt* i) { interrupt_ = i; }
  const SolveInterrupt* interrupt() const { return interrupt_; }

 protected:
  /// True where the solve in progress must end now (its message: interrupt()->message()).
  bool interrupted() const { return interrupt_ && interrupt_->tripped(); }

 private:
  const SolveInterrupt* interrupt_ = nullptr;
};

} // namespace afm::path

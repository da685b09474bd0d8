#pragma once
// The secondary equilibrium solver (issue 4): a Galerkin FEM with cubic B-splines on the whole
// meridian, pole to pole, on the same physics core as the multiple-shooting solver
// (model::MembraneLaw, BendingLaw, Wall, FluidLaw; no tension or potential is re-derived here).
//
// Unknowns u = (a_0 .. a_{n-1}, p, z_cs): a the free B-spline coefficients of r(xi) and z(xi)
// (xi = s0 / pi, interleaved r, z per basis function), p = P_G - P_A, z_cs the cantilever
// position. The pole conditions (11a-c) of the paper are built into the coefficient map:
// r = 0 and r_xixi = 0, z_xi = 0 at xi = 0 and 1.
//
// Equations (FORMULATION.md section 6, docs/formulation.md section 10): stationarity of
//   L(a, p, z_cs) = U_T - p V,
//   U_T = 2 pi int_0^pi { sin s0 [W(lambda_s, lambda_phi) + W_b(K_s, K_phi)]
//                         + r lambda_s (gamma + w_c + w_s) } ds0,   V = -pi int r^2 z' ds0,
// with respect to a; the fluid law p = p(V) (gas; equivalent to stationarity of U_T + W_gas)
// or V = V0 (liquid, p the Lagrange multiplier); one control equation (z_cs, pole gap or pole
// height). Gradient and Hessian are exact (second-order forward mode, hyper_dual.hpp); Newton
// with a backtracking line search on Eigen's SparseLU.
#include <Eigen/Sparse>
#include <functional>
#include <utility>
#include <vector>
#include "fem/bspline.hpp"
#include "model/model.hpp"
#include "path/equilibrium_solver.hpp"

namespace afm::fem {

struct FemSettings {
  int elements = 400;                  ///< number of cubic elements, pole to pole
  std::vector<double> breaks;          ///< explicit breakpoints in xi (overrides elements)
  bool graded = true;                  ///< graded_breaks() from kb^, deltaA^; false: uniform
  double grading_ratio = 0.0;          ///< fine/coarse density ratio; 0: automatic
  double max_pole_deformation = 0.05;  ///< Delta^ per pole the curve will reach (for the grading)
  int gauss_points = 5;                ///< per element
  int max_iterations = 60;
  double residual_tol = 1e-10;         ///< on the scaled residual, relative to the tension scale
  double step_tol = 1e-10;             ///< on the Newton step (lengths in R0, p in the tension scale)
  int samples_per_element = 8;         ///< for the contact measures and profiles
};

class FemSolver final : public path::EquilibriumSolver {
 public:
  FemSolver(const model::Model& m, FemSettings s);
  std::string name() const override { return "fem"; }
  Eigen::VectorXd sphere_guess(const path::Control& c) const override;
  path::SolveSummary solve(const path::Control& c, Eigen::VectorXd& u) override;
  path::Observables observe(const Eigen::VectorXd& u) override;
  path::Profile profile(const Eigen::VectorXd& u) override;
  ::afm::observe::Meridian meridian(const Eigen::VectorXd& u) override;
  double control_value(path::ControlKind kind, const Eigen::VectorXd& u) const override;
  void shift_cantilever(Eigen::VectorXd& u, double dz) const override { u(index_zcs()) += dz; }
  bool residual_at(const path::Control& c, const Eigen::VectorXd& u, Eigen::VectorXd& R) override {
    return residual(c, u, R, nullptr) && R.allFinite();
  }
  std::unique_ptr<path::Linearisation> linearise(const path::Control& c, const Eigen::VectorXd& u) override;

  int n_unknowns() const { return n_free_ + 2; }
  int elements() const { return basis_.elements(); }
  const std::vector<double>& breaks() const { return basis_.breaks(); }
  Eigen::Index index_p() const { return n_free_; }
  Eigen::Index index_zcs() const { return n_free_ + 1; }

  /// L = U_T - p V at u, with its gradient and (optionally) Hessian with respect to u.
  /// Returns false when a quadrature point leaves the physical domain (r <= 0, lambda_s = 0).
  bool lagrangian(const Eigen::VectorXd& u, double& L, Eigen::VectorXd* grad,
                  Eigen::SparseMatrix<double>* hess) const;
  /// The (unscaled) equations and their Jacobian; false as for lagrangian().
  bool residual(const path::Control& c, const Eigen::VectorXd& u, Eigen::VectorXd& F,
                Eigen::SparseMatrix<double>* J) const;

  /// Position and s0-derivatives of the meridian at s0.
  struct Point { double s0, r, z, r1, z1, r2, z2; };
  Point point(const Eigen::VectorXd& u, double s0) const;

  /// Unknowns of the meridian s0 -> (r, z) (least squares at the quadrature points, in the
  /// space that satisfies the pole conditions), with the given p and z_cs.
  Eigen::VectorXd fit(const std::function<std::pair<double, double>(double)>& rz, double p, double zcs) const;
  /// A solution of another FEM mesh carried over to this one (a starting guess).
  Eigen::VectorXd transfer(const FemSolver& from, const Eigen::VectorXd& u) const;

 private:
  struct Dof { int index = -1; double factor = 0.0; }; ///< a basis coefficient as factor * a_index
  /// Coefficient of basis j for coordinate c (0 = r, 1 = z).
  double coefficient(const Eigen::VectorXd& u, int c, int j) const {
    const Dof& d = map_[static_cast<size_t>(c)][static_cast<size_t>(j)];
    return d.index < 0 ? 0.0 : d.factor * u(d.index);
  }
  /// The sampled meridian at an interior point (throws where the shape leaves the domain).
  ::afm::observe::MeridianPoint sample(const Point& pt) const;
  /// The north (or south) pole of the sampled meridian.
  ::afm::observe::MeridianPoint pole_sample(bool north, const Eigen::VectorXd& u) const;
  double wall_offset() const; ///< z_cs above the cantilever's lowest point (Wall::apex_offset)
  Eigen::VectorXd row_scales() const;

  const model::Model& m_;
  FemSettings set_;
  CubicBSpline basis_;
  GaussRule gauss_;
  std::vector<Dof> map_[2];
  int n_free_ = 0;
  int gauge_dof_ = -1;         ///< without any wall potential: z-row replaced by z(1/2) = (z_cs - offset)/2
  std::vector<Dof> gauge_row_; ///< z(xi = 1/2) as a combination of free dofs
  double tension_scale_ = 1e-3;
  Eigen::VectorXd unit_sphere_; ///< free coefficients of the unit sphere centred at z = 0
};

} // namespace afm::fem

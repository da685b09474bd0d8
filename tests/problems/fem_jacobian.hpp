#pragma once
// The FEM's exact Jacobian against central finite differences (tests only).
#include <algorithm>
#include <cmath>
#include <Eigen/Sparse>
#include "fem/fem_solver.hpp"

namespace afm::testcases {

/// Perturbs a converged FEM state smoothly, so that every term is active and nothing is at
/// equilibrium.
inline void perturb_fem_state(const fem::FemSolver& solver, Eigen::VectorXd& u) {
  for (Eigen::Index i = 0; i + 2 < u.size(); ++i) u(i) += 1e-3 * std::sin(0.37 * static_cast<double>(i));
  u(solver.index_p()) += 1e-3;
}

struct JacobianCheck {
  bool evaluated = false; ///< every residual evaluation stayed in the physical domain
  double worst = 0.0;     ///< max |J - J_fd|
  double scale = 0.0;     ///< max |J|
};

/// Column by column, steps 1e-6 (1e-8 for the pressure).
inline JacobianCheck fem_jacobian_vs_fd(const fem::FemSolver& solver, const path::Control& ctl,
                                        const Eigen::VectorXd& u) {
  JacobianCheck r;
  Eigen::VectorXd F, Fp, Fm;
  Eigen::SparseMatrix<double> J;
  if (!solver.residual(ctl, u, F, &J)) return r;
  const Eigen::MatrixXd Jd(J);
  for (Eigen::Index j = 0; j < u.size(); ++j) {
    const double h = 1e-6 * (j == solver.index_p() ? 1e-2 : 1.0);
    Eigen::VectorXd up = u, um = u;
    up(j) += h;
    um(j) -= h;
    if (!solver.residual(ctl, up, Fp, nullptr) || !solver.residual(ctl, um, Fm, nullptr)) return r;
    r.worst = std::max(r.worst, ((Fp - Fm) / (2 * h) - Jd.col(j)).lpNorm<Eigen::Infinity>());
    r.scale = std::max(r.scale, Jd.col(j).lpNorm<Eigen::Infinity>());
  }
  r.evaluated = true;
  return r;
}

} // namespace afm::testcases

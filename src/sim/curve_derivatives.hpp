#pragma once
// Parameter derivatives of a traced force curve (issue 9 item 7): dF/dp at fixed Delta_C for a
// case-file key p, at every point of the contact branch, by the implicit-function theorem on
// the converged equations, not by re-tracing the curve.
//
// At a point solved under control c (pole height, or z_cs), R(u; p, c) = 0 gives
//   du/dp = -J^-1 dR/dp,   du/dc = -J^-1 dR/dc,
// J the fresh Jacobian at u (EquilibriumSolver::linearise), dR/dp a central difference of the
// residual at fixed u between the models at p +- h (the same unknowns' layout, make_solver_like),
// dR/dc a difference in the control value. The force F and the cantilever position z_cs (SI,
// each model its own scales) then move as
//   dF/dp|_z = F_p - F_c z_p / z_c,    dF/dz|_p = F_c / z_c,
// with F_p = dF/dp along (du/dp, p) and F_c = dF/dc along du/dc, directional differences of
// the observables. Delta_C = z_cs(F = 0) - z_cs (eqn 7) counts from the zero-force point, which
// moves with p: dz0/dp = -(dF/dp|_z)/(dF/dz) at the curve's first point (F = 0), so
//   dF/dp|_{Delta_C} = dF/dp|_z + dF/dz|_p dz0/dp.
#include <string>
#include <vector>

#include "model/case.hpp"
#include "path/continuation.hpp"
#include "path/equilibrium_solver.hpp"

namespace afm::sim {

struct DerivativeSettings {
  /// Relative step h/|p| of the differences in p (central; one-sided of second order where
  /// p - h is not allowed, e.g. nu = 0.5; from p = 0 the key's natural scale times this).
  /// Measured against differences of exactly solved curves (tests/test_curve_derivatives.cpp):
  /// the O(h^2) truncation dominates above ~1e-3 (delta_a past buckling: 1.9e-2 at h = 1e-2,
  /// 2.3e-4 at 1e-3), the integration noise over h below ~1e-4 (w0 on a lipid shell: 1.6e-4 at
  /// 1e-4); at 3e-4 every key of the tests is within 5e-5.
  double relative_step = 3e-4;
};

struct CurveDerivatives {
  std::vector<std::string> keys;             ///< canonical names
  std::vector<std::vector<double>> dforce;   ///< [key][point]: dF/dkey [N per SI unit of the key]
  std::vector<double> dzero;                 ///< [key]: d z_cs(F = 0)/dkey [m per SI unit]
};

/// Derivatives along `curve` (traced by `solver` on make_model(c)) with respect to each key of
/// `keys`. Throws std::invalid_argument for an unknown key or one that does not apply to the
/// case (case_keys.hpp), and std::runtime_error naming the point where a linearisation or a
/// perturbed residual fails.
CurveDerivatives curve_derivatives(const model::Case& c, path::EquilibriumSolver& solver,
                                   const path::ForceCurve& curve, const std::vector<std::string>& keys,
                                   const DerivativeSettings& settings = {});

/// True when some key changes one wall only (cantilever.w0, substrate.delta_a, tip_radius, ...)
/// while the case's walls are symmetric: the curve must then be traced pole to pole.
bool derivatives_need_pole_to_pole(const model::Case& c, const std::vector<std::string>& keys);

} // namespace afm::sim

#pragma once
// The solution record both equilibrium solvers hand to the observable layer (issue 10 item 1):
// the meridian of one equilibrium sampled in the reference arc length s0, with the quadrature
// of the integrals over s0. Each solver says only how it samples its solution into a Meridian
// (shooting: integrated segments; FEM: the spline at chosen points); everything reported from a
// solution (observe/observables.hpp) is computed from the record alone.
#include <array>
#include <vector>
#include "model/model.hpp"

namespace afm::observe {

/// The shell at one s0 of its meridian (docs/formulation.md sections 2-3).
struct MeridianPoint {
  double s0 = 0, r = 0, z = 0, psi = 0;
  double n_r = 0, n_z = 1;           ///< outward normal (sin psi, cos psi)
  double lam_s = 1, lam_phi = 1;     ///< stretches
  double K_s = 0, K_phi = 0;         ///< bending strains lambda kappa - 1
  double kappa_s = 1, kappa_phi = 1; ///< curvatures of the deformed meridian (kappa_phi = n_r / r)
  double tau_s = 0, tau_phi = 0;     ///< tensions
  double m_s = 0, m_phi = 0;         ///< bending moments
};

/// Integrands over s0, per radian of the parallel circle, of the energies and force integrals.
enum Density {
  D_STRETCH = 0, ///< sin s0 W                           -> W_str
  D_BEND,        ///< sin s0 W_b                         -> W_b
  D_INT_C,       ///< r lambda_s w_c                     -> W_int (cantilever)
  D_INT_S,       ///< r lambda_s w_s                     -> W_int (substrate)
  D_AREA,        ///< r lambda_s                         -> area, W_s
  D_TRAC_C,      ///< r lambda_s (dw_c/dn + 2H w_c) n_z  eqn (6), cantilever
  D_TRAC_S,      ///< r lambda_s (dw_s/dn + 2H w_s) n_z  eqn (6), substrate
  D_PULL_S,      ///< r lambda_s dw_s/dz                 the substrate's pull on the sampled part
  N_DENSITIES
};
using Densities = std::array<double, N_DENSITIES>;

/// The integrands at p (the walls' potentials and their gradients evaluated here, the curvature
/// 2H = kappa_s + kappa_phi of the outward normal). False where a wall's gap is undefined at p.
bool densities(const model::Model& m, const MeridianPoint& p, double z_cs, Densities& d);

/// One equilibrium. Lengths in R0, pressures and tensions in the model's scales.
struct Meridian {
  double z_cs = 0;         ///< cantilever position; the substrate is the plane z = 0
  double overpressure = 0; ///< P_G - P_A
  double volume = 0;       ///< of the whole shell (shooting: the V state; FEM: its quadrature)
  /// True: the points cover the upper half, s0 in [0, pi/2], and the lower half is its mirror
  /// image z -> z_cs - z with the walls exchanged (the equatorially symmetric problem).
  bool mirrored = false;
  /// Increasing s0: the north pole first (r = 0; its kappa_s the pole's curvature), then the
  /// interior samples, then the south pole (or, mirrored, the last point is on the equator).
  std::vector<MeridianPoint> points;
  /// The integrals over the sampled part: I = sum_k weight[k] density[k] in this order.
  std::vector<double> weight;
  std::vector<Densities> density;
  double equator_n_z = 0; ///< mirrored: the vertical stress resultant per radian at the equator cut

  void add_node(double w, const Densities& d) {
    weight.push_back(w);
    density.push_back(d);
  }
  const MeridianPoint& north_pole() const { return points.front(); }
};

} // namespace afm::observe

#pragma once
// The dimensionless model every solver works on: lengths in R0, tensions in chi,
// pressures in chi/R0, forces in chi R0, energies in chi R0^2 (eqn 9, FORMULATION.md section 1).
#include "model/bending.hpp"
#include "model/case.hpp"
#include "model/fluid.hpp"
#include "model/membrane_laws.hpp"
#include "model/walls.hpp"

namespace afm::model {

/// Dimensionless groups of eqn (9), with kb^ from eqn (10) for a polymer shell.
struct Groups {
  double kb_hat = 0;    ///< kb / (chi R0^2)
  double PA_hat = 0;    ///< P_A R0 / chi
  double gamma_hat = 0; ///< gamma_BW / chi
  double W0_hat = 0;    ///< w0 / chi (cantilever)
  double A_hat = 0;     ///< A / (chi R0^2) (cantilever; sign as in eqn 2)
  double dA_hat = 0;    ///< deltaA / R0 (cantilever)
};

/// Scales that take the dimensionless model back to SI at the edges.
struct Scales {
  double length = 1;   ///< R0 [m]
  double tension = 1;  ///< chi [N/m]
  double pressure() const { return tension / length; }
  double force() const { return tension * length; }
  double energy() const { return tension * length * length; }
};

struct Model {
  MembraneLaw law;
  BendingLaw bending;
  double gamma = 0; ///< surface tension gamma^
  Wall cantilever;  ///< upper wall, position z_cs (flat: its plane; sphere: its centre; general tip: its apex)
  Wall substrate;   ///< lower wall, the plane z = 0
  FluidLaw fluid;
  Groups groups;
  Scales scales;
  /// Isotropic tension of the unloaded shell, tau(1, 1): zero unless it is pre-stretched.
  double unloaded_tension() const { return law.tension_s(1.0, 1.0); }
  /// True when cantilever and substrate are the same flat wall with the same potential, so
  /// the equatorially symmetric half problem applies.
  bool symmetric() const;
};

/// Eqns (9), (10): the one place where a dimensional Case becomes the dimensionless Model.
/// Throws std::invalid_argument naming the offending key when the case is inconsistent.
Model make_model(const Case& c);

} // namespace afm::model

#pragma once
// Enclosed fluid, eqn (8) (dimensionless: pressures in chi/R0, volumes in R0^3).
//   gas:    P_G V^g = P0 V0^g,  P0 = PA + 2 gamma,  V0 = 4 pi / 3    (8a; g = 0 isobaric)
//   liquid: V = V0, P_G is a Lagrange multiplier                      (8b)
// The solvers use the overpressure p = P_G - P_A.
// Drainage (effects.drainage_compliance, docs/effects.md): a liquid leaves through the shell as
// its pressure rises, V = V0 - c (P_G - P0); c = 0 is (8b). In equilibrium this is the linear
// pressure law P_G = P0 + (V0 - V)/c, whose work enters compression_energy.
#include <cmath>
#include "model/case.hpp"

namespace afm::model {

struct FluidLaw {
  FluidKind kind = FluidKind::Gas;
  double g = 1.07;   ///< polytropic exponent
  double PA = 0.0;   ///< ambient pressure PA^
  double P0 = 0.0;   ///< pressure of the unloaded shell, PA^ + 2 (gamma^ + unloaded tension)
  double drainage = 0.0; ///< c^ = c chi / R0^4 (liquid): V = V0 - c^ (P_G - P0)
  static constexpr double V0 = 4.0 * M_PI / 3.0;

  bool incompressible() const { return kind == FluidKind::Liquid; }
  /// Overpressure p(V) = P0 (V0/V)^g - PA for the gas law.
  double overpressure(double V) const { return P0 * std::pow(V0 / V, g) - PA; }
  double doverpressure_dV(double V) const { return -g * P0 * std::pow(V0 / V, g) / V; }
  /// The liquid's volume condition, zero in equilibrium: V - V0 + c (P_G - P0) (8b with drainage).
  double volume_condition(double V, double p) const {
    if (drainage == 0.0) return V - V0;
    return V - V0 + drainage * (p + PA - P0);
  }
  /// d volume_condition / dp.
  double dvolume_condition_dp() const { return drainage; }
  /// Stored energy of compression, W_c = -int_{V0}^{V} (P_G - P_A) dV' (zero for a liquid that
  /// keeps its volume; with drainage, P_G = P0 + (V0 - V)/c).
  double compression_energy(double V) const {
    if (incompressible()) {
      if (drainage == 0.0) return 0.0;
      return -(P0 - PA) * (V - V0) + (V - V0) * (V - V0) / (2.0 * drainage);
    }
    double gas_work; // int_{V0}^{V} P_G dV'
    if (std::abs(g - 1.0) < 1e-12) gas_work = P0 * V0 * std::log(V / V0);
    else gas_work = P0 * std::pow(V0, g) * (std::pow(V, 1.0 - g) - std::pow(V0, 1.0 - g)) / (1.0 - g);
    return -(gas_work - PA * (V - V0));
  }
};

} // namespace afm::model

#pragma once
// The analytic laws of the paper, section II-B, in one place: eqn (10) both ways, Reissner
// (13a, b), Pogorelov (14), the buckling point (15), the pressure-dominated cubic law (16a, b)
// and the sums (17a, b). Everything else (the path follower's scales, the tests, the
// validation tables and plots) takes them from here.
//
// Dimensionless as in eqn (9): lengths in R0, forces in chi R0 (so chi = 1 inside), pressures
// in chi / R0. Delta is the deformation of one pole; Delta_C = 2 Delta the cantilever's
// travel, D0 = 2 R0 (the equatorially symmetric arrangement the paper writes them for).
// The SI helpers at the end take and give SI values.
#include <vector>

#include "model/model.hpp"

namespace afm::model::asymptotes {

// ---- eqn (10): shell moduli of a polymer shell -------------------------------------------

/// Eqn (10): kb^ = kb / (chi R0^2) = (h/R0)^2 / (12 (1 - nu^2)) with chi = E h. Valid for a
/// shell of one isotropic material, thin (h/R0 << 1); nu in (-1, 0.5].
double kb_hat_from_thickness(double h_hat, double nu);
/// Eqn (10) inverted: h/R0 = sqrt(12 (1 - nu^2) kb^). For a lipid shell (chi, kb given) this
/// is the equivalent thickness, the one a polymer shell with the same chi and kb would have.
double thickness_from_kb_hat(double kb_hat, double nu);

// ---- eqns (13)-(17), dimensionless ---------------------------------------------------------

/// Eqn (13a), Reissner: F^ = 8 sqrt(Y^ kb^) Delta^ (the paper's 8 sqrt(chi kb) Delta / R0, with
/// Y^ = 1: its 2-d Young's modulus is chi; for a law with small-strain Poisson ratio nu_s the
/// point-load stiffness takes Y^ = 2 (1 - nu_s), MembraneLaw::small_strain_youngs()).
/// Valid for a point-like contact on a thin shell before buckling: Delta small against the
/// bending length sqrt(R0 h) (the slope falls below it like sqrt(Delta/h) as the contact
/// flattens, tests/test_reissner_curve.cpp) and the gas's resistance negligible (16b below
/// 13a, Delta^2 << 2 sqrt(kb^) / pi).
double reissner_13a(double kb_hat, double delta, double youngs_hat = 1.0);
/// Eqn (13b), the same in the cantilever's travel: F^ = 8 sqrt(Y^ kb^) Delta_C / D0
/// = 4 sqrt(Y^ kb^) Delta_C^. Valid as (13a), for cantilever and substrate alike (Delta_C = 2 Delta).
double reissner_13b(double kb_hat, double delta_c, double youngs_hat = 1.0);
/// dF^/dDelta_C^ of eqn (13b): 4 sqrt(Y^ kb^).
double reissner_slope_13b(double kb_hat, double youngs_hat = 1.0);
/// The end of (13a)'s range against the cubic term: the Delta / R0 at which (16b) has grown to
/// `fraction` of (13a), Delta^2 = 2 fraction sqrt(Y^ kb^) / pi (fraction 1: where (17b)'s two
/// terms are equal).
double reissner_range_end(double kb_hat, double fraction, double youngs_hat = 1.0);

/// 12 sqrt(3.56) = 22.64, the coefficient of eqn (14) in its kb form (the paper rounds it to 22.6).
double pogorelov_coefficient();
/// Eqn (14), Pogorelov: F^ = 12 sqrt(3.56) (Delta/h)^(1/2) kb^, h^ = h / R0 (eqn 10 for a lipid
/// shell). Valid after buckling (Delta/h beyond eqn 15's 2.5) of a thin shell whose dimple is
/// not stiffened by the fluid (isobaric gas, or a small PA^): the force grows like Delta^(1/2).
double pogorelov_14(double kb_hat, double h_hat, double delta);

/// Eqn (15): the Pogorelov regime starts at Delta/h = 2.5 (simulations of ref. 31).
inline constexpr double buckling_delta_over_h_15 = 2.5;
/// Eqn (15) as the cantilever's travel at buckling: Delta_C / R0 = 2 x 2.5 h / R0. Valid for
/// polymer shells with a compressible core that buckle (PAH/PSS: Delta ~ 63 nm for h = 25 nm);
/// a liquid core or a strong gas resistance bypasses buckling (section II-B).
double buckling_delta_c_15(double h_hat);

/// Eqn (16a), the contact region's overpressure balancing the film:
/// F^ = 3 pi P0^ Delta^3 (1 - 1 / (4 / (3 P0^) + 1)), P0^ = P0 R0 / chi, P0 = PA + 2 gamma / R0.
/// Valid when buckling is bypassed (lipid shells with a gas core, liquid-filled capsules) and
/// stretching dominates bending (kb^ << 1), Delta/R0 up to ~0.2 (section III-C). P0^ <= 0
/// gives 0 (no gas resistance).
double cubic_16a(double P0_hat, double delta);
/// Eqn (16b), the limit chi / (R0 P0) << 1 of (16a) (incompressible core, Lulevich's cubic law):
/// F^ = 4 pi Delta^3. Validity as (16a).
double cubic_16b(double delta);
/// Eqn (17a): F^ = (13a) + (16a), the transition region's Reissner term plus the contact region's
/// cubic term. Valid where buckling is precluded (a gas or liquid resisting compression),
/// from small Delta (Reissner) to Delta/R0 ~ 0.2 (cubic).
double reissner_cubic_17a(double kb_hat, double P0_hat, double delta, double youngs_hat = 1.0);
/// Eqn (17b): F^ = (13a) + (16b). Validity as (17a), with an incompressible core or chi / (R0 P0) << 1.
double reissner_cubic_17b(double kb_hat, double delta, double youngs_hat = 1.0);

// ---- the laws of one model along a curve ---------------------------------------------------

/// The laws evaluated for one Model at one Delta_C (dimensionless, Delta = Delta_C / 2).
struct AsymptoteValues {
  double delta_c = 0;            ///< Delta_C / R0
  double reissner_13b = 0;       ///< eqn (13b), with the law's 2-d Young's modulus
  double pogorelov_14 = 0;       ///< eqn (14), h from eqn (10) with the bending law's nu
  double cubic_16a = 0;          ///< eqn (16a) with P0^ = PA^ + 2 gamma^; a liquid core gives (16b)
  double cubic_16b = 0;          ///< eqn (16b)
  double reissner_cubic_17a = 0; ///< eqn (17a)
  double reissner_cubic_17b = 0; ///< eqn (17b)
};

/// The model's laws at Delta_C (dimensionless). kb^ and nu from the bending law, Y^ from the
/// membrane law, P0^ from the fluid; a liquid core is the incompressible limit of (16a).
AsymptoteValues at(const Model& m, double delta_c);
/// at() for each Delta_C of a curve.
std::vector<AsymptoteValues> along(const Model& m, const std::vector<double>& delta_c);
/// Eqn (10) inverted on the model: the (equivalent) thickness h / R0.
double thickness(const Model& m);

// ---- SI helpers ------------------------------------------------------------------------------

/// chi [N/m] and kb [N m] of a shell.
struct ShellModuli {
  double chi = 0;
  double kb = 0;
};
/// Young's modulus E [Pa] and thickness h [m] of a polymer shell.
struct PolymerShell {
  double E = 0;
  double h = 0;
};
/// Eqn (10) forward: chi = E h, kb = E h^3 / (12 (1 - nu^2)).
ShellModuli moduli_from_polymer(double E, double h, double nu);
/// Eqn (10) backward: h = sqrt(12 (1 - nu^2) kb / chi), E = chi / h.
PolymerShell polymer_from_moduli(double chi, double kb, double nu);
/// Eqn (13a) in the paper's first form, SI: F = 4 E h^2 / sqrt(3 (1 - nu^2)) Delta / R0 [N].
double reissner_13a_si(double E, double h, double nu, double R0, double delta);
/// Eqn (14) in the paper's first form, SI: F = [3.56 E^2 h^5 Delta / ((1 - nu^2)^2 R0^2)]^(1/2) [N]
/// (the Delta inside the bracket is lost in the paper's typesetting; its kb form has it).
double pogorelov_14_si(double E, double h, double nu, double R0, double delta);

} // namespace afm::model::asymptotes

#pragma once
// Dimensional description of one experiment, in SI units, exactly as a case file states it.
// The only place units exist inside the program (besides readers and writers in io/).
// model::make_model() turns it into the dimensionless model::Model (eqns 9, 10).
#include <optional>
#include <string>
#include <vector>

#include "model/measurement_effects.hpp"

namespace afm::model {

enum class LawKind { NeoHookean, MooneyRivlin, Skalak, Hookean };
enum class PotentialKind { AttractiveRepulsive, Hamaker, None };
enum class WallShape { Flat, Sphere, Paraboloid, Ellipsoid };
enum class FluidKind { Gas, Liquid };

struct ShellSpec {
  double radius = 0.0;                           ///< R0 [m]
  LawKind law = LawKind::NeoHookean;
  std::optional<double> youngs_modulus;          ///< E [Pa]   (polymer form, with thickness)
  std::optional<double> thickness;               ///< h [m]
  std::optional<double> area_dilatation_modulus; ///< chi [N/m] (lipid form, with bending_modulus)
  std::optional<double> bending_modulus;         ///< kb [N m]
  double poisson_ratio = 0.5;                    ///< nu, enters the bending law (and Hookean law)
  double mooney_rivlin_b = 0.0;                  ///< b of the paper's Mooney-Rivlin family
  double skalak_c = 1.0;                         ///< C of the Skalak law
  double surface_tension = 0.0;                  ///< gamma_BW [N/m]
};

struct FluidSpec {
  FluidKind kind = FluidKind::Gas;
  double polytropic_exponent = 1.07;  ///< gamma of eqn (8a); 1 isothermal, 0 isobaric
  double ambient_pressure = 101325.0; ///< P_A [Pa]
};

struct WallSpec {
  WallShape shape = WallShape::Flat;
  double tip_radius = 0.0;             ///< Rc [m]: sphere radius, or paraboloid apex radius
  double tip_semi_axis_radial = 0.0;   ///< a [m], ellipsoid
  double tip_semi_axis_vertical = 0.0; ///< c [m], ellipsoid
  PotentialKind potential = PotentialKind::AttractiveRepulsive;
  double w0 = 0.0;                             ///< depth of eqn (1) [N/m]
  double delta_a = 0.0;                        ///< deltaA of eqn (1) [m]
  double hamaker = 0.0;                        ///< A of eqn (2) [J]; negative = repulsive (eqn 2)
};

enum class SolverKind { Shooting, Fem };
/// How the contact branch is followed (path::Continuation): natural steps in the north-pole
/// height, or pseudo-arclength steps in (solution, z_cs) that pass folds in z_cs.
enum class ContinuationKind { Natural, Arclength };

struct RunSpec {
  double max_deformation = 0.0; ///< largest Delta_C [m]
  std::optional<double> max_force;   ///< stop earlier when F exceeds it [N]
  int points = 100;             ///< number of points on the contact branch
  SolverKind solver = SolverKind::Shooting;
  std::string integrator = "cvodes"; ///< "cvodes" (BDF); others later
  ContinuationKind continuation = ContinuationKind::Natural; ///< [run] continuation
  double tolerance = 1e-8;      ///< relative tolerance of the segment integration
  int segments = 0;             ///< 0: chosen from the groups
  std::vector<double> snapshots; ///< Delta_C values [m] at which shapes are written (the reader puts 4 evenly spaced ones when the key is absent; empty: none)
  int max_solves = 0;           ///< budget of equilibrium solves of the path following; 0: none
  double time_limit = 0.0;      ///< budget of wall time of the path following [s]; 0: none
  /// Wall time one equilibrium solve may take [s] (0: none), checked inside the solve: a Newton
  /// solve on slow integrations ends there instead of holding a fit or a sweep for minutes.
  double solve_time_limit = 120.0;
};

/// [effects]: what the base model leaves out, each key absent = off = the base model exactly
/// (docs/effects.md; the table of effects the diagnosis enumerates is model/effects.hpp).
struct EffectsSpec {
  std::optional<double> yield_stress; ///< sigma_y [Pa] (polymer form): m_p = sigma_y h^2 / 4
  std::optional<double> yield_moment; ///< m_p [N], the fully plastic bending moment per unit length
  double prestretch = 1.0;            ///< radius / stress-free radius (>= 1; 1: stress-free)
  double drainage_compliance = 0.0;   ///< c [m^3/Pa], liquid only: V = V0 - c (P_G - P0)
  MeasurementEffects measurement;     ///< transforms of the curve into what the instrument reports
};

struct Case {
  std::string name;   ///< from the file name or [case] name
  std::string source; ///< path of the case file, for messages
  ShellSpec shell;
  FluidSpec fluid;
  WallSpec cantilever;
  WallSpec substrate;
  RunSpec run;
  EffectsSpec effects;
};

} // namespace afm::model

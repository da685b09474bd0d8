#include "model/effects.hpp"

#include <cmath>
#include <limits>

namespace afm::model {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kNominalExponent = 1.07; ///< FluidSpec's default, the paper's gas exponent
} // namespace

const std::vector<Effect>& effect_library() {
  static const std::vector<Effect> library{
      {"plastic_bending", EffectKind::Physical,
       {{"yield_stress", "Pa", kInf, 1e6, 1e9, "1 MPa - 1 GPa (polymers 20-100 MPa); polymer form only"},
        {"yield_moment", "N", kInf, 0.0, kInf, "sigma_y h^2 / 4 for the shell's sigma_y and h"}},
       true,
       "nothing before the first buckle; after it the force is lower and flatter, a plateau for strong yield"},
      {"prestress", EffectKind::Physical,
       {{"prestretch", "-", 1.0, 1.0, 1.05, "1 - 1.05 (a lipid monolayer ruptures at ~3-5 % area strain)"}},
       false,
       "a stiffer start (Reissner slope rises with the Laplace tension), buckling later"},
      {"gas_leakage", EffectKind::Physical,
       {{"polytropic_exponent", "-", kNominalExponent, 0.0, kNominalExponent,
         "0 (isobaric: the gas escapes as it is compressed) to the nominal 1.07"}},
       false,
       "a softer pressure-dominated upturn (eqn 16a with a smaller P0 gamma)"},
      {"drainage", EffectKind::Physical,
       {{"drainage_compliance", "m^3/Pa", 0.0, 0.0, kInf,
         "0 (impermeable) to >> R0^4 / chi (the shell's own volume compliance: free drainage)"}},
       false,
       "a softer upturn of a liquid-filled capsule, towards the constant-pressure curve"},
      {"cantilever_compliance", EffectKind::Measurement,
       {{"cantilever_stiffness", "N/m", kInf, 0.01, 100.0, "0.01 - 100 N/m (AFM cantilevers)"}},
       false,
       "the whole curve bent to larger displacement by F / k_c: a softer slope, by the same law everywhere"},
      {"contact_offset", EffectKind::Measurement,
       {{"contact_offset", "m", 0.0, -kInf, kInf, "a few % of the largest deformation, either sign"}},
       false,
       "the curve shifted along the displacement axis"},
      {"force_baseline", EffectKind::Measurement,
       {{"force_offset", "N", 0.0, -kInf, kInf, "a few % of F_max, either sign"},
        {"force_tilt", "N/m", 0.0, -kInf, kInf, "a few % of F_max per largest deformation, either sign"}},
       false,
       "a line added to the force, also before contact"},
      {"sensitivity_scale", EffectKind::Measurement,
       {{"sensitivity_scale", "-", 1.0, 0.8, 1.25, "0.8 - 1.25 (deflection sensitivity off by up to ~20 %)"}},
       false,
       "the force scaled; on a Reissner-only curve confounded with the modulus (E h^2)"},
      {"adhesion", EffectKind::Core,
       {{"w0", "N/m", kNaN, 0.0, kInf, "eqn (1) depth"}, {"delta_a", "m", kNaN, 0.0, kInf, "eqn (1) range"}},
       false,
       "the wetting film: jump-in depth and the contact's width"},
      {"membrane_law", EffectKind::Core,
       {{"mooney_rivlin_b", "-", kNaN, 0.0, kInf, "law = \"mooney-rivlin\""},
        {"skalak_c", "-", kNaN, 0.0, kInf, "law = \"skalak\""}},
       true,
       "strain softening (Mooney-Rivlin b) or hardening (Skalak C) at large stretch"},
      {"tip_shape", EffectKind::Core,
       {{"tip_radius", "m", kNaN, 0.0, kInf, "cantilever shape = \"sphere\" or \"paraboloid\""}},
       false,
       "a softer start under a curved tip (indentation rather than flattening)"},
  };
  return library;
}

const Effect* find_effect(std::string_view name) {
  for (const Effect& e : effect_library())
    if (e.name == name) return &e;
  return nullptr;
}

bool effect_on(const Case& c, const Effect& e) {
  const EffectsSpec& x = c.effects;
  const MeasurementEffects& me = x.measurement;
  if (e.name == "plastic_bending") return x.yield_stress.has_value() || x.yield_moment.has_value();
  if (e.name == "prestress") return x.prestretch != 1.0;
  if (e.name == "gas_leakage")
    return c.fluid.kind == FluidKind::Gas && c.fluid.polytropic_exponent < kNominalExponent;
  if (e.name == "drainage") return x.drainage_compliance != 0.0;
  if (e.name == "cantilever_compliance") return me.cantilever_stiffness.has_value();
  if (e.name == "contact_offset") return me.contact_offset != 0.0;
  if (e.name == "force_baseline") return me.force_offset != 0.0 || me.force_tilt != 0.0;
  if (e.name == "sensitivity_scale") return me.sensitivity_scale != 1.0;
  return false;
}

} // namespace afm::model

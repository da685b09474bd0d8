#pragma once
// The effect library (issue 12; docs/effects.md): what the base model leaves out, as switches
// with one or two parameters each, off by default. This table is the one place that names
// them; the gap diagnosis enumerates it, adds one effect to the base model and refits.
//
//   physical (terms in the shared model, both solvers):
//     plastic_bending  yield_stress | yield_moment  [effects]  bending.hpp
//     prestress        prestretch                   [effects]  membrane_laws.hpp, model.cpp
//     gas_leakage      polytropic_exponent          [fluid]    fluid.hpp (eqn 8a)
//     drainage         drainage_compliance          [effects]  fluid.hpp
//   measurement (transforms of the curve, measurement_effects.hpp):
//     cantilever_compliance  cantilever_stiffness
//     contact_offset         contact_offset
//     force_baseline         force_offset, force_tilt
//     sensitivity_scale      sensitivity_scale
//   already in the base model (the diagnosis varies them from the case's values):
//     adhesion (w0, delta_a), membrane_law (mooney_rivlin_b | skalak_c), tip_shape (tip_radius)
//
// Parameter names are sim::case_keys() names (get_key / set_key); an [effects] key may also be
// spelled with its section, `effects.prestretch`.
#include <string_view>
#include <vector>

#include "model/case.hpp"

namespace afm::model {

enum class EffectKind {
  Physical,    ///< a term of the model: needs curves solved with it on
  Measurement, ///< a transform of a solved curve: no new solve
  Core,        ///< already a parameter of the base model
};

struct EffectParameter {
  std::string_view key;   ///< the case key (sim::case_keys name)
  std::string_view unit;  ///< its SI unit
  double off;             ///< the value at which the effect is off (inf: the key is absent; NaN: Core)
  double lo, hi;          ///< plausible physical range in SI (+-inf: set by the case, see `range`)
  std::string_view range; ///< the physical range in words
};

struct Effect {
  std::string_view name;                  ///< stable name: "plastic_bending", ...
  EffectKind kind;
  std::vector<EffectParameter> parameters;
  bool alternatives;                      ///< the parameters are alternative spellings of one
  std::string_view signature;             ///< what a curve shows when the effect is present
};

/// Every effect, physical first, then measurement, then those of the base model.
const std::vector<Effect>& effect_library();

/// The effect called `name`, or nullptr.
const Effect* find_effect(std::string_view name);

/// True when the case has the effect switched on (a parameter away from its off value; for
/// gas_leakage an exponent below the default 1.07). Always false for EffectKind::Core.
bool effect_on(const Case& c, const Effect& e);

} // namespace afm::model

#pragma once
// The numeric keys of a case file by name, read and written on a model::Case: what `fit
// --free`, `sweep --vary`, `curve --derivatives` and the diagnosis's candidates name.
//
// Names are the case file's: `radius`, `youngs_modulus`, ... ([shell]), `polytropic_exponent`,
// `ambient_pressure` ([fluid]), `cantilever.w0`, `substrate.delta_a`, ... (one wall), or a wall
// key without its section (`w0`, `delta_a`, `hamaker`) for both walls at once. A section
// prefix is accepted everywhere (`shell.radius`, `fluid.ambient_pressure`). The [effects] keys
// (model/effects.hpp) are read as their off value when off, except those whose off state is
// their absence (cantilever_stiffness, yield_stress, yield_moment): these do not apply until
// set_key switches them on.
#include <string>
#include <string_view>
#include <vector>

#include "io/units.hpp"
#include "model/case.hpp"

namespace afm::sim {

/// The case file's rule for the key's value.
enum class Sign { Positive, NonNegative, Negative, PoissonRange, Any, AtLeastOne };

struct CaseKey {
  std::string name;       ///< canonical: "youngs_modulus", "cantilever.w0", "w0"
  io::Dimension dimension;
  Sign sign;              ///< Positive / Negative: a fit may work in the logarithm of |value|
  std::string meaning;    ///< for --help and error messages
};

/// The rule of `sign` that `value` breaks ("must be > 0"), or nullptr when it keeps it; the one
/// check set_key applies (and the derivatives' choice of a one-sided difference).
const char* broken_rule(Sign sign, double value);

/// Every key get_key/set_key know, canonical names.
const std::vector<CaseKey>& case_keys();

/// The key `name` names (canonical or with a section prefix). Throws std::invalid_argument
/// `unknown key NAME; allowed: ...` listing case_keys().
const CaseKey& find_key(std::string_view name);

/// True when the key has a value in this case (youngs_modulus is absent in the lipid form,
/// tip_radius on a flat wall, hamaker with the attractive-repulsive potential).
bool key_applies(const model::Case& c, std::string_view name);

/// The key's SI value in `c`; for a both-walls key, the cantilever's. Throws
/// std::invalid_argument when the key does not apply to the case (saying why).
double get_key(const model::Case& c, std::string_view name);

/// Sets the key (both walls for a both-walls key). Throws std::invalid_argument when the key
/// does not apply, or the value is not finite or breaks the key's sign rule.
void set_key(model::Case& c, std::string_view name, double value);

/// KEY[,KEY...] as typed after `option` (--derivatives): each key checked with get_key on `c`.
/// Throws std::invalid_argument `OPTION: ...` for an unknown or inapplicable key, an empty key
/// or one given twice.
std::vector<std::string> parse_key_list(const std::string& list, const model::Case& c, const std::string& option);

/// "youngs_modulus, thickness, ..." for messages.
std::string key_list();

} // namespace afm::sim

#pragma once
// The dimensionless groups of eqn (9) as sweep axes (`afmshell sweep --vary kb_hat=...`). A
// group is set on a case by solving for one case input; chi and R0 are never changed, so the
// other groups stay where the case puts them and the groups can be set in any order:
//   kb_hat    -> bending_modulus = kb^ chi R0^2 (lipid form), or, polymer form, thickness
//                h = R0 sqrt(12 (1 - nu^2) kb^) (eqn 10 inverted) with youngs_modulus = chi / h
//   PA_hat    -> ambient_pressure = PA^ chi / R0
//   W0_hat    -> w0 = W0^ chi, both walls
//   gamma_hat -> surface_tension = gamma^ chi
//   dA_hat    -> delta_a = dA^ R0, both walls
//   A_hat     -> hamaker = A^ chi R0^2, both walls
#include <string>
#include <string_view>
#include <vector>

#include "model/case.hpp"

namespace afm::sim {

struct SweepGroup {
  std::string name;    ///< "kb_hat"
  std::string meaning; ///< "kb / (chi R0^2), eqn (9)"
};

/// The groups a sweep can vary, in the order of eqn (9).
const std::vector<SweepGroup>& sweep_groups();
bool is_sweep_group(std::string_view name);
/// "kb_hat, PA_hat, ..." for messages.
std::string sweep_group_list();

/// The canonical case keys (sim/case_keys.hpp) the group is solved for in this case, both walls
/// spelled out ("cantilever.w0", "substrate.w0"): {"bending_modulus"}, or {"thickness",
/// "youngs_modulus"} for a polymer shell's kb_hat.
std::vector<std::string> group_inputs(const model::Case& c, std::string_view group);

/// What set_group solves, with the held values, e.g. "kb_hat -> bending_modulus = kb_hat chi
/// R0^2 (lipid form; chi = 0.19 N/m, R0 = 2.1e-06 m held)".
std::string group_statement(const model::Case& c, std::string_view group);

/// Sets `group` to `value` by solving for its inputs. Throws std::invalid_argument naming the
/// group and the value when it breaks the group's rule (kb_hat, PA_hat, dA_hat > 0; W0_hat,
/// gamma_hat >= 0; A_hat < 0) or the inputs do not apply to the case (W0_hat with a Hamaker
/// wall, ...).
void set_group(model::Case& c, std::string_view group, double value);

/// The group's value in the case, as model::make_model computes it (the cantilever's for the
/// wall groups).
double get_group(const model::Case& c, std::string_view group);

} // namespace afm::sim

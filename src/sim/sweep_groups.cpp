#include "sim/sweep_groups.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "model/asymptotes.hpp"
#include "model/model.hpp"
#include "sim/case_keys.hpp"

namespace afm::sim {
namespace {

bool sweep_polymer_form(const model::Case& c) { return c.shell.youngs_modulus && c.shell.thickness; }

/// chi [N/m] as make_model takes it (chi = E h in the polymer form).
double chi_of(const model::Case& c) {
  if (sweep_polymer_form(c)) return *c.shell.youngs_modulus * *c.shell.thickness;
  if (c.shell.area_dilatation_modulus) return *c.shell.area_dilatation_modulus;
  throw std::invalid_argument("case " + c.name +
                              ": [shell] needs youngs_modulus + thickness, or area_dilatation_modulus + bending_modulus");
}

const SweepGroup& find_group(std::string_view name) {
  for (const SweepGroup& g : sweep_groups())
    if (g.name == name) return g;
  throw std::invalid_argument("unknown dimensionless group " + std::string(name) + "; allowed: " + sweep_group_list());
}

std::string g4(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

} // namespace

const std::vector<SweepGroup>& sweep_groups() {
  static const std::vector<SweepGroup> groups{
      {"kb_hat", "kb / (chi R0^2), eqns (9), (10)"},
      {"PA_hat", "P_A R0 / chi, eqn (9)"},
      {"gamma_hat", "gamma_BW / chi, eqn (9)"},
      {"W0_hat", "w0 / chi, eqn (9), both walls"},
      {"A_hat", "A / (chi R0^2), eqn (9), both walls"},
      {"dA_hat", "deltaA / R0, eqn (9), both walls"},
  };
  return groups;
}

bool is_sweep_group(std::string_view name) {
  for (const SweepGroup& g : sweep_groups())
    if (g.name == name) return true;
  return false;
}

std::string sweep_group_list() {
  std::string s;
  for (const SweepGroup& g : sweep_groups()) s += (s.empty() ? "" : ", ") + g.name;
  return s;
}

std::vector<std::string> group_inputs(const model::Case& c, std::string_view group) {
  const std::string g(find_group(group).name);
  if (g == "kb_hat") return sweep_polymer_form(c) ? std::vector<std::string>{"thickness", "youngs_modulus"}
                                            : std::vector<std::string>{"bending_modulus"};
  if (g == "PA_hat") return {"ambient_pressure"};
  if (g == "gamma_hat") return {"surface_tension"};
  if (g == "W0_hat") return {"cantilever.w0", "substrate.w0"};
  if (g == "A_hat") return {"cantilever.hamaker", "substrate.hamaker"};
  return {"cantilever.delta_a", "substrate.delta_a"};
}

std::string group_statement(const model::Case& c, std::string_view group) {
  const std::string g(find_group(group).name);
  const std::string held = "chi = " + g4(chi_of(c)) + " N/m, R0 = " + g4(c.shell.radius) + " m held";
  if (g == "kb_hat")
    return sweep_polymer_form(c) ? "kb_hat -> thickness = R0 sqrt(12 (1 - nu^2) kb_hat) (eqn 10 inverted, nu = " +
                                 g4(c.shell.poisson_ratio) + ") and youngs_modulus = chi / thickness (polymer form; " +
                                 held + ")"
                           : "kb_hat -> bending_modulus = kb_hat chi R0^2 (lipid form; " + held + ")";
  if (g == "PA_hat") return "PA_hat -> ambient_pressure = PA_hat chi / R0 (" + held + ")";
  if (g == "gamma_hat") return "gamma_hat -> surface_tension = gamma_hat chi (" + held + ")";
  if (g == "W0_hat") return "W0_hat -> w0 = W0_hat chi of both walls (" + held + ")";
  if (g == "A_hat") return "A_hat -> hamaker = A_hat chi R0^2 of both walls (" + held + ")";
  return "dA_hat -> delta_a = dA_hat R0 of both walls (" + held + ")";
}

void set_group(model::Case& c, std::string_view group, double value) {
  const std::string g(find_group(group).name);
  const auto bad = [&](const char* rule) {
    char b[64];
    std::snprintf(b, sizeof b, "%.17g", value);
    throw std::invalid_argument(g + " = " + b + ": " + rule);
  };
  if (!std::isfinite(value)) bad("must be finite");
  if ((g == "kb_hat" || g == "PA_hat" || g == "dA_hat") && !(value > 0)) bad("must be > 0");
  if ((g == "W0_hat" || g == "gamma_hat") && !(value >= 0)) bad("must be >= 0");
  if (g == "A_hat" && !(value < 0)) bad("must be < 0 (repulsive, eqn 2)");
  const double chi = chi_of(c), R0 = c.shell.radius;
  if (g == "kb_hat") {
    if (sweep_polymer_form(c)) {
      const double h = R0 * model::asymptotes::thickness_from_kb_hat(value, c.shell.poisson_ratio);
      set_key(c, "thickness", h);
      set_key(c, "youngs_modulus", chi / h);
    } else {
      set_key(c, "bending_modulus", value * chi * R0 * R0);
    }
  } else if (g == "PA_hat") {
    set_key(c, "ambient_pressure", value * chi / R0);
  } else if (g == "gamma_hat") {
    set_key(c, "surface_tension", value * chi);
  } else if (g == "W0_hat") {
    set_key(c, "w0", value * chi);
  } else if (g == "A_hat") {
    set_key(c, "hamaker", value * chi * R0 * R0);
  } else {
    set_key(c, "delta_a", value * R0);
  }
}

double get_group(const model::Case& c, std::string_view group) {
  const std::string g(find_group(group).name);
  const model::Groups gr = model::make_model(c).groups;
  if (g == "kb_hat") return gr.kb_hat;
  if (g == "PA_hat") return gr.PA_hat;
  if (g == "gamma_hat") return gr.gamma_hat;
  if (g == "W0_hat") return gr.W0_hat;
  if (g == "A_hat") return gr.A_hat;
  return gr.dA_hat;
}

} // namespace afm::sim

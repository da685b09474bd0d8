#include "sim/case_keys.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace afm::sim {
namespace {

using model::Case;
using model::WallSpec;
using D = io::Dimension;

enum class Wall { None, Cantilever, Substrate, Both };

struct Target {
  const CaseKey* key = nullptr;
  Wall wall = Wall::None;
  std::string leaf; ///< the name without a wall prefix
};

std::string strip_section(std::string_view name) {
  for (std::string_view p : {"shell.", "fluid.", "effects."})
    if (name.starts_with(p)) return std::string(name.substr(p.size()));
  return std::string(name);
}

Target resolve(std::string_view name) {
  const std::string n = strip_section(name);
  Target t;
  t.leaf = n;
  if (n.starts_with("cantilever.")) t.wall = Wall::Cantilever, t.leaf = n.substr(11);
  else if (n.starts_with("substrate.")) t.wall = Wall::Substrate, t.leaf = n.substr(10);
  for (const CaseKey& k : case_keys()) {
    if (k.name != t.leaf) continue;
    t.key = &k;
    const bool wall_key = t.leaf == "w0" || t.leaf == "delta_a" || t.leaf == "hamaker" || t.leaf == "tip_radius";
    if (t.wall != Wall::None && !wall_key) break;
    if (t.wall == Wall::None && wall_key) t.wall = t.leaf == "tip_radius" ? Wall::Cantilever : Wall::Both;
    return t;
  }
  throw std::invalid_argument("unknown key " + std::string(name) + "; allowed: " + key_list());
}

bool wall_key_applies(const WallSpec& w, const std::string& leaf, std::string* why) {
  using model::PotentialKind;
  using model::WallShape;
  auto no = [&](const std::string& reason) {
    if (why) *why = reason;
    return false;
  };
  if (leaf == "w0" || leaf == "delta_a")
    return w.potential == PotentialKind::AttractiveRepulsive ? true
                                                             : no("it is a parameter of potential = \"attractive-repulsive\"");
  if (leaf == "hamaker")
    return w.potential == PotentialKind::Hamaker ? true : no("it is a parameter of potential = \"hamaker\"");
  if (leaf == "tip_radius")
    return w.shape == WallShape::Sphere || w.shape == WallShape::Paraboloid
               ? true : no("it is the radius of shape = \"sphere\" or \"paraboloid\"");
  return true;
}

double* wall_field(WallSpec& w, const std::string& leaf) {
  if (leaf == "w0") return &w.w0;
  if (leaf == "delta_a") return &w.delta_a;
  if (leaf == "hamaker") return &w.hamaker;
  if (leaf == "tip_radius") return &w.tip_radius;
  return nullptr;
}

/// The field an [effects] key names (model/effects.hpp), nullptr with `why` set when it does not
/// apply; `create` switches an effect whose off state is the key's absence on (set_key).
double* effect_field(Case& c, const std::string& n, std::string* why, bool create) {
  auto& me = c.effects.measurement;
  auto absent = [&](std::optional<double>& v, const char* off) -> double* {
    if (v) return &*v;
    if (create) return &v.emplace(0.0);
    *why = std::string("the effect is off ([effects] ") + n + " absent: " + off + ")";
    return nullptr;
  };
  auto& fx = c.effects;
  if (n == "yield_stress") {
    if (!c.shell.thickness) {
      *why = "it needs the polymer form (youngs_modulus + thickness); yield_moment applies to every shell";
      return nullptr;
    }
    double* f = absent(fx.yield_stress, "elastic bending");
    if (f && create) fx.yield_moment.reset(); // one plastic moment: the other spelling goes
    return f;
  }
  if (n == "yield_moment") {
    double* f = absent(fx.yield_moment, "elastic bending");
    if (f && create) fx.yield_stress.reset();
    return f;
  }
  if (n == "prestretch") return &fx.prestretch;
  if (n == "drainage_compliance") {
    if (c.fluid.kind == model::FluidKind::Liquid) return &fx.drainage_compliance;
    *why = "it is a parameter of [fluid] kind = \"liquid\" (a gas leaks through polytropic_exponent)";
    return nullptr;
  }
  if (n == "cantilever_stiffness") return absent(me.cantilever_stiffness, "the deflection removed");
  if (n == "contact_offset") return &me.contact_offset;
  if (n == "force_offset") return &me.force_offset;
  if (n == "force_tilt") return &me.force_tilt;
  if (n == "sensitivity_scale") return &me.sensitivity_scale;
  return nullptr;
}

/// The field a non-wall key names, or nullptr with `why` set when the case's form lacks it.
double* shell_field(Case& c, const std::string& n, std::string* why, bool create) {
  if (double* f = effect_field(c, n, why, create)) return f;
  if (!why->empty()) return nullptr;
  auto& s = c.shell;
  auto opt = [&](std::optional<double>& v, const char* form) -> double* {
    if (v) return &*v;
    *why = std::string("the case gives the shell in the ") + form + " form";
    return nullptr;
  };
  if (n == "radius") return &s.radius;
  if (n == "youngs_modulus") return opt(s.youngs_modulus, "lipid (area_dilatation_modulus, bending_modulus)");
  if (n == "thickness") return opt(s.thickness, "lipid (area_dilatation_modulus, bending_modulus)");
  if (n == "area_dilatation_modulus") return opt(s.area_dilatation_modulus, "polymer (youngs_modulus, thickness)");
  if (n == "bending_modulus") return opt(s.bending_modulus, "polymer (youngs_modulus, thickness)");
  if (n == "poisson_ratio") return &s.poisson_ratio;
  if (n == "surface_tension") return &s.surface_tension;
  if (n == "mooney_rivlin_b") {
    if (s.law == model::LawKind::MooneyRivlin) return &s.mooney_rivlin_b;
    *why = "it is a parameter of law = \"mooney-rivlin\"";
    return nullptr;
  }
  if (n == "skalak_c") {
    if (s.law == model::LawKind::Skalak) return &s.skalak_c;
    *why = "it is a parameter of law = \"skalak\"";
    return nullptr;
  }
  if (n == "ambient_pressure") return &c.fluid.ambient_pressure;
  if (n == "polytropic_exponent") {
    if (c.fluid.kind == model::FluidKind::Gas) return &c.fluid.polytropic_exponent;
    *why = "it is a parameter of [fluid] kind = \"gas\"";
    return nullptr;
  }
  *why = "not a shell or fluid key";
  return nullptr;
}

std::vector<double*> fields(Case& c, const Target& t, std::string* why, bool create = false) {
  std::vector<double*> out;
  if (t.wall == Wall::None) {
    if (double* f = shell_field(c, t.leaf, why, create)) out.push_back(f);
    return out;
  }
  auto add = [&](WallSpec& w, const char* section) {
    std::string reason;
    if (!wall_key_applies(w, t.leaf, &reason)) {
      *why = "[" + std::string(section) + "] " + t.leaf + ": " + reason;
      return false;
    }
    out.push_back(wall_field(w, t.leaf));
    return true;
  };
  if (t.wall == Wall::Cantilever || t.wall == Wall::Both)
    if (!add(c.cantilever, "cantilever")) return {};
  if (t.wall == Wall::Substrate || t.wall == Wall::Both)
    if (!add(c.substrate, "substrate")) return {};
  return out;
}

std::string display(const Target& t) {
  if (t.wall == Wall::Cantilever) return "cantilever." + t.leaf;
  if (t.wall == Wall::Substrate) return "substrate." + t.leaf;
  return t.leaf;
}

} // namespace

const char* broken_rule(Sign sign, double value) {
  switch (sign) {
  case Sign::Positive: return value > 0 ? nullptr : "must be > 0";
  case Sign::NonNegative: return value >= 0 ? nullptr : "must be >= 0";
  case Sign::Negative: return value < 0 ? nullptr : "must be < 0 (repulsive, eqn 2)";
  case Sign::PoissonRange: return value > -1 && value <= 0.5 ? nullptr : "must be in (-1, 0.5]";
  case Sign::Any: return nullptr;
  case Sign::AtLeastOne: return value >= 1 ? nullptr : "must be >= 1";
  }
  return nullptr;
}

const std::vector<CaseKey>& case_keys() {
  static const std::vector<CaseKey> keys{
      {"radius", D::Length, Sign::Positive, "shell radius R0"},
      {"youngs_modulus", D::Pressure, Sign::Positive, "Young's modulus E (polymer form)"},
      {"thickness", D::Length, Sign::Positive, "shell thickness h (polymer form)"},
      {"area_dilatation_modulus", D::Tension, Sign::Positive, "area dilatation modulus chi (lipid form)"},
      {"bending_modulus", D::Energy, Sign::Positive, "bending modulus kb (lipid form)"},
      {"poisson_ratio", D::Dimensionless, Sign::PoissonRange, "Poisson ratio nu, in (-1, 0.5]"},
      {"surface_tension", D::Tension, Sign::NonNegative, "surface tension gamma_BW"},
      {"mooney_rivlin_b", D::Dimensionless, Sign::NonNegative, "Mooney-Rivlin b"},
      {"skalak_c", D::Dimensionless, Sign::Positive, "Skalak C"},
      {"ambient_pressure", D::Pressure, Sign::Positive, "ambient pressure P_A"},
      {"polytropic_exponent", D::Dimensionless, Sign::NonNegative, "polytropic exponent of eqn (8a)"},
      {"w0", D::Tension, Sign::NonNegative, "depth w0 of eqn (1) (both walls; cantilever.w0, substrate.w0 one)"},
      {"delta_a", D::Length, Sign::Positive, "range deltaA of eqn (1) (both walls, or cantilever./substrate.)"},
      {"hamaker", D::Energy, Sign::Negative, "Hamaker constant A of eqn (2), < 0 (both walls, or one)"},
      {"tip_radius", D::Length, Sign::Positive, "tip radius Rc (cantilever.tip_radius)"},
      // [effects] (model/effects.hpp): absent = off
      {"yield_stress", D::Pressure, Sign::Positive, "yield stress sigma_y of plastic bending (polymer form)"},
      {"yield_moment", D::Force, Sign::Positive, "fully plastic bending moment m_p per unit length"},
      {"prestretch", D::Dimensionless, Sign::AtLeastOne, "radius / stress-free radius (pre-stress)"},
      {"drainage_compliance", D::Compliance, Sign::NonNegative, "drainage compliance c, V = V0 - c (P_G - P0) (liquid)"},
      {"cantilever_stiffness", D::Tension, Sign::Positive, "cantilever spring constant k_c left in the displacement"},
      {"contact_offset", D::Length, Sign::Any, "contact-point offset d0 of the displacement"},
      {"force_offset", D::Force, Sign::Any, "force baseline offset a"},
      {"force_tilt", D::Tension, Sign::Any, "force baseline slope b (per measured displacement)"},
      {"sensitivity_scale", D::Dimensionless, Sign::Positive, "deflection-sensitivity scale s of the force"},
  };
  return keys;
}

std::string key_list() {
  std::string s;
  for (const CaseKey& k : case_keys()) {
    if (!s.empty()) s += ", ";
    s += k.name;
    if (k.name == "w0" || k.name == "delta_a" || k.name == "hamaker") s += " (or cantilever./substrate." + k.name + ")";
  }
  return s;
}

std::vector<std::string> parse_key_list(const std::string& list, const Case& c, const std::string& option) {
  std::vector<std::string> keys;
  std::size_t a = 0;
  while (a <= list.size() && !list.empty()) {
    const std::size_t b = std::min(list.find(',', a), list.size());
    const std::string k = list.substr(a, b - a);
    if (k.empty()) throw std::invalid_argument(option + " " + list + ": an empty key; allowed: KEY[,KEY...] of " + key_list());
    try {
      (void)get_key(c, k);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(option + ": " + std::string(e.what()));
    }
    for (const auto& seen : keys)
      if (seen == k) throw std::invalid_argument(option + " " + list + ": " + k + " is given twice");
    keys.push_back(k);
    a = b + 1;
  }
  return keys;
}

const CaseKey& find_key(std::string_view name) { return *resolve(name).key; }

bool key_applies(const Case& c, std::string_view name) {
  const Target t = resolve(name);
  Case copy = c;
  std::string why;
  return !fields(copy, t, &why).empty();
}

double get_key(const Case& c, std::string_view name) {
  const Target t = resolve(name);
  Case copy = c;
  std::string why;
  const auto f = fields(copy, t, &why);
  if (f.empty()) throw std::invalid_argument("key " + display(t) + " does not apply to case " + c.name + ": " + why);
  return *f.front();
}

void set_key(Case& c, std::string_view name, double value) {
  const Target t = resolve(name);
  std::string why;
  Case trial = c; // an absent effect key is created only once the value passes its rule
  const auto f = fields(trial, t, &why, true);
  if (f.empty()) throw std::invalid_argument("key " + display(t) + " does not apply to case " + c.name + ": " + why);
  const auto bad = [&](const char* rule) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", value);
    throw std::invalid_argument("key " + display(t) + " = " + buf + ": " + rule);
  };
  if (!std::isfinite(value)) bad("must be finite");
  if (const char* rule = broken_rule(t.key->sign, value)) bad(rule);
  for (double* p : f) *p = value;
  c = std::move(trial);
}

} // namespace afm::sim

// Case-file reader: TOML sections -> model::Case, with every value checked (case_file.hpp).
#include "io/case_file.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <climits>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "io/units.hpp"

static_assert(TOML_EXCEPTIONS, "the case-file reader relies on toml::parse throwing");

namespace afm::io {
namespace {

using model::Case;
using model::FluidSpec;
using model::RunSpec;
using model::ShellSpec;
using model::WallSpec;
using Keys = std::vector<std::string_view>;

// ---------------------------------------------------------------------------------------
// Spelling things for messages

/// Levenshtein distance between `a` and `b`, ignoring case.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      const std::size_t substitute = diagonal + (same ? 0 : 1);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitute});
    }
  }
  return row[b.size()];
}

/// ` (did you mean "radius"?)` when one of `known` is a plausible typo of `word`, else "".
std::string did_you_mean(std::string_view word, const Keys& known, std::string_view open = "\"",
                         std::string_view close = "\"") {
  std::string_view best;
  std::size_t best_distance = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (std::string_view k : known) {
    const std::size_t d = edit_distance(word, k);
    if (d < best_distance) best = k, best_distance = d;
  }
  if (best.empty()) return "";
  return " (did you mean " + std::string(open) + std::string(best) + std::string(close) + "?)";
}

/// `"a", "b" or "c"`; `last` joins the last two, `open` and `close` bracket each word.
std::string listing(const Keys& words, std::string_view last = " or ", std::string_view open = "\"",
                    std::string_view close = "\"") {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i > 0) out += (i + 1 == words.size()) ? std::string(last) : std::string(", ");
    out += std::string(open) + std::string(words[i]) + std::string(close);
  }
  return out;
}

std::string shortest(double x) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, result.ptr);
}

/// A TOML value as a reader would write it: strings in double quotes (control bytes as
/// \xNN, so that no message echoes binary), floats shortest.
std::string spelled(const toml::node& node) {
  if (auto s = node.as_string()) return "\"" + printable(s->get()) + "\"";
  if (auto i = node.as_integer()) return std::to_string(i->get());
  if (auto f = node.as_floating_point()) return shortest(f->get());
  if (auto b = node.as_boolean()) return b->get() ? "true" : "false";
  if (auto a = node.as_array()) {
    std::string out = "[";
    for (std::size_t i = 0; i < a->size(); ++i) out += (i ? ", " : "") + spelled((*a)[i]);
    return out + "]";
  }
  return "a table";
}

/// "an integer", "a string", ...: what a TOML value is, for messages.
std::string type_name(const toml::node& node) {
  switch (node.type()) {
  case toml::node_type::string: return "a string";
  case toml::node_type::integer: return "an integer";
  case toml::node_type::floating_point: return "a floating-point number";
  case toml::node_type::boolean: return "a boolean";
  case toml::node_type::array: return "an array";
  case toml::node_type::table: return "a table";
  default: return "a date or time";
  }
}

// ---------------------------------------------------------------------------------------
// One [section]

/// One [section] of a case file, read through typed getters. Every message names the file,
/// the section, the key and the value. Keys outside `known` are rejected on construction.
/// An absent section reads as empty: getters give nullopt, required values are missing.
class Section {
public:
  Section(const toml::table* table, std::string_view name, const std::string& source, Keys known)
      : table_(table), name_(name), source_(source), known_(std::move(known)) {
    reject_unknown_keys();
  }

  bool present() const { return table_ != nullptr; }
  bool has(std::string_view key) const { return node(key) != nullptr; }

  /// "case file x.toml: [shell]"
  std::string heading() const { return "case file " + source_ + ": [" + name_ + "]"; }
  /// "case file x.toml: [shell] radius"
  std::string where(std::string_view key) const { return heading() + " " + std::string(key); }
  /// The value at `key` as the file spells it; `key` must be present.
  std::string value(std::string_view key) const { return spelled(*node(key)); }

  /// `radius = "2 um", thickness = "3 um"` for those of `keys` that are present.
  std::string assignments(const Keys& keys) const {
    std::string out;
    for (std::string_view k : keys)
      if (has(k)) out += (out.empty() ? "" : ", ") + std::string(k) + " = " + value(k);
    return out;
  }

  /// Fails when the section is not in the file.
  void require_present() const {
    if (!present())
      throw std::invalid_argument("case file " + source_ + ": section [" + name_ + "] is missing");
  }

  /// Fails naming several keys and their values.
  [[noreturn]] void fail_keys(const Keys& keys, std::string_view why) const {
    throw std::invalid_argument(heading() + " " + assignments(keys) + ": " + std::string(why));
  }
  [[noreturn]] void fail(std::string_view key, std::string_view why) const {
    fail_keys({key}, why);
  }
  [[noreturn]] void missing(std::string_view key, std::string_view why) const {
    throw std::invalid_argument(where(key) + " is missing; " + std::string(why));
  }
  /// Fails with `rule` unless `ok`.
  void check(std::string_view key, bool ok, std::string_view rule) const {
    if (!ok) fail(key, rule);
  }
  /// Fails when `key` is given although it does not apply.
  void forbid(std::string_view key, std::string_view why) const {
    if (has(key)) fail(key, "does not apply: " + std::string(why));
  }

  /// A number in SI, or a string with a unit of dimension `d`.
  std::optional<double> quantity(std::string_view key, Dimension d) const {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    return quantity_of(*n, d, where(key));
  }
  double required_quantity(std::string_view key, Dimension d, std::string_view meaning) const {
    if (auto q = quantity(key, d)) return *q;
    missing(key, "give " + std::string(meaning) + "; " + accepted_units(d));
  }
  /// A list of quantities, each as quantity() reads it.
  std::optional<std::vector<double>> quantities(std::string_view key, Dimension d) const {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    const toml::array* a = n->as_array();
    if (!a) fail(key, "must be an array, e.g. [\"100 nm\", \"200 nm\"], not " + type_name(*n));
    std::vector<double> out;
    for (std::size_t i = 0; i < a->size(); ++i)
      out.push_back(quantity_of((*a)[i], d, where(key) + "[" + std::to_string(i) + "]"));
    return out;
  }
  std::optional<long long> integer(std::string_view key) const {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    if (auto i = n->as_integer()) return i->get();
    fail(key, "must be an integer, not " + type_name(*n));
  }
  std::optional<std::string> text(std::string_view key) const {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    if (auto s = n->as_string()) return s->get();
    fail(key, "must be a string, not " + type_name(*n));
  }
  /// One of the spellings in `options`, mapped to its value; `fallback` when absent.
  template <class E>
  E choice(std::string_view key,
           std::initializer_list<std::pair<std::string_view, std::type_identity_t<E>>> options,
           E fallback) const {
    const std::optional<std::string> word = text(key);
    if (!word) return fallback;
    Keys spellings;
    for (const auto& [spelling, value] : options) {
      if (spelling == *word) return value;
      spellings.push_back(spelling);
    }
    fail(key, "must be " + listing(spellings) + did_you_mean(*word, spellings));
  }

private:
  const toml::node* node(std::string_view key) const { return table_ ? table_->get(key) : nullptr; }

  double quantity_of(const toml::node& n, Dimension d, const std::string& key) const {
    if (auto s = n.as_string()) return parse_quantity(s->get(), d, key);
    if (auto i = n.as_integer()) return static_cast<double>(i->get());
    if (auto f = n.as_floating_point()) {
      if (!std::isfinite(f->get())) // TOML's bare inf, -inf and nan
        throw std::invalid_argument(key + " = " + spelled(n) + ": must be a finite number; " +
                                    accepted_units(d));
      return f->get();
    }
    throw std::invalid_argument(key + " = " + spelled(n) + ": must be a number or a quoted " +
                                "quantity, not " + type_name(n) + "; " + accepted_units(d));
  }

  void reject_unknown_keys() const {
    if (!table_) return;
    for (const auto& [key, value] : *table_) {
      if (std::find(known_.begin(), known_.end(), key.str()) != known_.end()) continue;
      throw std::invalid_argument(where(key.str()) + " = " + spelled(value) + ": unknown key" +
                                  did_you_mean(key.str(), known_) + "; [" + name_ + "] takes " +
                                  listing(known_, " and ", "", ""));
    }
  }

  const toml::table* table_;
  std::string name_;
  const std::string& source_;
  Keys known_;
};

// ---------------------------------------------------------------------------------------
// The document: which sections exist

const Keys kSections{"case", "shell", "fluid", "cantilever", "substrate", "run", "effects"};

/// Rejects top-level entries that are not one of kSections, or not tables.
void check_sections(const toml::table& doc, const std::string& source) {
  for (const auto& [key, value] : doc) {
    const std::string_view name = key.str();
    const std::string file = "case file " + source + ": ";
    if (std::find(kSections.begin(), kSections.end(), name) == kSections.end())
      throw std::invalid_argument(file + "unknown section [" + std::string(name) + "]" +
                                  did_you_mean(name, kSections, "[", "]") + "; sections are " +
                                  listing(kSections, " and ", "[", "]"));
    if (!value.is_table())
      throw std::invalid_argument(file + std::string(name) + " = " + spelled(value) +
                                  ": must be a section [" + std::string(name) + "], not " +
                                  type_name(value));
  }
}

Section section(const toml::table& doc, std::string_view name, const std::string& source,
                Keys known) {
  return Section(doc[name].as_table(), name, source, std::move(known));
}

// ---------------------------------------------------------------------------------------
// [case]

/// A name that can be one folder under out/: letters, digits and . _ + -, not starting with a dot.
bool is_folder_name(const std::string& name) {
  if (name.empty() || name.size() > 200 || name.front() == '.') return false;
  return std::all_of(name.begin(), name.end(), [](unsigned char ch) {
    return std::isalnum(ch) || ch == '.' || ch == '_' || ch == '+' || ch == '-';
  });
}

std::string read_name(const Section& s, const std::string& source) {
  const std::optional<std::string> name = s.text("name");
  if (!name) return std::filesystem::path(source).stem().string();
  s.check("name", is_folder_name(*name),
          "must be a folder name (the default output is out/<name>): 1 to 200 letters, digits, "
          "'.', '_', '+' or '-', not starting with '.'");
  return *name;
}

// ---------------------------------------------------------------------------------------
// [shell]

const Keys kShellKeys{
    "radius",          "law",           "youngs_modulus",  "thickness", "area_dilatation_modulus",
    "bending_modulus", "poisson_ratio", "mooney_rivlin_b", "skalak_c",  "surface_tension"};

/// The membrane law and the parameters that only some laws take.
void read_law(const Section& s, ShellSpec& shell) {
  using model::LawKind;
  shell.law = s.choice("law",
                       {{"neo-hookean", LawKind::NeoHookean},
                        {"mooney-rivlin", LawKind::MooneyRivlin},
                        {"skalak", LawKind::Skalak},
                        {"hookean", LawKind::Hookean}},
                       shell.law);
  if (shell.law != LawKind::MooneyRivlin)
    s.forbid("mooney_rivlin_b", "it is a parameter of law = \"mooney-rivlin\"");
  if (shell.law != LawKind::Skalak) s.forbid("skalak_c", "it is a parameter of law = \"skalak\"");
  shell.mooney_rivlin_b =
      s.quantity("mooney_rivlin_b", Dimension::Dimensionless).value_or(shell.mooney_rivlin_b);
  s.check("mooney_rivlin_b", shell.mooney_rivlin_b >= 0, "must be >= 0");
  shell.skalak_c = s.quantity("skalak_c", Dimension::Dimensionless).value_or(shell.skalak_c);
  s.check("skalak_c", shell.skalak_c > 0, "must be > 0");
}

/// Reads one modulus pair, both keys required once either is given, both > 0.
std::pair<double, double> read_pair(const Section& s, std::string_view a, Dimension da,
                                    std::string_view b, Dimension db, std::string_view form) {
  const std::string why =
      "give both " + std::string(a) + " and " + std::string(b) + " (" + std::string(form) + ")";
  const std::optional<double> va = s.quantity(a, da), vb = s.quantity(b, db);
  if (!va) s.missing(a, s.assignments({b}) + " needs it; " + why);
  if (!vb) s.missing(b, s.assignments({a}) + " needs it; " + why);
  s.check(a, *va > 0, "must be > 0");
  s.check(b, *vb > 0, "must be > 0");
  if (a == "youngs_modulus")
    s.check(a, *va <= 1e13, "must be <= 1e13 Pa (ten times the stiffest known material)");
  return {*va, *vb};
}

/// Exactly one of the two elastic descriptions: E + h (polymer) or chi + kb (lipid).
void read_moduli(const Section& s, ShellSpec& shell) {
  const Keys polymer{"youngs_modulus", "thickness"};
  const Keys lipid{"area_dilatation_modulus", "bending_modulus"};
  const bool has_polymer = s.has(polymer[0]) || s.has(polymer[1]);
  const bool has_lipid = s.has(lipid[0]) || s.has(lipid[1]);
  const std::string choose =
      "give exactly one pair: youngs_modulus + thickness (a polymer shell; kb from eqn 10) or "
      "area_dilatation_modulus + bending_modulus (a lipid shell)";
  if (has_polymer && has_lipid) s.fail_keys({polymer[0], polymer[1], lipid[0], lipid[1]}, choose);
  if (!has_polymer && !has_lipid)
    throw std::invalid_argument(s.heading() + " has no elastic moduli; " + choose);
  if (has_polymer) {
    std::tie(shell.youngs_modulus, shell.thickness) = read_pair(
        s, polymer[0], Dimension::Pressure, polymer[1], Dimension::Length, "a polymer shell");
    if (*shell.thickness >= shell.radius)
      s.fail_keys({"thickness", "radius"}, "the thickness must be smaller than the radius");
  } else {
    std::tie(shell.area_dilatation_modulus, shell.bending_modulus) =
        read_pair(s, lipid[0], Dimension::Tension, lipid[1], Dimension::Energy, "a lipid shell");
  }
}

/// chi, kb and kb^ = kb / (chi R0^2) must be finite and > 0 in double precision: a
/// thickness of 1e-300 m underflows eqn (10) to kb = 0.
void check_scales(const Section& s, const ShellSpec& shell) {
  const bool polymer = shell.youngs_modulus.has_value();
  const double nu = shell.poisson_ratio;
  const double chi = polymer ? *shell.youngs_modulus * *shell.thickness : *shell.area_dilatation_modulus;
  const double kb = polymer ? *shell.youngs_modulus * std::pow(*shell.thickness, 3) / (12.0 * (1.0 - nu * nu))
                            : *shell.bending_modulus;
  const double kb_hat = kb / (chi * shell.radius * shell.radius);
  const Keys keys = polymer ? Keys{"youngs_modulus", "thickness", "radius"}
                            : Keys{"area_dilatation_modulus", "bending_modulus", "radius"};
  const auto ok = [](double x) { return std::isfinite(x) && x >= 1e-250 && x <= 1e250; };
  if (polymer && !ok(kb))
    s.fail_keys(keys, "the bending modulus E h^3 / (12 (1 - nu^2)) = " + shortest(kb) +
                          " N m (eqn 10) is outside 1e-250..1e250: not representable in double precision");
  if (!ok(chi)) s.fail_keys(keys, "the stretching modulus chi = " + shortest(chi) + " N/m is outside 1e-250..1e250");
  if (!ok(kb_hat))
    s.fail_keys(keys, "kb^ = kb / (chi R0^2) = " + shortest(kb_hat) +
                          " is outside 1e-250..1e250: the shell cannot be made dimensionless (eqn 9)");
}

ShellSpec read_shell(const Section& s) {
  ShellSpec shell;
  shell.radius = s.required_quantity("radius", Dimension::Length, "the shell radius R0");
  s.check("radius", shell.radius > 0, "must be > 0");
  read_law(s, shell);
  read_moduli(s, shell);
  shell.poisson_ratio =
      s.quantity("poisson_ratio", Dimension::Dimensionless).value_or(shell.poisson_ratio);
  s.check("poisson_ratio", shell.poisson_ratio > -1 && shell.poisson_ratio <= 0.5,
          "must be in (-1, 0.5]");
  shell.surface_tension =
      s.quantity("surface_tension", Dimension::Tension).value_or(shell.surface_tension);
  s.check("surface_tension", shell.surface_tension >= 0, "must be >= 0");
  check_scales(s, shell);
  return shell;
}

// ---------------------------------------------------------------------------------------
// [fluid]

const Keys kFluidKeys{"kind", "polytropic_exponent", "ambient_pressure"};

FluidSpec read_fluid(const Section& s) {
  using model::FluidKind;
  FluidSpec fluid;
  fluid.kind =
      s.choice("kind", {{"gas", FluidKind::Gas}, {"liquid", FluidKind::Liquid}}, fluid.kind);
  if (fluid.kind == FluidKind::Liquid)
    s.forbid("polytropic_exponent",
             "a liquid keeps its volume (eqn 8b); it applies to kind = \"gas\"");
  fluid.polytropic_exponent = s.quantity("polytropic_exponent", Dimension::Dimensionless)
                                  .value_or(fluid.polytropic_exponent);
  s.check("polytropic_exponent", fluid.polytropic_exponent >= 0, "must be >= 0 (0 = isobaric)");
  fluid.ambient_pressure =
      s.quantity("ambient_pressure", Dimension::Pressure).value_or(fluid.ambient_pressure);
  s.check("ambient_pressure", fluid.ambient_pressure >= 0, "must be >= 0");
  return fluid;
}

// ---------------------------------------------------------------------------------------
// [cantilever], [substrate]

const Keys kWallKeys{"shape",     "tip_radius", "tip_semi_axis_radial", "tip_semi_axis_vertical",
                     "potential", "w0",         "delta_a",              "hamaker"};

/// A tip length at `key`: required, > 0; `meaning` says what it is.
double read_tip_length(const Section& s, std::string_view key, std::string_view meaning) {
  const double v = s.required_quantity(key, Dimension::Length, meaning);
  s.check(key, v > 0, "must be > 0 (" + std::string(meaning) + ")");
  return v;
}

void read_shape(const Section& s, WallSpec& wall, bool may_be_tip) {
  using model::WallShape;
  wall.shape = s.choice("shape",
                        {{"flat", WallShape::Flat},
                         {"sphere", WallShape::Sphere},
                         {"paraboloid", WallShape::Paraboloid},
                         {"ellipsoid", WallShape::Ellipsoid}},
                        wall.shape);
  if (!may_be_tip)
    s.check("shape", wall.shape == WallShape::Flat,
            "must be \"flat\": the substrate is the plane z = 0");
  if (wall.shape != WallShape::Sphere && wall.shape != WallShape::Paraboloid)
    s.forbid("tip_radius", "it is the radius of shape = \"sphere\" or \"paraboloid\"");
  if (wall.shape != WallShape::Ellipsoid) {
    s.forbid("tip_semi_axis_radial", "it is a semi-axis of shape = \"ellipsoid\"");
    s.forbid("tip_semi_axis_vertical", "it is a semi-axis of shape = \"ellipsoid\"");
  }
  switch (wall.shape) {
    case WallShape::Flat: return;
    case WallShape::Sphere:
      wall.tip_radius = read_tip_length(s, "tip_radius", "the radius Rc of the sphere");
      return;
    case WallShape::Paraboloid:
      wall.tip_radius =
          read_tip_length(s, "tip_radius", "the apex radius of curvature Rc of the paraboloid");
      return;
    case WallShape::Ellipsoid:
      wall.tip_semi_axis_radial =
          read_tip_length(s, "tip_semi_axis_radial", "the horizontal semi-axis a of the ellipsoid");
      wall.tip_semi_axis_vertical =
          read_tip_length(s, "tip_semi_axis_vertical", "the vertical semi-axis c of the ellipsoid");
      return;
  }
}

/// `"-1e-10 J"` for the value `"1e-10 J"`: the spelling a positive Hamaker constant needs.
std::string negated(std::string spelling) {
  const bool quoted = !spelling.empty() && spelling.front() == '"';
  std::size_t at = quoted ? 1 : 0;
  if (at < spelling.size() && spelling[at] == '+') spelling.erase(at, 1);
  return spelling.insert(at, "-");
}

void read_hamaker(const Section& s, WallSpec& wall) {
  wall.hamaker =
      s.required_quantity("hamaker", Dimension::Energy, "the Hamaker constant A of eqn (2)");
  if (wall.hamaker < 0) return;
  std::string why = "must be < 0: eqn (2), w_int = -A / (12 pi delta^2), is repulsive only for "
                    "A < 0 (captions quote the magnitude |A|)";
  if (wall.hamaker > 0)
    why += "; for a repulsive wall write hamaker = " + negated(s.value("hamaker"));
  s.fail("hamaker", why);
}

void read_potential(const Section& s, WallSpec& wall) {
  using model::PotentialKind;
  wall.potential = s.choice("potential",
                            {{"attractive-repulsive", PotentialKind::AttractiveRepulsive},
                             {"hamaker", PotentialKind::Hamaker},
                             {"none", PotentialKind::None}},
                            wall.potential);
  if (wall.potential != PotentialKind::AttractiveRepulsive) {
    s.forbid("w0", "it is a parameter of potential = \"attractive-repulsive\"");
    s.forbid("delta_a", "it is a parameter of potential = \"attractive-repulsive\"");
  }
  if (wall.potential != PotentialKind::Hamaker)
    s.forbid("hamaker", "it is the parameter of potential = \"hamaker\"");
  s.check("potential", wall.potential != PotentialKind::None,
          "\"none\" exerts no force, so the wall would pass through the shell; give "
          "\"attractive-repulsive\" (w0, delta_a) or \"hamaker\" (hamaker)");
  if (wall.potential == PotentialKind::Hamaker) read_hamaker(s, wall);
  if (wall.potential != PotentialKind::AttractiveRepulsive) return;
  wall.w0 = s.required_quantity("w0", Dimension::Tension, "the depth w0 of eqn (1)");
  s.check("w0", wall.w0 > 0, "must be > 0");
  wall.delta_a = s.required_quantity("delta_a", Dimension::Length, "the length deltaA of eqn (1)");
  s.check("delta_a", wall.delta_a > 0, "must be > 0");
}

WallSpec read_wall(const Section& s, bool may_be_tip) {
  WallSpec wall;
  read_shape(s, wall, may_be_tip);
  read_potential(s, wall);
  return wall;
}

/// The substrate as written, or else the cantilever's potential on a flat wall.
WallSpec read_substrate(const Section& s, const WallSpec& cantilever) {
  if (s.present()) return read_wall(s, false);
  WallSpec substrate = cantilever;
  substrate.shape = model::WallShape::Flat;
  substrate.tip_radius = 0.0;
  substrate.tip_semi_axis_radial = 0.0;
  substrate.tip_semi_axis_vertical = 0.0;
  return substrate;
}

// ---------------------------------------------------------------------------------------
// [run]

const Keys kRunKeys{"max_deformation", "max_force", "points",    "solver",     "integrator", "tolerance",
                    "segments",        "snapshots", "continuation", "max_solves", "time_limit",
                    "solve_time_limit"};

/// A count as the file wrote it; out-of-int values are left to check_run() as the nearest bound.
int read_int(const Section& s, std::string_view key, int fallback) {
  const long long n = s.integer(key).value_or(fallback);
  return static_cast<int>(std::clamp<long long>(n, INT_MIN, INT_MAX));
}

void read_numerics(const Section& s, RunSpec& run) {
  using model::SolverKind;
  run.points = read_int(s, "points", run.points);
  run.solver = s.choice("solver", {{"shooting", SolverKind::Shooting}, {"fem", SolverKind::Fem}},
                        run.solver);
  run.integrator = s.choice<std::string_view>(
      "integrator", {{"cvodes", "cvodes"}, {"odeint", "odeint"}}, run.integrator);
  run.continuation = s.choice("continuation",
                              {{"natural", model::ContinuationKind::Natural},
                               {"arclength", model::ContinuationKind::Arclength}},
                              run.continuation);
  run.tolerance = s.quantity("tolerance", Dimension::Dimensionless).value_or(run.tolerance);
  run.segments = read_int(s, "segments", run.segments);
  run.max_solves = read_int(s, "max_solves", run.max_solves);
  run.time_limit = s.quantity("time_limit", Dimension::Time).value_or(run.time_limit);
  run.solve_time_limit = s.quantity("solve_time_limit", Dimension::Time).value_or(run.solve_time_limit);
  check_run(run, [&](std::string_view key) {
    return s.where(key) + " = " + (s.has(key) ? s.value(key) : std::string("(default)"));
  });
}

RunSpec read_run(const Section& s) {
  RunSpec run;
  run.max_deformation = s.required_quantity("max_deformation", Dimension::Length,
                                            "the largest cantilever translation Delta_C");
  s.check("max_deformation", run.max_deformation > 0, "must be > 0");
  run.max_force = s.quantity("max_force", Dimension::Force);
  if (run.max_force) s.check("max_force", *run.max_force > 0, "must be > 0");
  read_numerics(s, run);
  run.snapshots = s.quantities("snapshots", Dimension::Length)
                      .value_or(std::vector<double>{0.25 * run.max_deformation, 0.5 * run.max_deformation,
                                                    0.75 * run.max_deformation, run.max_deformation});
  for (double d : run.snapshots)
    s.check("snapshots", d >= 0 && d <= run.max_deformation,
            "every snapshot must be in [0, max_deformation]");
  return run;
}

// ---------------------------------------------------------------------------------------
// [effects] (docs/effects.md; every key absent = off = the base model exactly)

const Keys kEffectsKeys{"yield_stress",         "yield_moment",   "prestretch",   "drainage_compliance",
                        "cantilever_stiffness", "contact_offset", "force_offset", "force_tilt",
                        "sensitivity_scale",    "contact"};

/// The physical effects: terms of the shared model (bending.hpp, membrane_laws.hpp, fluid.hpp).
void read_physical(const Section& s, const Case& c, model::EffectsSpec& e) {
  if (s.has("yield_stress") && s.has("yield_moment"))
    s.fail_keys({"yield_stress", "yield_moment"},
                "give one: yield_stress (a polymer shell, m_p = sigma_y h^2 / 4) or yield_moment (m_p itself)");
  if (!c.shell.thickness)
    s.forbid("yield_stress", "it needs the shell's thickness (the polymer form, youngs_modulus + thickness); "
                             "for a lipid shell give yield_moment, the fully plastic moment m_p in N");
  e.yield_stress = s.quantity("yield_stress", Dimension::Pressure);
  if (e.yield_stress) s.check("yield_stress", *e.yield_stress > 0, "must be > 0 (the yield stress sigma_y)");
  e.yield_moment = s.quantity("yield_moment", Dimension::Force);
  if (e.yield_moment)
    s.check("yield_moment", *e.yield_moment > 0, "must be > 0 (the fully plastic moment per unit length, N m/m)");
  e.prestretch = s.quantity("prestretch", Dimension::Dimensionless).value_or(1.0);
  s.check("prestretch", e.prestretch >= 1.0 && e.prestretch <= 2.0,
          "must be in [1, 2] (radius / stress-free radius; 1 = stress-free)");
  if (c.fluid.kind != model::FluidKind::Liquid)
    s.forbid("drainage_compliance", "it applies to [fluid] kind = \"liquid\" (for a gas, lower "
                                    "[fluid] polytropic_exponent: the gas-leakage effect)");
  e.drainage_compliance = s.quantity("drainage_compliance", Dimension::Compliance).value_or(0.0);
  s.check("drainage_compliance", e.drainage_compliance >= 0,
          "must be >= 0 (the volume lost per pressure rise, V = V0 - c (P_G - P0); 0 = impermeable)");
}

/// The measurement effects (model/measurement_effects.hpp): transforms of the solved curve.
model::MeasurementEffects read_measurement(const Section& s, const ShellSpec& shell) {
  model::MeasurementEffects e;
  e.cantilever_stiffness = s.quantity("cantilever_stiffness", Dimension::Tension);
  if (e.cantilever_stiffness)
    s.check("cantilever_stiffness", *e.cantilever_stiffness > 0,
            "must be > 0 (the cantilever's spring constant k_c; leave the key out for a deflection "
            "already removed from the displacement)");
  e.contact_offset = s.quantity("contact_offset", Dimension::Length).value_or(0.0);
  s.check("contact_offset", std::abs(e.contact_offset) < 2.0 * shell.radius,
          "must be smaller in magnitude than the shell's diameter 2 radius = " + shortest(2.0 * shell.radius) +
              " m (a shift of the contact point, either sign)");
  e.force_offset = s.quantity("force_offset", Dimension::Force).value_or(0.0);
  e.force_tilt = s.quantity("force_tilt", Dimension::Tension).value_or(0.0);
  e.sensitivity_scale = s.quantity("sensitivity_scale", Dimension::Dimensionless).value_or(1.0);
  s.check("sensitivity_scale", e.sensitivity_scale > 0,
          "must be > 0 (the ratio of the force reported to the true force; 1 = off)");
  return e;
}

/// `contact`: the frictionless contact of the base model is the only one the static solvers
/// carry; no-slip needs the history of where each point touched (docs/effects.md).
void read_contact(const Section& s) {
  const std::string_view contact =
      s.choice<std::string_view>("contact", {{"frictionless", "frictionless"}, {"no-slip", "no-slip"}}, "frictionless");
  s.check("contact", contact == "frictionless",
          "is not in the effect library: in the no-slip limit a material point keeps the radius at which it "
          "touched, which depends on the loading history, and the static solvers carry no history "
          "(docs/effects.md); the model's contact is \"frictionless\"");
}

model::EffectsSpec read_effects(const Section& s, const Case& c) {
  model::EffectsSpec e;
  read_contact(s);
  read_physical(s, c, e);
  e.measurement = read_measurement(s, c.shell);
  return e;
}

// ---------------------------------------------------------------------------------------

/// Delta_C cannot reach the gap the walls leave at zero force, the diameter 2 R0, less the
/// shell's own thickness when it has one (the wall would touch the substrate through it).
void check_reach(const Section& run, const Case& c) {
  const double h = c.shell.thickness.value_or(0.0);
  const double gap = 2.0 * c.shell.radius - h;
  run.check("max_deformation", c.run.max_deformation < gap,
            "must be < " + std::string(h > 0 ? "2 radius - thickness = " : "2 radius = ") + shortest(gap) +
                " m: the cantilever would reach the substrate (allowed: (0, " + shortest(gap) + ") m)");
}

toml::table parse_toml(std::string_view text, const std::string& source) {
  try {
    return toml::parse(text, std::string_view(source));
  } catch (const toml::parse_error& e) {
    const toml::source_position at = e.source().begin;
    throw std::invalid_argument("case file " + source + ": line " + std::to_string(at.line) +
                                ", column " + std::to_string(at.column) +
                                ": not valid TOML: " + printable(e.description()));
  }
}

} // namespace

std::string printable(std::string_view text) {
  std::string out;
  for (unsigned char ch : text) {
    if (ch >= 0x20 && ch != 0x7f) {
      out += static_cast<char>(ch);
      continue;
    }
    char hex[8];
    std::snprintf(hex, sizeof hex, "\\x%02x", ch);
    out += hex;
  }
  return out;
}

void check_run(const model::RunSpec& run, const RunWhere& where) {
  const auto require = [&](std::string_view key, bool ok, std::string_view rule) {
    if (!ok) throw std::invalid_argument(where(key) + ": " + std::string(rule));
  };
  require("points", run.points >= 2 && run.points <= 100000, "must be in 2..100000");
  require("tolerance", run.tolerance > 0 && run.tolerance <= 1e-2, "must be in (0, 1e-2]");
  require("max_solves", run.max_solves >= 0, "must be 0 (no budget) or a positive number of solves");
  require("time_limit", std::isfinite(run.time_limit) && run.time_limit >= 0 && run.time_limit <= 1e9,
          "must be 0 (no budget) or a positive time up to 1e9 s");
  require("solve_time_limit",
          std::isfinite(run.solve_time_limit) && run.solve_time_limit >= 0 && run.solve_time_limit <= 1e9,
          "must be 0 (no bound) or a positive time up to 1e9 s");
  if (run.solver == model::SolverKind::Fem)
    require("segments", run.segments == 0 || (run.segments >= 4 && run.segments <= 20000),
            "must be 0 (the default 400) or in 4..20000 (FEM elements, solver fem)");
  else
    require("segments", run.segments == 0 || (run.segments >= 2 && run.segments <= 2000),
            "must be 0 (automatic) or in 2..2000 (shooting segments)");
}

model::Case parse_case(std::string_view toml_text, const std::string& source_name) {
  const toml::table doc = parse_toml(toml_text, source_name);
  check_sections(doc, source_name);
  const Section shell = section(doc, "shell", source_name, kShellKeys);
  const Section cantilever = section(doc, "cantilever", source_name, kWallKeys);
  const Section run = section(doc, "run", source_name, kRunKeys);
  for (const Section* s : {&shell, &cantilever, &run}) s->require_present();

  Case c;
  c.source = source_name;
  c.name = read_name(section(doc, "case", source_name, {"name"}), source_name);
  c.shell = read_shell(shell);
  c.fluid = read_fluid(section(doc, "fluid", source_name, kFluidKeys));
  c.cantilever = read_wall(cantilever, true);
  c.substrate = read_substrate(section(doc, "substrate", source_name, kWallKeys), c.cantilever);
  c.run = read_run(run);
  check_reach(run, c);
  c.effects = read_effects(section(doc, "effects", source_name, kEffectsKeys), c);
  return c;
}

model::Case read_case(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("case file " + path + ": cannot be opened for reading");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_case(text.str(), path);
}

} // namespace afm::io

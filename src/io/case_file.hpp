#pragma once
// Case files: one experiment as TOML with SI units, read into a model::Case.
//
//   [case]        name (optional; default: the file stem)
//   [shell]       radius, law, youngs_modulus + thickness | area_dilatation_modulus +
//                 bending_modulus, poisson_ratio, mooney_rivlin_b, skalak_c, surface_tension
//   [fluid]       kind, polytropic_exponent, ambient_pressure                 (optional)
//   [cantilever]  shape (flat | sphere | paraboloid | ellipsoid), tip_radius (sphere,
//                 paraboloid) | tip_semi_axis_radial + tip_semi_axis_vertical (ellipsoid),
//                 potential, w0 + delta_a | hamaker
//   [substrate]   as [cantilever] but flat          (optional; default: the cantilever's
//                                                   potential on a flat wall)
//   [run]         max_deformation, max_force, points, solver, integrator, tolerance,
//                 segments, snapshots
//   [effects]     (optional; docs/effects.md, each key absent = off) yield_stress |
//                 yield_moment, prestretch, drainage_compliance (liquid), cantilever_stiffness,
//                 contact_offset, force_offset, force_tilt, sensitivity_scale; contact
//                 ("frictionless" only)
//
// Quantities are numbers in SI or quoted strings with a unit, "2.1 um" (io/units.hpp).
// Every key is checked: unknown sections and keys, wrong types, values out of range and
// keys that do not apply (tip_radius on a flat wall) are errors, never silently ignored.
#include <functional>
#include <string>
#include <string_view>

#include "model/case.hpp"

namespace afm::io {

/// Reads and checks the case file at `path`. Throws std::invalid_argument when the file
/// cannot be read or is not a valid case (see parse_case()).
model::Case read_case(const std::string& path);

/// Parses and checks the TOML text of a case file; `source_name` (usually its path) names
/// the file in messages, becomes Case::source, and its stem is the default Case::name.
/// Throws std::invalid_argument whose message names the file, the [section] and key, the
/// offending value and what is allowed, e.g.
/// `case file x.toml: [shell] radius = "-2 um": must be > 0`.
model::Case parse_case(std::string_view toml_text, const std::string& source_name);

/// Names a [run] value in a message: `case file x.toml: [run] points = 1` or `--points 1`.
using RunWhere = std::function<std::string(std::string_view key)>;

/// The rules of [run] points, tolerance and segments (the FEM's elements with solver fem), the
/// one check for the case file and the command line's overrides. Throws std::invalid_argument
/// `where(key) + ": " + rule` for the first value that breaks its rule.
void check_run(const model::RunSpec& run, const RunWhere& where);

/// `text` with control bytes written as \xNN, for messages that echo what a file holds.
std::string printable(std::string_view text);

} // namespace afm::io

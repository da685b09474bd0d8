#pragma once
// The afmshell subcommands; each lives in its own file and registers itself on the CLI.
#include <CLI/CLI.hpp>

namespace afm::app {

/// `afmshell curve CASE.toml [--out DIR]`: one force-deformation curve.
void add_curve_command(CLI::App& app);

/// `afmshell crosscheck CASE.toml [--against CURVE.csv]`: shooting vs FEM, or against another code.
void add_crosscheck_command(CLI::App& app);

/// `afmshell import FILE --out DIR [--case CASE]`: a measured force curve into SI files.
void add_import_command(CLI::App& app);

} // namespace afm::app

#pragma once
// The afmshell subcommands; each lives in its own file and registers itself on the CLI with
//   const bool registered = afm::app::register_command(ORDER, add_X_command);
// at namespace scope (ORDER sets its place in --help), so a new command touches no shared file.
#include <CLI/CLI.hpp>

namespace afm::app {

using CommandAdder = void (*)(CLI::App&);

/// Records a command for add_registered_commands(); returns true (for a static initialiser).
bool register_command(int order, CommandAdder add);

/// Adds every registered command to `app`, in ORDER.
void add_registered_commands(CLI::App& app);

} // namespace afm::app

// Subcommands of the `systole` CLI: each registers its options on the app and
// returns the function that runs it. Thin over the library.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "systole/io/input.hpp"

namespace systole::cli {

using Runner = std::function<int()>;

Runner add_info(CLI::App& app);
Runner add_make(CLI::App& app);
Runner add_distance(CLI::App& app);
Runner add_path(CLI::App& app);
Runner add_trace(CLI::App& app);
Runner add_delaunay(CLI::App& app);
Runner add_cycles(CLI::App& app);
Runner add_check_cycle(CLI::App& app);

/// The whole command line: parses argv, runs the subcommand, maps errors to
/// exit codes (README, "Exit codes"). main() and the CLI fuzz target call it.
int run(int argc, char** argv);

/// GMP and FLINT allocators that end in "out of memory", exit 4.
void install_out_of_memory_handlers();

/// A FILE argument: a path, or builtin:KIND[:k=v,...].
io::Input read_any(const std::string& spec);

/// The default surface when a command is run without a FILE.
inline const char* kDefaultSurface = "builtin:polygon:sides=8";

}  // namespace systole::cli

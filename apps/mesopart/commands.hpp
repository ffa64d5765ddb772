// The subcommands of the mesopart CLI, one file each. Each registers its options on the CLI11
// app and returns the callback that runs it.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>

namespace mesopart::cli {

using Command = std::function<int()>;

Command add_run_command(CLI::App& app);
Command add_analyze_command(CLI::App& app);
Command add_shape_command(CLI::App& app);
/// `analyze percolation` and `analyze fibres` under the analyze subcommand: the callback
/// returns -1 when neither was chosen.
Command add_fibre_analyses(CLI::App* analyze);

}  // namespace mesopart::cli

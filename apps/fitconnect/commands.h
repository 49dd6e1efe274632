// The subcommands of the fitconnect tool. Each lives in its own cmd_*.cpp and registers itself on
// the CLI11 app; main.cpp only dispatches and maps exceptions to exit codes.
#pragma once

#include <CLI/CLI.hpp>
#include <exception>
#include <functional>
#include <string>

namespace fitconnect::cli {

/// A registered subcommand's action, run after parsing when its subcommand was given.
using Action = std::function<int()>;

Action add_reconstruct_command(CLI::App& app);
Action add_sample_command(CLI::App& app);
Action add_eval_command(CLI::App& app);
#if FITCONNECT_CLI_RENDER
Action add_render_command(CLI::App& app);  // cmd_render.cpp: only with FITCONNECT_BUILD_RENDER
#endif

/// Exit codes: 0 success, 1 internal failure, 2 bad usage or bad input.
inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;
inline constexpr int kExitBadInput = 2;

/// Prints `failure` on standard error as the tool reports every failure ("fitconnect: error:
/// ..." for bad input, files and limits, "fitconnect: internal error: ..." for anything else)
/// and returns its exit code. `source` (an input file) is put in front of a message that does
/// not already start with it (report.cpp).
int report_exception(std::exception_ptr failure, const std::string& source = {});

}  // namespace fitconnect::cli

// fitconnect command-line tool: parse, validate, call the library, format output.
#include <iostream>
#include <utility>
#include <vector>

#include "commands.h"
#include "fitconnect/fitconnect.h"

int main(int argc, char** argv) {
  using namespace fitconnect;
  CLI::App app{
      "fitconnect: turn unordered, noisy 2D points into curves (FitConnect, CGF 2018).\n"
      "Example: fitconnect reconstruct points.xy -o curves.json",
      "fitconnect"};
  app.set_version_flag("--version", "fitconnect " + version());
  app.require_subcommand(1);
  app.footer(
      "Run 'fitconnect COMMAND --help' for a command's options.\n"
      "Exit codes: 0 success, 2 bad usage or bad input, 1 internal error.");
  std::vector<std::pair<CLI::App*, cli::Action>> commands;
  // Each add_*_command registers one subcommand on `app` and returns its action; pair the action
  // with the subcommand it just added. One line per command:
  auto add = [&](cli::Action action) {
    commands.emplace_back(app.get_subcommands([](CLI::App*) { return true; }).back(),
                          std::move(action));
  };
  add(cli::add_reconstruct_command(app));
  add(cli::add_sample_command(app));
  add(cli::add_eval_command(app));
#if FITCONNECT_CLI_RENDER
  add(cli::add_render_command(app));
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? cli::kExitOk : cli::kExitBadInput;
  }
  try {
    for (auto& [sub, action] : commands)
      if (sub->parsed()) return action();
  } catch (...) {
    return cli::report_exception(std::current_exception());
  }
  return cli::kExitBadInput;
}

// Subcommands of the `tether` CLI register themselves, so that a plugin family can add its
// own (eval, fit, log ...) from its own folder with tether_add_cli_command() in CMake.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace tether::cli {

using CommandSetup = std::function<void(CLI::App& app)>;

/// Called by TETHER_CLI_COMMAND at static-initialisation time.
struct CommandRegistrar {
  explicit CommandRegistrar(CommandSetup setup);
};
std::vector<CommandSetup>& registered_commands();

/// Ends the command with an exit code (2: bad input or invalid graph, 1: run failed).
[[noreturn]] void fail(int exit_code);

/// Loads the plugins of the default search path and logs any load failure once.
void load_plugins();

}  // namespace tether::cli

#define TETHER_CLI_CONCAT2(a, b) a##b
#define TETHER_CLI_CONCAT(a, b) TETHER_CLI_CONCAT2(a, b)
/// `TETHER_CLI_COMMAND([](CLI::App& app) { auto* c = app.add_subcommand(...); ... });`
#define TETHER_CLI_COMMAND(...)                                                      \
  static ::tether::cli::CommandRegistrar TETHER_CLI_CONCAT(tether_cli_command_, __LINE__)( \
      __VA_ARGS__);

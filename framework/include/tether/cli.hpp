// Subcommands of the `tether` CLI. Each registers itself with TETHER_CLI_COMMAND when its code
// is loaded: the in-tree commands are compiled into the executable, and any plugin shared object
// may add its own, because `tether` loads the plugins (the default search path:
// $TETHER_PLUGIN_PATH, then lib/tether) before it reads its command line. The registry lives in
// libtether, so the executable and every plugin see the same one. A plugin built out of tree
// uses tether_add_cli_command() (cmake/TetherPlugin.cmake); see docs/writing-plugins.md.
//
//   #include <tether/cli.hpp>
//   TETHER_CLI_COMMAND([](CLI::App& app) {
//     auto* c = app.add_subcommand("hello", "say hello");
//     c->callback([] { std::cout << "hello\n"; });
//   });
//
// Options and callbacks are CLI11's (header-only): build against the CLI11 that tether was
// built with; a command compiled against another CLI11 version is skipped with a warning.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace CLI {
class App;
}
namespace tether {
class Runtime;
struct RunOptions;
}  // namespace tether

namespace tether::cli {

using CommandSetup = std::function<void(CLI::App& app)>;

/// One registered setup, with where it came from (for messages).
struct Command {
  CommandSetup setup;
  std::string library;        ///< the executable or shared object that registered it
  std::string cli11_version;  ///< CLI11_VERSION it was compiled against
};

/// Called by TETHER_CLI_COMMAND at static-initialisation time (start-up, or dlopen).
struct CommandRegistrar {
  CommandRegistrar(CommandSetup setup, const char* cli11_version);
};

/// Every command registered so far, in registration order: the executable's own first, then
/// the plugins' in load order. `tether` adds them to its CLI::App before parsing.
std::vector<Command>& registered_commands();

/// Something that works beside a graph in `tether run` (the live view of plugins/live):
/// `add_options` adds its options to the run subcommand; `attach` is called once the graph is
/// valid, before it runs, and returns what must live as long as the run (released after it),
/// or null when its options were not given. It throws to refuse the run (the message is
/// printed, exit code 1) or calls fail().
struct RunExtension {
  std::function<void(CLI::App& run)> add_options;
  std::function<std::shared_ptr<void>(Runtime& rt, const RunOptions& options,
                                      const std::string& graph_file)>
      attach;
};

/// Registers a RunExtension at static-initialisation time (before `tether` builds its CLI).
struct RunExtensionRegistrar {
  explicit RunExtensionRegistrar(RunExtension extension);
};
std::vector<RunExtension>& run_extensions();

/// Thrown by fail(); `tether` exits with the code.
struct ExitRequest {
  int code;
};

/// Ends the command with an exit code (2: bad input or invalid graph, 1: run failed).
[[noreturn]] void fail(int exit_code);

/// Loads the plugins of the default search path (`tether` has done so before parsing, so this
/// is cheap) and logs every load failure, once per process.
void load_plugins();

}  // namespace tether::cli

// libtether's registry (core/cli_registry.cpp) needs none of CLI11; everything else does.
#ifndef TETHER_CLI_REGISTRY_ONLY
#include <CLI/CLI.hpp>

#define TETHER_CLI_CONCAT2(a, b) a##b
#define TETHER_CLI_CONCAT(a, b) TETHER_CLI_CONCAT2(a, b)
/// `TETHER_CLI_COMMAND([](CLI::App& app) { auto* c = app.add_subcommand(...); ... });`
#define TETHER_CLI_COMMAND(...)                                                               \
  static ::tether::cli::CommandRegistrar TETHER_CLI_CONCAT(tether_cli_command_, __LINE__)( \
      __VA_ARGS__, CLI11_VERSION);
#endif

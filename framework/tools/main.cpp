// tether: run, check, inspect and benchmark graphs. Subcommands register themselves
// (cli_command.hpp); this file only sets up logging and dispatches.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "cli_command.hpp"
#include "tether/registry.hpp"
#include "tether/version.hpp"

namespace tether::cli {

std::vector<CommandSetup>& registered_commands() {
  static std::vector<CommandSetup> commands;
  return commands;
}

CommandRegistrar::CommandRegistrar(CommandSetup setup) {
  registered_commands().push_back(std::move(setup));
}

struct ExitRequest {
  int code;
};

void fail(int exit_code) { throw ExitRequest{exit_code}; }

void load_plugins() {
  auto& reg = PluginRegistry::global();
  reg.load_default();
  static bool reported = false;
  if (reported) return;
  reported = true;
  for (const auto& e : reg.errors()) spdlog::warn("{}: {}", e.file, e.message);
}

}  // namespace tether::cli

int main(int argc, char** argv) {
  auto logger = spdlog::stderr_color_mt("tether");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");

  CLI::App app{"tether: dataflow runtime for person-following robots"};
  app.set_version_flag("--version", std::string("tether ") + TETHER_VERSION + " (ABI " +
                                        std::to_string(TETHER_ABI_VERSION) + ")");
  int verbose = 0, quiet = 0;
  app.add_flag("-v,--verbose", verbose, "more log output (-vv: trace)");
  app.add_flag("-q,--quiet", quiet, "only errors");
  app.require_subcommand(1);
  app.fallthrough();  // -v/-q also after the subcommand
  app.parse_complete_callback([&] {
    if (quiet) spdlog::set_level(spdlog::level::err);
    else if (verbose >= 2) spdlog::set_level(spdlog::level::trace);
    else if (verbose == 1) spdlog::set_level(spdlog::level::debug);
    else spdlog::set_level(spdlog::level::info);
  });
  for (auto& setup : tether::cli::registered_commands()) setup(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; any usage error is bad input, exit code 2 like the rest
    // (CLI11's own codes, 105 and up, mean nothing to scripts).
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const tether::cli::ExitRequest& r) {
    return r.code;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
}

// The registry of `tether` subcommands (tether/cli.hpp). It is in libtether so that a plugin
// shared object registers into the same list as the executable's own commands.
#include <dlfcn.h>
#include <spdlog/spdlog.h>

#define TETHER_CLI_REGISTRY_ONLY
#include "tether/cli.hpp"
#include "tether/registry.hpp"

namespace tether::cli {

std::vector<Command>& registered_commands() {
  static std::vector<Command> commands;
  return commands;
}

// The object (executable or shared object) that holds the code at `address`.
static std::string object_of(const void* address) {
  Dl_info info;
  if (dladdr(address, &info) && info.dli_fname && *info.dli_fname) return info.dli_fname;
  return "(unknown)";
}

CommandRegistrar::CommandRegistrar(CommandSetup setup, const char* cli11_version) {
  registered_commands().push_back(
      {std::move(setup), object_of(__builtin_return_address(0)), cli11_version});
}

std::vector<RunExtension>& run_extensions() {
  static std::vector<RunExtension> extensions;
  return extensions;
}

RunExtensionRegistrar::RunExtensionRegistrar(RunExtension extension) {
  run_extensions().push_back(std::move(extension));
}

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

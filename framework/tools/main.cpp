// tether: run, check, inspect and benchmark graphs. Subcommands register themselves
// (tether/cli.hpp): the in-tree ones are compiled in, plugins may add more. This file only
// sets up logging, loads the plugins and dispatches.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <csignal>
#include <cstring>

#include "tether/cli.hpp"
#include "tether/registry.hpp"
#include "tether/version.hpp"

namespace {

spdlog::level::level_enum log_level(int verbose, int quiet) {
  if (quiet) return spdlog::level::err;
  if (verbose >= 2) return spdlog::level::trace;
  if (verbose == 1) return spdlog::level::debug;
  return spdlog::level::info;
}

// The -v/-q flags, read before CLI11 parses the command line so that loading the plugins (which
// may add subcommands) logs at the level asked for. CLI11 sets the final level after parsing.
spdlog::level::level_enum early_log_level(int argc, char** argv) {
  int verbose = 0, quiet = 0;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    if (std::strcmp(a, "--") == 0) break;
    if (std::strcmp(a, "--verbose") == 0) {
      ++verbose;
    } else if (std::strcmp(a, "--quiet") == 0) {
      ++quiet;
    } else if (a[0] == '-' && a[1] != '\0' && a[std::strspn(a + 1, "vq") + 1] == '\0') {
      for (const char* c = a + 1; *c; ++c) ++(*c == 'v' ? verbose : quiet);  // -v, -vv, -q
    }
  }
  return log_level(verbose, quiet);
}

// Loading the plugins can take a second (libtorch). A SIGINT or SIGTERM meanwhile must not be
// lost: a shell starts background jobs with SIGINT ignored, so until `run` installs its own
// handler a signal there would be dropped and the graph would then run for ever. Signals in
// that time are held here and end the process once loading is done.
volatile std::sig_atomic_t g_startup_signal = 0;
struct sigaction g_old_int {}, g_old_term {};

void hold_signal(int sig) { g_startup_signal = sig; }

void hold_startup_signals() {
  struct sigaction sa {};
  sa.sa_handler = hold_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &g_old_int);
  sigaction(SIGTERM, &sa, &g_old_term);
}

// Back to what the process was started with; a signal that came while loading ends it.
void release_startup_signals() {
  sigaction(SIGINT, &g_old_int, nullptr);
  sigaction(SIGTERM, &g_old_term, nullptr);
  if (g_startup_signal != 0) {
    spdlog::info("signal {} while starting: not running", static_cast<int>(g_startup_signal));
    std::_Exit(128 + g_startup_signal);
  }
}

}  // namespace

int main(int argc, char** argv) {
  hold_startup_signals();
  auto logger = spdlog::stderr_color_mt("tether");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  spdlog::set_level(early_log_level(argc, argv));

  CLI::App app{"tether: dataflow runtime for person-following robots"};
  app.set_version_flag("--version", std::string("tether ") + TETHER_VERSION + " (ABI " +
                                        std::to_string(TETHER_ABI_VERSION) + ")");
  int verbose = 0, quiet = 0;
  app.add_flag("-v,--verbose", verbose, "more log output (-vv: trace)");
  app.add_flag("-q,--quiet", quiet, "only errors");
  app.require_subcommand(1);
  app.fallthrough();  // -v/-q also after the subcommand
  app.parse_complete_callback([&] { spdlog::set_level(log_level(verbose, quiet)); });

  // Plugins load once, here: their TETHER_CLI_COMMANDs join the executable's own. Load errors
  // are reported by the commands that use plugins (cli::load_plugins) or when parsing fails.
  auto& plugins = tether::PluginRegistry::global();
  plugins.load_default();
  for (const auto& command : tether::cli::registered_commands()) {
    if (command.cli11_version != CLI11_VERSION) {
      spdlog::warn("{}: its subcommands were built against CLI11 {}, tether against CLI11 {}; "
                   "rebuild it against this tether's CLI11",
                   command.library, command.cli11_version, CLI11_VERSION);
      continue;
    }
    try {
      command.setup(app);
    } catch (const CLI::Error& e) {
      spdlog::warn("{}: subcommand not added: {}", command.library, e.what());
    }
  }

  release_startup_signals();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; any usage error is bad input, exit code 2 like the rest
    // (CLI11's own codes, 105 and up, mean nothing to scripts).
    const int code = app.exit(e);
    if (code != 0) tether::cli::load_plugins();  // a plugin that failed to load lacks its commands
    return code == 0 ? 0 : 2;
  } catch (const tether::cli::ExitRequest& r) {
    return r.code;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
}

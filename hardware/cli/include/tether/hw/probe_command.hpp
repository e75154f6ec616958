// `tether hw probe <protocol>`: each driver family registers its probe with its own
// TETHER_CLI_COMMAND and hangs it under the shared group this returns:
//
//   TETHER_CLI_COMMAND([](CLI::App& app) {
//     auto* c = tether::hw::hw_probe_command(app)->add_subcommand("p2os", "...");
//     ...
//   });
//
// Its source goes into the tether_hw_cli object library (hardware/cli/CMakeLists.txt says how).
// A probe prints, as its last stdout line, one JSON object with "connected", "device" and
// "protocol", and exits 1 when the device does not answer.
#pragma once

#include <CLI/CLI.hpp>

namespace tether::hw {

/// The `hw probe` subcommand of `app`, creating `hw` and `probe` if no probe has yet.
CLI::App* hw_probe_command(CLI::App& app);

}  // namespace tether::hw

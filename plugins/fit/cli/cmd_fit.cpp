// `tether fit`: tune a follower from its own logs (Kalman noise, controller gains).
#include "tether/cli.hpp"
#include "fit_commands.hpp"

TETHER_CLI_COMMAND([](CLI::App& app) {
  auto* fit = app.add_subcommand("fit", "fit models to logs: Kalman noise, controller gains");
  fit->require_subcommand(1);
  tether::fit::add_fit_kalman(*fit);
  tether::fit::add_fit_simulate(*fit);
  tether::fit::add_fit_gains(*fit);
});

// The subcommands of `tether fit`, each in its own file.
#pragma once

#include <CLI/CLI.hpp>

namespace tether::fit {

void add_fit_kalman(CLI::App& fit);
void add_fit_simulate(CLI::App& fit);
void add_fit_gains(CLI::App& fit);

}  // namespace tether::fit

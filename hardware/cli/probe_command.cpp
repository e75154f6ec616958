#include "tether/hw/probe_command.hpp"

namespace tether::hw {
namespace {

CLI::App* find_or_add(CLI::App& parent, const std::string& name, const std::string& help) {
  for (CLI::App* sub : parent.get_subcommands([](CLI::App*) { return true; }))
    if (sub->get_name() == name) return sub;
  CLI::App* sub = parent.add_subcommand(name, help);
  sub->require_subcommand(1);
  return sub;
}

}  // namespace

CLI::App* hw_probe_command(CLI::App& app) {
  CLI::App* hw = find_or_add(app, "hw", "real hardware: check a device before running a graph");
  return find_or_add(*hw, "probe",
                     "connect to a device, query it, print one JSON line (exit 1: no answer)");
}

}  // namespace tether::hw

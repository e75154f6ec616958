// plugins and inspect: what gst-inspect does for GStreamer.
#include <fmt/format.h>

#include <iostream>

#include "tether/cli.hpp"
#include "tether/graph.hpp"

namespace tether::cli {
namespace {

std::string port_line(const PortSpec& p) {
  std::string flags;
  if (p.is_input && !p.required) flags += " optional";
  if (p.is_input && p.mode == InputMode::Latest) flags += " latest";
  return fmt::format("    {:<14} {:<16}{} {}", p.name, p.same_as >= 0 ? "(as input)" : p.type,
                     flags.empty() ? "" : " [" + flags.substr(1) + "]", p.doc);
}

std::string param_line(const ParamSpec& p) {
  std::string limits;
  if (p.min && p.max) limits = fmt::format(" [{}, {}]", *p.min, *p.max);
  else if (p.min) limits = fmt::format(" [>= {}]", *p.min);
  else if (p.max) limits = fmt::format(" [<= {}]", *p.max);
  if (!p.choices.empty()) {
    std::string c;
    for (const auto& x : p.choices) c += (c.empty() ? "" : "|") + x;
    limits += " {" + c + "}";
  }
  return fmt::format("    {:<18} {:<8} = {:<12}{} {}", p.name, to_string(p.type),
                     p.required ? "(required)" : format_param(p.default_value), limits, p.doc);
}

void describe(const std::string& name, const Spec& s, const PluginInfo& info, bool full) {
  std::cout << name << ": " << s.doc() << "\n";
  if (full) std::cout << "  file: " << info.file << "\n";
  std::cout << "  inputs:" << (s.inputs().empty() ? " none (source)" : "") << "\n";
  for (const auto& p : s.inputs()) std::cout << port_line(p) << "\n";
  if (full && s.inputs().size() > 1) {
    const char* pol = s.sync_policy() == SyncPolicy::Exact ? "exact"
                      : s.sync_policy() == SyncPolicy::Any ? "any"
                                                           : "approximate";
    std::cout << "  sync: " << pol;
    if (s.sync_policy() == SyncPolicy::Approximate)
      std::cout << " (tolerance " << s.sync_tolerance_ns() / 1e6 << " ms)";
    std::cout << "\n";
  }
  std::cout << "  outputs:" << (s.outputs().empty() ? " none (sink)" : "") << "\n";
  for (const auto& p : s.outputs()) std::cout << port_line(p) << "\n";
  std::cout << "  parameters:" << (s.params().empty() ? " none" : "") << "\n";
  for (const auto& p : s.params()) std::cout << param_line(p) << "\n";
}

}  // namespace

TETHER_CLI_COMMAND([](CLI::App& app) {
  auto* c = app.add_subcommand("plugins", "list every plugin with its ports and parameters");
  c->callback([] {
    load_plugins();
    auto& reg = PluginRegistry::global();
    for (const auto& name : reg.names()) {
      Spec s;
      reg.create(name)->declare(s);
      describe(name, s, *reg.find(name), false);
      std::cout << "\n";
    }
    std::cout << reg.names().size() << " plugins from";
    for (const auto& d : PluginRegistry::default_search_path()) std::cout << " " << d;
    std::cout << "\n";
    for (const auto& e : reg.errors()) std::cout << "not loaded: " << e.file << ": " << e.message << "\n";
  });
});

TETHER_CLI_COMMAND([](CLI::App& app) {
  auto name = std::make_shared<std::string>();
  auto* c = app.add_subcommand("inspect", "show one plugin's ports, parameters and file");
  c->add_option("plugin", *name, "plugin name")->required();
  c->callback([=] {
    load_plugins();
    auto& reg = PluginRegistry::global();
    const PluginInfo* info = reg.find(*name);
    if (!info) {
      std::cerr << "error: unknown plugin '" << *name << "'" << did_you_mean(*name, reg.names())
                << " (`tether plugins` lists them)\n";
      fail(2);
    }
    Spec s;
    reg.create(*name)->declare(s);
    describe(*name, s, *info, true);
  });
});

}  // namespace tether::cli

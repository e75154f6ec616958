#include "plugin_defaults.hpp"

#include <tether/registry.hpp>
#include <tether/spec.hpp>

#include <filesystem>
#include <stdexcept>

namespace tether::fit {

void load_plugin_module(const std::string& module) {
  for (const std::string& dir : PluginRegistry::default_search_path()) {
    const std::string f = dir + "/lib" + module + ".so";
    if (std::filesystem::exists(f) && PluginRegistry::global().load_file(f)) return;
  }
  PluginRegistry::global().load_default();
}

ParamValue plugin_default(const std::string& plugin, const std::string& param) {
  auto& reg = PluginRegistry::global();
  if (!reg.find(plugin)) reg.load_default();
  std::unique_ptr<Node> node = reg.create(plugin);
  if (!node)
    throw std::runtime_error("plugin '" + plugin + "' is not loaded: build it, or point "
                             "TETHER_PLUGIN_PATH at the folder holding it");
  Spec s;
  node->declare(s);
  const ParamSpec* p = s.find_param(param);
  if (!p) throw std::runtime_error("plugin '" + plugin + "' has no parameter '" + param + "'");
  return p->default_value;
}

double plugin_default_double(const std::string& plugin, const std::string& param) {
  const ParamValue v = plugin_default(plugin, param);
  if (auto* d = std::get_if<double>(&v)) return *d;
  if (auto* i = std::get_if<int64_t>(&v)) return static_cast<double>(*i);
  throw std::runtime_error("parameter '" + plugin + "." + param + "' is not a number");
}

std::vector<double> plugin_default_list(const std::string& plugin, const std::string& param) {
  const ParamValue v = plugin_default(plugin, param);
  if (auto* l = std::get_if<std::vector<double>>(&v)) return *l;
  throw std::runtime_error("parameter '" + plugin + "." + param + "' is not a list of numbers");
}

}  // namespace tether::fit

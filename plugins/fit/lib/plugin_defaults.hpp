// The defaults a plugin declares for its parameters, read from the plugin itself, so that the
// fit commands compare against exactly what a graph gets when it sets nothing.
#pragma once

#include <tether/params.hpp>

#include <string>

namespace tether::fit {

/// Loads lib<module>.so from the plugin search path (cheaper than loading every plugin); when
/// it is not found there, loads all plugins.
void load_plugin_module(const std::string& module);

/// Declared default of `param` of plugin `plugin` (loads every plugin if it is not loaded yet). Throws
/// std::runtime_error saying which plugin or parameter is missing and how to get it.
ParamValue plugin_default(const std::string& plugin, const std::string& param);
double plugin_default_double(const std::string& plugin, const std::string& param);
std::vector<double> plugin_default_list(const std::string& plugin, const std::string& param);

}  // namespace tether::fit

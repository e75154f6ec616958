// Conversion of yaml-cpp nodes into ConfigValue (yaml-cpp stays out of the public headers).
#pragma once

#include <yaml-cpp/yaml.h>

#include "tether/config_value.hpp"

namespace tether::detail {
ConfigValue from_yaml(const YAML::Node& n);
}

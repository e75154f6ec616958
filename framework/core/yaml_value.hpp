// Conversion of yaml-cpp nodes into ConfigValue (yaml-cpp stays out of the public headers).
#pragma once

#include <yaml-cpp/yaml.h>

#include "tether/config_value.hpp"

#include <stdexcept>

namespace tether::detail {

/// A YAML value that aliases make refer to itself (`&a [*a]`), or expand beyond
/// kMaxYamlValues values or kMaxYamlDepth levels (each alias copies its anchor).
struct YamlValueTooLarge : std::runtime_error {
  using std::runtime_error::runtime_error;
};
inline constexpr size_t kMaxYamlValues = 10000;
inline constexpr int kMaxYamlDepth = 256;

/// Throws YamlValueTooLarge (see above).
ConfigValue from_yaml(const YAML::Node& n);

}  // namespace tether::detail

// ConfigValue: a parameter value as written in a graph file or given at run time, before it is
// typed against the node's declaration: a scalar (its text), a list, a map, or nothing.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace tether {

class ConfigValue {
 public:
  enum class Kind { Null, Scalar, List, Map };

  ConfigValue() = default;  ///< nothing (`key:` with no value)
  ConfigValue(const char* text) : kind_(Kind::Scalar), text_(text) {}   // NOLINT: implicit
  ConfigValue(std::string text) : kind_(Kind::Scalar), text_(std::move(text)) {}  // NOLINT
  ConfigValue(bool b) : kind_(Kind::Scalar), text_(b ? "true" : "false") {}  // NOLINT
  ConfigValue(int i) : ConfigValue(static_cast<int64_t>(i)) {}          // NOLINT
  ConfigValue(int64_t i) : kind_(Kind::Scalar), text_(std::to_string(i)) {}  // NOLINT
  ConfigValue(double d);                                                // NOLINT
  ConfigValue(const std::vector<double>& list);                         // NOLINT

  static ConfigValue list(std::vector<ConfigValue> items);
  static ConfigValue map(std::vector<std::pair<std::string, ConfigValue>> entries);
  /// Parses a YAML value (`--set` text, a live-view field): `3`, `[1, 2]`, `{a: 1}`, `abc`.
  /// Text that is not valid YAML is taken as a plain string.
  static ConfigValue parse_yaml(const std::string& text);

  Kind kind() const { return kind_; }
  bool is_null() const { return kind_ == Kind::Null; }
  bool is_scalar() const { return kind_ == Kind::Scalar; }
  bool is_list() const { return kind_ == Kind::List; }
  bool is_map() const { return kind_ == Kind::Map; }

  const std::string& text() const { return text_; }  ///< scalars
  const std::vector<ConfigValue>& items() const { return items_; }  ///< lists
  const std::vector<std::pair<std::string, ConfigValue>>& entries() const { return entries_; }

  /// Scalar readings, YAML 1.2 core schema style: false when the text is not one.
  bool to_bool(bool& out) const;
  bool to_int(int64_t& out) const;  ///< whole numbers: 12, -3, 0x1F
  bool to_double(double& out) const;  ///< also .nan, .inf, -.inf

  /// How the value reads in a message: 'text', "a list", "a map" or "nothing".
  std::string describe() const;

 private:
  Kind kind_ = Kind::Null;
  std::string text_;
  std::vector<ConfigValue> items_;
  std::vector<std::pair<std::string, ConfigValue>> entries_;
};

}  // namespace tether

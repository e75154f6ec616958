#include "tether/config_value.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "yaml_value.hpp"

namespace tether {

ConfigValue::ConfigValue(double d) : kind_(Kind::Scalar) {
  if (std::isnan(d)) text_ = ".nan";
  else if (std::isinf(d)) text_ = d > 0 ? ".inf" : "-.inf";
  else {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", d);
    text_ = buf;
  }
}

ConfigValue::ConfigValue(const std::vector<double>& list) : kind_(Kind::List) {
  for (double d : list) items_.emplace_back(d);
}

ConfigValue ConfigValue::list(std::vector<ConfigValue> items) {
  ConfigValue v;
  v.kind_ = Kind::List;
  v.items_ = std::move(items);
  return v;
}

ConfigValue ConfigValue::map(std::vector<std::pair<std::string, ConfigValue>> entries) {
  ConfigValue v;
  v.kind_ = Kind::Map;
  v.entries_ = std::move(entries);
  return v;
}

ConfigValue ConfigValue::parse_yaml(const std::string& text) {
  try {
    ConfigValue v = detail::from_yaml(YAML::Load(text));
    if (!v.is_null()) return v;
  } catch (const YAML::Exception&) {
  } catch (const detail::YamlValueTooLarge&) {
  }
  return ConfigValue(text);
}

namespace {
std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}
}  // namespace

bool ConfigValue::to_bool(bool& out) const {
  if (!is_scalar()) return false;
  const std::string t = lower(text_);
  if (t == "true" || t == "yes" || t == "on" || t == "y") return out = true, true;
  if (t == "false" || t == "no" || t == "off" || t == "n") return out = false, true;
  return false;
}

bool ConfigValue::to_int(int64_t& out) const {
  if (!is_scalar() || text_.empty()) return false;
  const char* b = text_.data();
  const char* e = b + text_.size();
  bool neg = false;
  if (*b == '+' || *b == '-') neg = *b++ == '-';
  int base = 10;
  if (e - b > 2 && b[0] == '0' && (b[1] == 'x' || b[1] == 'X')) base = 16, b += 2;
  else if (e - b > 2 && b[0] == '0' && b[1] == 'o') base = 8, b += 2;
  uint64_t u = 0;
  auto r = std::from_chars(b, e, u, base);
  if (r.ec != std::errc() || r.ptr != e || b == e) return false;
  if (u > static_cast<uint64_t>(INT64_MAX) + (neg ? 1 : 0)) return false;
  out = neg ? static_cast<int64_t>(0 - u) : static_cast<int64_t>(u);
  return true;
}

bool ConfigValue::to_double(double& out) const {
  if (!is_scalar() || text_.empty()) return false;
  const std::string t = lower(text_);
  if (t == ".nan") return out = NAN, true;
  if (t == ".inf" || t == "+.inf") return out = INFINITY, true;
  if (t == "-.inf") return out = -INFINITY, true;
  int64_t i;
  if (to_int(i)) return out = static_cast<double>(i), true;
  // strtod also reads "nan", "inf", hex floats; YAML spells those differently, so refuse them.
  for (char c : t)
    if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 'e' || c == '+' ||
          c == '-'))
      return false;
  char* end = nullptr;
  out = std::strtod(text_.c_str(), &end);
  return end == text_.c_str() + text_.size();
}

std::string ConfigValue::describe() const {
  switch (kind_) {
    case Kind::Scalar: return "'" + text_ + "'";
    case Kind::List: return "a list";
    case Kind::Map: return "a map";
    case Kind::Null: break;
  }
  return "nothing";
}

namespace detail {
namespace {

ConfigValue convert(const YAML::Node& n, int depth, size_t& budget) {
  if (depth > kMaxYamlDepth)
    throw YamlValueTooLarge("nested more than " + std::to_string(kMaxYamlDepth) +
                            " levels deep (an alias inside its own anchor, such as "
                            "'&a [*a]', nests without end)");
  if (budget-- == 0)
    throw YamlValueTooLarge("more than " + std::to_string(kMaxYamlValues) +
                            " values once its aliases are expanded");
  switch (n.Type()) {
    case YAML::NodeType::Scalar: return ConfigValue(n.Scalar());
    case YAML::NodeType::Sequence: {
      std::vector<ConfigValue> items;
      for (const auto& e : n) items.push_back(convert(e, depth + 1, budget));
      return ConfigValue::list(std::move(items));
    }
    case YAML::NodeType::Map: {
      std::vector<std::pair<std::string, ConfigValue>> entries;
      for (const auto& kv : n)
        entries.emplace_back(kv.first.IsScalar() ? kv.first.Scalar() : "?",
                             convert(kv.second, depth + 1, budget));
      return ConfigValue::map(std::move(entries));
    }
    default: break;
  }
  return ConfigValue();
}

}  // namespace

ConfigValue from_yaml(const YAML::Node& n) {
  size_t budget = kMaxYamlValues;
  return convert(n, 0, budget);
}

}  // namespace detail
}  // namespace tether

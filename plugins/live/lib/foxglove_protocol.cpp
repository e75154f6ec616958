#include "foxglove_protocol.hpp"

#include <cmath>
#include <sstream>

namespace tether::live {

using nlohmann::json;

json server_info(const std::string& name, const std::vector<std::string>& capabilities,
                 const std::string& session_id, const json& metadata) {
  return {{"op", "serverInfo"},
          {"name", name},
          {"capabilities", capabilities},
          {"metadata", metadata},
          {"sessionId", session_id}};
}

json advertise(const std::vector<Channel>& channels) {
  json list = json::array();
  for (const auto& c : channels)
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  return {{"op", "advertise"}, {"channels", std::move(list)}};
}

json status(int level, const std::string& message, const std::string& id) {
  json j = {{"op", "status"}, {"level", level}, {"message", message}};
  if (!id.empty()) j["id"] = id;
  return j;
}

namespace {
void put_le(std::string& out, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
}  // namespace

std::string message_data(uint32_t subscription, uint64_t stamp_ns, const std::string& payload) {
  std::string out;
  out.reserve(13 + payload.size());
  out.push_back(0x01);
  put_le(out, subscription, 4);
  put_le(out, stamp_ns, 8);
  out += payload;
  return out;
}

std::string time_message(uint64_t stamp_ns) {
  std::string out;
  out.push_back(0x02);
  put_le(out, stamp_ns, 8);
  return out;
}

namespace {
// JSON has no NaN or infinity: they travel as strings, as in the recorder's messages.
json number(double d) {
  if (std::isnan(d)) return "NaN";
  if (std::isinf(d)) return d > 0 ? "Infinity" : "-Infinity";
  return d;
}
}  // namespace

json parameter(const std::string& name, const ParamValue& value) {
  json j = {{"name", name}};
  if (const auto* b = std::get_if<bool>(&value)) {
    j["value"] = *b;
  } else if (const auto* i = std::get_if<int64_t>(&value)) {
    j["value"] = *i;
  } else if (const auto* d = std::get_if<double>(&value)) {
    j["value"] = number(*d);
    if (std::isfinite(*d)) j["type"] = "float64";
  } else if (const auto* s = std::get_if<std::string>(&value)) {
    j["value"] = *s;
  } else if (const auto* l = std::get_if<std::vector<double>>(&value)) {
    json a = json::array();
    bool finite = true;
    for (double d : *l) {
      a.push_back(number(d));
      finite = finite && std::isfinite(d);
    }
    j["value"] = std::move(a);
    if (finite) j["type"] = "float64_array";
  } else if (const auto* sl = std::get_if<std::vector<std::string>>(&value)) {
    j["value"] = *sl;
  }
  return j;
}

std::string config_from_json(const json& value, ConfigValue& out) {
  switch (value.type()) {
    case json::value_t::boolean:
      out = ConfigValue(value.get<bool>());
      return "";
    case json::value_t::number_integer:
      out = ConfigValue(value.get<int64_t>());
      return "";
    case json::value_t::number_unsigned: {
      const uint64_t u = value.get<uint64_t>();
      out = u > static_cast<uint64_t>(INT64_MAX) ? ConfigValue(static_cast<double>(u))
                                                 : ConfigValue(static_cast<int64_t>(u));
      return "";
    }
    case json::value_t::number_float:
      out = ConfigValue(value.get<double>());
      return "";
    case json::value_t::string:
      // A string is a scalar as a graph file would hold it: "0.5" types as a number.
      out = ConfigValue(value.get<std::string>());
      return "";
    case json::value_t::array: {
      std::vector<ConfigValue> items;
      for (const auto& v : value) {
        if (v.is_array() || v.is_object()) return "a list may hold only numbers, booleans or strings";
        ConfigValue item;
        std::string err = config_from_json(v, item);
        if (!err.empty()) return err;
        items.push_back(std::move(item));
      }
      out = ConfigValue::list(std::move(items));
      return "";
    }
    case json::value_t::null:
    case json::value_t::discarded:
      return "has no value: parameters of a running graph cannot be unset";
    default:
      return "cannot be a parameter value (an object)";
  }
}

bool split_parameter_name(const std::string& name, std::string& node, std::string& param) {
  const size_t dot = name.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == name.size()) return false;
  node = name.substr(0, dot);
  param = name.substr(dot + 1);
  return true;
}

}  // namespace tether::live

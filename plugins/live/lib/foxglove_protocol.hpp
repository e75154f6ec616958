// The Foxglove WebSocket protocol (subprotocol foxglove.websocket.v1), as tether serves it: the
// JSON and binary messages the server sends and the parameter values both ways. Pure functions,
// no sockets (live_server does those), so that each message can be checked on its own.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <tether/config_value.hpp>
#include <tether/params.hpp>

namespace tether::live {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";

/// One advertised stream.
struct Channel {
  uint32_t id = 0;
  std::string topic;  ///< "/node/port"
  std::string encoding = "json";
  std::string schema_name;
  std::string schema;
  std::string schema_encoding = "jsonschema";
};

nlohmann::json server_info(const std::string& name, const std::vector<std::string>& capabilities,
                           const std::string& session_id, const nlohmann::json& metadata);
nlohmann::json advertise(const std::vector<Channel>& channels);
/// level 0 info, 1 warning, 2 error; `id` lets a newer status replace an older one.
nlohmann::json status(int level, const std::string& message, const std::string& id = "");

/// Binary Message Data: opcode 0x01, uint32 subscription id, uint64 stamp (ns), payload;
/// integers little-endian.
std::string message_data(uint32_t subscription, uint64_t stamp_ns, const std::string& payload);
/// Binary Time: opcode 0x02, uint64 stamp (ns).
std::string time_message(uint64_t stamp_ns);

/// {"name", "value"[, "type"]} for a parameter value: doubles carry type "float64" and lists
/// "float64_array", so that a client keeps 2.0 a double.
nlohmann::json parameter(const std::string& name, const ParamValue& value);
/// A client's value as a graph-file value, to be typed against the declaration like one
/// (Runtime::set_param): numbers, booleans, strings and lists of them. "" on success, else
/// why it cannot be a parameter value (null: parameters cannot be unset).
std::string config_from_json(const nlohmann::json& value, ConfigValue& out);

/// "node.param" split at the first dot; false when there is none or either side is empty.
bool split_parameter_name(const std::string& name, std::string& node, std::string& param);

}  // namespace tether::live

// The JSON form of acme::BrightnessLevel: what mcap_recorder writes to a log (schema
// acme.BrightnessLevel) and the live view sends to Foxglove. Registered when the plugin is
// loaded; an exception here becomes a load error of this plugin, not a crash.
#include "brightness_level.hpp"

#include <nlohmann/json.hpp>
#include <tether/json_messages.hpp>  // time_to_json: the Foxglove time object
#include <tether/message_registry.hpp>

namespace {

const char* const kSchema = R"({
  "title": "acme.BrightnessLevel",
  "description": "Mean grey level of a camera frame, measured by image_brightness",
  "type": "object",
  "properties": {
    "timestamp": {"type": "object", "properties": {"sec": {"type": "integer", "minimum": 0},
                  "nsec": {"type": "integer", "minimum": 0, "maximum": 999999999}}},
    "mean_level": {"type": "number", "description": "mean grey level, 0-255"},
    "kept": {"type": "boolean", "description": "the frame was forwarded"}
  },
  "required": ["timestamp", "mean_level", "kept"]
})";

}  // namespace

TETHER_MESSAGE_CODECS(register_brightness_level) {
  tether::JsonCodec json;
  json.schema = [](const tether::CodecOptions&) {
    return tether::JsonSchema{"acme.BrightnessLevel", "jsonschema", kSchema};
  };
  json.encode = [](const tether::Packet& p, const tether::CodecOptions&) {
    const auto m = p.as<acme::BrightnessLevel>();
    return nlohmann::json{{"timestamp", tether::msgs::time_to_json(p.stamp_ns)},
                          {"mean_level", m->mean_level},
                          {"kept", m->kept}}
        .dump();
  };
  json.decode = [](std::string_view text, int64_t stamp_ns) {
    const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (!j.is_object() || !j.contains("mean_level") || !j["mean_level"].is_number() ||
        !j.contains("kept") || !j["kept"].is_boolean())
      throw tether::CodecError(
          "an acme.BrightnessLevel message needs a number 'mean_level' and a boolean 'kept'");
    acme::BrightnessLevel m;
    m.mean_level = j["mean_level"].get<double>();
    m.kept = j["kept"].get<bool>();
    return tether::Packet::of(std::make_shared<const acme::BrightnessLevel>(m), stamp_ns);
  };
  registry.add_json<acme::BrightnessLevel>(std::move(json));
}

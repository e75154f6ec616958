// The JSON forms of the framework's message types in the MessageRegistry: the schema each is
// logged with and its encode/decode (json_messages.cpp, json_images.cpp). The bytes are those
// the recorder always wrote, so old logs read and new ones match them.
#include <memory>
#include <string>
#include <utility>

#include "tether/framework_messages.hpp"
#include "tether/json_messages.hpp"
#include "tether/json_schemas.hpp"

namespace tether {

namespace {

using nlohmann::json;

JsonSchema embedded(const std::string& name) { return {name, "jsonschema", msgs::schema_text(name)}; }

// A decode that turns the JSON library's own errors (a field of the wrong kind deep inside a
// value) into CodecError, so readers catch one type for every bad message.
template <class T, class FromJson>
std::function<Packet(std::string_view, int64_t)> decoder(FromJson from_json) {
  return [from_json](std::string_view text, int64_t stamp_ns) {
    json j;
    try {
      j = json::parse(text);
    } catch (const json::exception& e) {
      throw CodecError(std::string("message is not valid JSON: ") + e.what());
    }
    try {
      return Packet::of<T>(std::make_shared<const T>(from_json(j)), stamp_ns);
    } catch (const json::exception& e) {
      throw CodecError(std::string("bad ") + MessageTraits<T>::name + " message: " + e.what());
    }
  };
}

// A type logged under one fixed schema, "tether.<Name>" unless named.
template <class T, class FromJson>
void add_plain(MessageRegistry& registry, FromJson from_json, std::string schema = "") {
  if (schema.empty()) schema = std::string("tether.") + MessageTraits<T>::name;
  JsonCodec c;
  c.schema = [schema](const CodecOptions&) { return embedded(schema); };
  c.encode = [](const Packet& p, const CodecOptions&) {
    return msgs::to_json(*p.as<T>(), p.stamp_ns).dump();
  };
  c.decode = decoder<T>(from_json);
  registry.add_json<T>(std::move(c));
}

}  // namespace

void register_framework_json(MessageRegistry& registry) {
  // Images: the schema follows "image_format"; either schema reads back (and RawImage logs
  // written by other tools read as Image, which takes every encoding, not as DepthImage).
  JsonCodec image;
  image.schema = [](const CodecOptions& o) {
    return embedded(msgs::image_schema_name(msgs::image_options(o).format));
  };
  image.reads_schemas = {"foxglove.CompressedImage", "foxglove.RawImage"};
  image.encode = [](const Packet& p, const CodecOptions& o) {
    return msgs::image_to_json(*p.as<Image>(), p.stamp_ns, msgs::image_options(o)).dump();
  };
  image.decode = decoder<Image>(msgs::image_from_json);
  registry.add_json<Image>(std::move(image));

  JsonCodec depth;
  depth.schema = [](const CodecOptions&) { return embedded("foxglove.RawImage"); };
  depth.encode = [](const Packet& p, const CodecOptions&) {
    return msgs::depth_to_json(*p.as<DepthImage>(), p.stamp_ns).dump();
  };
  depth.decode = decoder<DepthImage>(msgs::depth_from_json);
  registry.add_json<DepthImage>(std::move(depth));

  add_plain<Target>(registry, msgs::target_from_json);
  add_plain<GroundTruth>(registry, msgs::ground_truth_from_json);
  add_plain<Window>(registry, msgs::window_from_json);
  add_plain<StateEstimate>(registry, msgs::state_estimate_from_json);
  add_plain<VelocityCommand>(registry, msgs::velocity_from_json);
  add_plain<PanTiltCommand>(registry, msgs::pan_tilt_from_json);
  add_plain<OdometryPose>(registry, msgs::odometry_from_json, "foxglove.Odometry");
  add_plain<FollowerState>(registry, msgs::follower_state_from_json);
  add_plain<Path2D>(registry, msgs::path_from_json);
  add_plain<SonarScan>(registry, msgs::sonar_scan_from_json);
  // sensor_msgs/msg/CameraInfo's tether type: echoed and recorded as JSON like the rest.
  add_plain<CameraInfo>(registry, msgs::camera_info_from_json);
}

}  // namespace tether

// MessageRegistry: what each message type can be turned into, registered once beside the
// type's definition: JSON (MCAP logs, the live view) and, where ROS 2 has an equivalent, the
// ROS 2 type with its ros2msg text and CDR bytes (DDS, rosbag2). The recorder, the player, the
// live view and the ROS 2 nodes only look types up here, so a plugin's own message type is
// recordable, viewable and bridgeable without a change to any of them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <typeinfo>
#include <utility>
#include <vector>

#include "tether/packet.hpp"

namespace tether {

/// Bytes that cannot be read as the message they claim to be (bad JSON, a missing field, a
/// truncated CDR sample, an unknown encoding); the text names what is wrong.
class CodecError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A message type as one build sees it. Two structs registered under one name with another
/// size, alignment or C++ type are an error at load, not a wrong cast later.
struct MessageLayout {
  std::size_t size = 0;
  std::size_t align = 0;
  std::string cxx_type;  ///< mangled (typeid) name
  bool operator==(const MessageLayout& o) const {
    return size == o.size && align == o.align && cxx_type == o.cxx_type;
  }
  bool operator!=(const MessageLayout& o) const { return !(*this == o); }
  /// "tether::Target (48 bytes, align 8)".
  std::string describe() const;
};

template <class T>
MessageLayout layout_of() {
  return {sizeof(T), alignof(T), typeid(T).name()};
}

/// Settings a caller passes to encoders, by name (the recorder's and live view's images:
/// "image_format" jpeg|png|raw, "jpeg_quality", "png_level"). Unknown keys are ignored.
using CodecOptions = std::map<std::string, std::string>;

struct JsonSchema {
  std::string name;  ///< "tether.Target", "foxglove.CompressedImage"
  std::string encoding = "jsonschema";
  std::string text;
};

struct JsonCodec {
  /// The schema a channel of this type is written with under these options.
  std::function<JsonSchema(const CodecOptions&)> schema;
  /// Further schema names whose messages decode as this type (Foxglove's own, older logs).
  std::vector<std::string> reads_schemas;
  /// The message as JSON text; its stamp goes into the message's timestamp field.
  std::function<std::string(const Packet&, const CodecOptions&)> encode;
  /// A packet stamped `stamp_ns`; throws CodecError naming the bad field.
  std::function<Packet(std::string_view json, int64_t stamp_ns)> decode;
};

/// The header fields a ROS 2 message carries beside the tether payload.
struct Ros2Header {
  int64_t stamp_ns = 0;  ///< header.stamp: the tether capture stamp (docs/ros2.md: its clock)
  std::string frame_id;
  /// Set by a decoder that read a header.stamp; false for a form without a header
  /// (geometry_msgs/msg/Twist), whose receiver stamps the packet itself (ros2_subscriber:
  /// the DDS source timestamp, else the arrival time). Encoders ignore it.
  bool has_stamp = false;
};

/// One ROS 2 form of a tether type. A tether type may have several (Twist and TwistStamped),
/// and one ROS type may read as several tether types (sensor_msgs/msg/Image as Image or as
/// DepthImage).
struct Ros2Codec {
  std::string ros_type;    ///< "sensor_msgs/msg/Image"
  /// ros2msg text as rosbag2 stores it: the root .msg, then for each dependency a line of 80
  /// '=', "MSG: pkg/Type" and its text.
  std::string definition;
  /// The whole serialized sample: encapsulation header 00 01 00 00, then XCDR1
  /// little-endian. Empty function: this form is only read (CameraInfo in, ...).
  std::function<std::string(const Packet&, const Ros2Header&, const CodecOptions&)> encode;
  /// The packet (stamped with header.stamp) and the header; throws CodecError for a truncated
  /// sample, a wrong encapsulation, a sequence length past the end or an unknown encoding.
  /// Empty function: this form is only written.
  std::function<Packet(std::string_view sample, Ros2Header* header)> decode;
};

/// Everything registered for one tether message type.
struct MessageType {
  std::string name;  ///< MessageTraits<T>::name
  MessageLayout layout;
  std::string registered_by;  ///< the shared object (or "(built-in)") that registered it first
  std::optional<JsonCodec> json;
  /// The first that encodes is the default one to send as. A deque: a form added later (a
  /// plugin loaded after another) leaves the Ros2Codec pointers handed out before valid.
  std::deque<Ros2Codec> ros2;

  /// The form of `ros_type`, or null.
  const Ros2Codec* ros2_form(std::string_view ros_type) const;
  /// The form sent when no ROS type is named: the first that encodes, or null.
  const Ros2Codec* default_ros2_out() const;
};

class MessageRegistry {
 public:
  static MessageRegistry& global();

  /// Registers T (the name from TETHER_MESSAGE_TYPE) and its JSON form; replaces an earlier
  /// JSON form of the same type.
  template <class T>
  void add_json(JsonCodec codec) {
    add_json(MessageTraits<T>::name, layout_of<T>(), std::move(codec));
  }
  /// Adds a ROS 2 form of T; one of the same ROS type replaces the earlier one.
  template <class T>
  void add_ros2(Ros2Codec codec) {
    add_ros2(MessageTraits<T>::name, layout_of<T>(), std::move(codec));
  }
  /// Declares T's layout without codecs, so a clash of names is found.
  template <class T>
  void declare() {
    declare(MessageTraits<T>::name, layout_of<T>());
  }

  void declare(const std::string& name, const MessageLayout& layout);
  void add_json(const std::string& name, const MessageLayout& layout, JsonCodec codec);
  void add_ros2(const std::string& name, const MessageLayout& layout, Ros2Codec codec);

  /// Null when `name` is not registered. Pointers to types and their forms stay valid for the
  /// process's life. Registration happens while shared objects load, before a run; replacing a
  /// form that a running graph uses is not thread-safe.
  const MessageType* find(std::string_view name) const;
  /// Registered type names, sorted.
  std::vector<std::string> names() const;
  /// Names of the types with a JSON form (recordable, viewable), sorted.
  std::vector<std::string> json_types() const;
  /// Names of the types with a ROS 2 form, sorted.
  std::vector<std::string> ros2_types() const;
  /// The type whose reads_schemas holds `schema`, else the one whose JSON schema (under the
  /// default options) is `schema`, or null.
  const MessageType* find_by_schema(std::string_view schema) const;
  /// The (type, form) pairs that read or write ROS type `ros_type`, in registration order.
  std::vector<std::pair<const MessageType*, const Ros2Codec*>> find_ros2(
      std::string_view ros_type) const;

  /// Conflicts found since the last call (a name registered with two layouts), each naming
  /// both layouts and who registered them. The plugin loader turns them into load errors of
  /// the file being loaded.
  std::vector<std::string> take_errors();
  /// Runs a TETHER_MESSAGE_CODECS function; an exception it throws becomes an error of the
  /// file being loaded (an exception out of a static initialiser would end the process).
  bool run_registration(const char* what, void (*fn)(MessageRegistry&));
  /// Who is registering now: set by the plugin loader around dlopen.
  void set_loading_file(const std::string& file);

 private:
  MessageType* entry(const std::string& name, const MessageLayout& layout);

  mutable std::mutex mutex_;
  std::deque<MessageType> types_;  // deque: pointers to entries stay valid as it grows
  std::vector<std::string> errors_;
  std::string loading_file_ = "(built-in)";
};

/// A function run once when its shared object is loaded, to register message codecs:
///   TETHER_MESSAGE_CODECS(register_my_types) { registry.add_json<MyType>({...}); }
/// (the body sees `tether::MessageRegistry& registry`).
#define TETHER_MESSAGE_CODECS_CONCAT2(a, b) a##b
#define TETHER_MESSAGE_CODECS_CONCAT(a, b) TETHER_MESSAGE_CODECS_CONCAT2(a, b)
#define TETHER_MESSAGE_CODECS(FN)                                                       \
  static void FN(::tether::MessageRegistry& registry);                                  \
  namespace {                                                                           \
  const bool TETHER_MESSAGE_CODECS_CONCAT(tether_codecs_registered_, __LINE__) =        \
      ::tether::MessageRegistry::global().run_registration(#FN, &FN);                   \
  }                                                                                     \
  static void FN([[maybe_unused]] ::tether::MessageRegistry& registry)

}  // namespace tether

// Which schema and bytes each message type gets in a log, and back: thin wrappers over the
// MessageRegistry's JSON forms (tether/message_registry.hpp), so any registered type -- the
// framework's (tether::register_framework_messages, called by each function here) or a
// plugin's own (TETHER_MESSAGE_CODECS) -- is recorded, replayed and viewed the same way.
#pragma once

#include <string>
#include <vector>

#include <tether/message_registry.hpp>
#include <tether/packet.hpp>
#include <tether/types.hpp>  // the framework types most callers decode to

#include "mcap_reader.hpp"

namespace tether::record {

/// Bad message bytes, or a type without a JSON form.
using CodecError = tether::CodecError;

/// The schema and encodings a channel of one tether type is written with.
struct ChannelEncoding {
  std::string schema_name;  ///< "foxglove.CompressedImage", "tether.Target", ...
  std::string schema_encoding = "jsonschema";
  std::string schema_text;
  std::string message_encoding = "json";
};

/// The types a recorder can write: those with a JSON form in the registry, sorted.
std::vector<std::string> recordable_types();
bool is_recordable(const std::string& type);
/// Whether a JSON message of `type` can be read back (the type and its decoder are registered).
bool is_decodable(const std::string& type);

/// `options`: CodecOptions for the encoders (images: "image_format" jpeg|png|raw,
/// "jpeg_quality", "png_level"). Throws CodecError naming the type and the recordable ones
/// when the type has no JSON form.
ChannelEncoding channel_encoding(const std::string& type, const CodecOptions& options = {});
/// The JSON bytes of a packet (its stamp goes into the message's timestamp).
std::string encode_packet(const Packet& p, const CodecOptions& options = {});
/// A packet of `type` stamped `stamp_ns`; throws CodecError for bad JSON or fields.
Packet decode_packet(const std::string& type, const std::string& data, int64_t stamp_ns);

/// The tether type a channel holds: its "tether_type" metadata, else the registered type that
/// reads its schema (foxglove.CompressedImage/RawImage: Image, foxglove.Odometry: OdometryPose,
/// tether.X: X); "" when unknown.
std::string channel_tether_type(const McapChannel& channel, const McapSchema* schema);

}  // namespace tether::record

// Which schema and bytes each framework message type gets in a log, and back: the one place
// that maps tether type names to codecs (image_codec, message_codec).
#pragma once

#include <string>
#include <vector>

#include <tether/packet.hpp>

#include "image_codec.hpp"
#include "mcap_reader.hpp"
#include "message_codec.hpp"

namespace tether::record {

/// The schema and encodings a channel of one tether type is written with.
struct ChannelEncoding {
  std::string schema_name;  ///< "foxglove.CompressedImage", "tether.Target", ...
  std::string schema_encoding = "jsonschema";
  std::string schema_text;
  std::string message_encoding = "json";
};

/// The types a recorder can write: Image, DepthImage, Target, GroundTruth, Window,
/// StateEstimate, VelocityCommand, PanTiltCommand, OdometryPose, FollowerState, Path2D.
std::vector<std::string> recordable_types();
bool is_recordable(const std::string& type);

/// Throws CodecError naming the type and the recordable ones when there is no codec.
ChannelEncoding channel_encoding(const std::string& type, const ImageEncodeOptions& images);
/// The JSON bytes of a packet (its stamp goes into the message's timestamp).
std::string encode_packet(const Packet& p, const ImageEncodeOptions& images);
/// A packet of `type` stamped `stamp_ns`; throws CodecError for bad JSON or fields.
Packet decode_packet(const std::string& type, const std::string& data, int64_t stamp_ns);

/// The tether type a channel holds: its "tether_type" metadata, else guessed from the schema
/// (foxglove.CompressedImage/RawImage: Image, foxglove.Odometry: OdometryPose, tether.X: X);
/// "" when unknown.
std::string channel_tether_type(const McapChannel& channel, const McapSchema* schema);

}  // namespace tether::record

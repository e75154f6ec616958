// Images in logs: foxglove.CompressedImage (JPEG or PNG, via cv::imencode) or foxglove.RawImage
// (uncompressed, any depth), as JSON with base64 data. The tether fields Foxglove has no place
// for (camera intrinsics, the ROS encoding) ride along as extra properties "tether_camera" and
// "tether_encoding", which JSON schema readers ignore. PNG and raw are lossless.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include <tether/types.hpp>

namespace tether::record {

enum class ImageFormat { Jpeg, Png, Raw };
/// "jpeg", "png" or "raw"; throws std::invalid_argument otherwise.
ImageFormat parse_image_format(const std::string& name);
const char* to_string(ImageFormat f);

struct ImageEncodeOptions {
  ImageFormat format = ImageFormat::Jpeg;
  int jpeg_quality = 90;  ///< 1..100
  int png_level = 1;      ///< zlib level 0..9: 1 is fast and already small
};

/// The schema a format is written with: "foxglove.CompressedImage" or "foxglove.RawImage".
const char* image_schema_name(ImageFormat f);

/// Throws CodecError (message_codec.hpp) for pixels the format cannot hold (float as JPEG...).
nlohmann::json image_to_json(const Image& img, int64_t stamp_ns, const ImageEncodeOptions& o);
/// Reads either schema (told apart by its fields).
Image image_from_json(const nlohmann::json& j);

/// Depth is always foxglove.RawImage "32FC1": metres, bit-exact.
nlohmann::json depth_to_json(const DepthImage& depth, int64_t stamp_ns);
DepthImage depth_from_json(const nlohmann::json& j);

}  // namespace tether::record

// JSON form of the framework's messages, as MCAP logs and the live view carry them
// (docs/recording.md). Registered in the MessageRegistry by register_framework_messages()
// (framework_messages.hpp); the functions are public for readers that want one field of a
// log without a Packet (tether fit) and for tests.
//
// Doubles are written in their shortest exact form, so decode(encode(m)) == m bit for bit;
// non-finite values are written as the strings "NaN", "Infinity", "-Infinity".
//
// Images: foxglove.CompressedImage (JPEG or PNG, via cv::imencode) or foxglove.RawImage
// (uncompressed, any depth), with base64 data. The tether fields Foxglove has no place for
// (camera intrinsics, the ROS encoding) ride along as extra properties "tether_camera" and
// "tether_encoding", which JSON schema readers ignore. PNG and raw are lossless.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include <tether/message_registry.hpp>
#include <tether/sonar_scan.hpp>
#include <tether/types.hpp>

namespace tether::msgs {

/// {"sec": s, "nsec": ns}, the Foxglove time object; stamps before the epoch are refused.
nlohmann::json time_to_json(int64_t stamp_ns);
int64_t time_from_json(const nlohmann::json& j);

nlohmann::json to_json(const Target& m, int64_t stamp_ns);
nlohmann::json to_json(const GroundTruth& m, int64_t stamp_ns);
nlohmann::json to_json(const Window& m, int64_t stamp_ns);
nlohmann::json to_json(const StateEstimate& m, int64_t stamp_ns);
nlohmann::json to_json(const VelocityCommand& m, int64_t stamp_ns);
nlohmann::json to_json(const PanTiltCommand& m, int64_t stamp_ns);
/// foxglove.Odometry; theta is also kept exactly in metadata (a quaternion does not round-trip).
nlohmann::json to_json(const OdometryPose& m, int64_t stamp_ns);
/// `mode` as its name ("following", ...) and as `mode_id` (0-3) for plots.
nlohmann::json to_json(const FollowerState& m, int64_t stamp_ns);
nlohmann::json to_json(const Path2D& m, int64_t stamp_ns);
/// One object per transducer: range, pose, updated (arrays of equal length are required).
nlohmann::json to_json(const SonarScan& m, int64_t stamp_ns);
/// tether.CameraInfo: the intrinsics as tether holds them (width, height, fx, fy, cx, cy,
/// the plumb-bob distortion, frame_id), exactly.
nlohmann::json to_json(const CameraInfo& m, int64_t stamp_ns);

/// Each throws CodecError naming the missing or mistyped field. Logs written before
/// GroundTruth had its own stream hold `truth` and `has_truth` in their Targets; they are read
/// (and ignored) like any other extra field.
Target target_from_json(const nlohmann::json& j);
GroundTruth ground_truth_from_json(const nlohmann::json& j);
Window window_from_json(const nlohmann::json& j);
StateEstimate state_estimate_from_json(const nlohmann::json& j);
VelocityCommand velocity_from_json(const nlohmann::json& j);
PanTiltCommand pan_tilt_from_json(const nlohmann::json& j);
OdometryPose odometry_from_json(const nlohmann::json& j);
/// The mode is read from its name; an unknown name is a CodecError naming it.
FollowerState follower_state_from_json(const nlohmann::json& j);
Path2D path_from_json(const nlohmann::json& j);
SonarScan sonar_scan_from_json(const nlohmann::json& j);
CameraInfo camera_info_from_json(const nlohmann::json& j);

enum class ImageFormat { Jpeg, Png, Raw };
/// "jpeg" (or "jpg"), "png" or "raw"; throws std::invalid_argument otherwise.
ImageFormat parse_image_format(const std::string& name);
const char* to_string(ImageFormat f);

struct ImageEncodeOptions {
  ImageFormat format = ImageFormat::Jpeg;
  int jpeg_quality = 90;  ///< 1..100
  int png_level = 1;      ///< zlib level 0..9: 1 is fast and already small
};

/// The image settings in CodecOptions: "image_format" (jpeg|png|raw), "jpeg_quality" (1..100),
/// "png_level" (0..9); absent keys keep the defaults above. A bad value is a CodecError
/// naming the key.
ImageEncodeOptions image_options(const CodecOptions& options);
/// The CodecOptions that give `o` (what the recorder and live view pass to the registry).
CodecOptions codec_options(const ImageEncodeOptions& o);

/// The schema a format is written with: "foxglove.CompressedImage" or "foxglove.RawImage".
const char* image_schema_name(ImageFormat f);

/// Throws CodecError for pixels the format cannot hold (float as JPEG, an empty image, ...).
nlohmann::json image_to_json(const Image& img, int64_t stamp_ns, const ImageEncodeOptions& o);
/// Reads either schema (told apart by its fields).
Image image_from_json(const nlohmann::json& j);

/// Depth is always foxglove.RawImage "32FC1": metres, bit-exact.
nlohmann::json depth_to_json(const DepthImage& depth, int64_t stamp_ns);
DepthImage depth_from_json(const nlohmann::json& j);

}  // namespace tether::msgs

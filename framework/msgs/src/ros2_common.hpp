// Pieces every ROS 2 codec of the framework shares: std_msgs/Header, the common geometry
// types, and the glue that turns a pair of write/read functions into a Ros2Codec.
#pragma once

#include <fmt/format.h>

#include <memory>
#include <string>
#include <utility>

#include <tether/message_registry.hpp>

#include "tether/cdr.hpp"
#include "ros2_definitions.hpp"

namespace tether::ros2 {

/// header.stamp (int32 sec, uint32 nanosec) and header.frame_id. A stamp whose seconds do not
/// fit an int32 (before 1901-12-13 or after 2038-01-19 as wall time) is a CodecError.
void write_header(cdr::Writer& w, int64_t stamp_ns, const std::string& frame_id);
/// The stamp in ns and the frame, into `h`.
void read_header(cdr::Reader& r, Ros2Header& h);
/// builtin_interfaces/Time alone (inside the header).
void write_time(cdr::Writer& w, int64_t stamp_ns);
int64_t read_time(cdr::Reader& r, const char* field_sec, const char* field_nanosec);

/// geometry_msgs/Pose: position (x, y, z), orientation (0, 0, qz, qw), a rotation about z.
void write_pose(cdr::Writer& w, double x, double y, double z, double qz, double qw);
struct Pose {
  double x = 0, y = 0, z = 0;
  double qx = 0, qy = 0, qz = 0, qw = 1;
};
Pose read_pose(cdr::Reader& r, const std::string& field);
/// Yaw of a quaternion (rotation about z), rad in (-pi, pi].
double yaw_of(const Pose& p);
/// 36 zeros: a float64[36] covariance tether does not know.
void write_zero_covariance(cdr::Writer& w);
void skip_covariance(cdr::Reader& r, const char* field);

/// A Ros2Codec of tether type T for `ros_type`. `write(w, m, header, options)` writes the
/// fields after the encapsulation header, and returns false when nothing is to be sent (the
/// codec's encode then returns an empty string); `read(r, header)` reads them and returns T.
/// Either may be nullptr (a form that is only read or only written).
template <class T, class Write, class Read>
Ros2Codec make_codec(const char* ros_type, Write write, Read read) {
  Ros2Codec c;
  c.ros_type = ros_type;
  c.definition = full_definition(ros_type);
  if constexpr (!std::is_same_v<Write, std::nullptr_t>) {
    c.encode = [write, ros_type](const Packet& p, const Ros2Header& h,
                                 const CodecOptions& o) -> std::string {
      const auto m = p.as<T>();
      if (!m) throw CodecError(fmt::format("{}: cannot encode an empty packet", ros_type));
      cdr::Writer w;
      if (!write(w, *m, h, o)) return {};
      return w.take();
    };
  }
  if constexpr (!std::is_same_v<Read, std::nullptr_t>) {
    c.decode = [read, ros_type](std::string_view sample, Ros2Header* header) -> Packet {
      cdr::Reader r(sample, ros_type);
      Ros2Header h;
      auto m = std::make_shared<const T>(read(r, h));
      const int64_t stamp = h.stamp_ns;
      if (header) *header = std::move(h);
      return Packet::of(std::move(m), stamp);
    };
  }
  return c;
}

/// The frame for header.frame_id: `mine` (a message's own frame, which its coordinates are
/// in) when set, else the publisher's.
inline const std::string& frame_or(const std::string& mine, const Ros2Header& h) {
  return mine.empty() ? h.frame_id : mine;
}

void register_images(MessageRegistry& registry);
void register_motion(MessageRegistry& registry);
void register_detection(MessageRegistry& registry);
void register_tether_msgs(MessageRegistry& registry);

}  // namespace tether::ros2

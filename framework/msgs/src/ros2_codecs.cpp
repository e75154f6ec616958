// The ROS 2 forms of the framework's message types (docs/ros2.md has the mapping table), and
// the pieces their codecs share. Each family registers itself in its own file: ros2_images.cpp
// (Image, DepthImage, CameraInfo), ros2_motion.cpp (VelocityCommand, OdometryPose, Path2D,
// PanTiltCommand), ros2_detection.cpp (Target) and ros2_tether_msgs.cpp (tether_msgs/msg/...).
#include <cmath>
#include <limits>

#include "ros2_common.hpp"
#include "tether/framework_messages.hpp"

namespace tether {

void register_framework_ros2(MessageRegistry& registry) {
  ros2::register_images(registry);
  ros2::register_motion(registry);
  ros2::register_detection(registry);
  ros2::register_tether_msgs(registry);
}

namespace ros2 {

void write_time(cdr::Writer& w, int64_t stamp_ns) {
  // Floor division, so that a negative stamp has 0 <= nanosec < 1e9 as ROS requires.
  int64_t sec = stamp_ns / 1000000000;
  int64_t nsec = stamp_ns % 1000000000;
  if (nsec < 0) {
    nsec += 1000000000;
    --sec;
  }
  if (sec < std::numeric_limits<int32_t>::min() || sec > std::numeric_limits<int32_t>::max())
    throw CodecError(fmt::format(
        "stamp {} ns does not fit header.stamp: its {} s are outside int32 seconds "
        "(-2147483648..2147483647, 1901-12-13..2038-01-19 as wall time)",
        stamp_ns, sec));
  w.i32(static_cast<int32_t>(sec));
  w.u32(static_cast<uint32_t>(nsec));
}

int64_t read_time(cdr::Reader& r, const char* field_sec, const char* field_nanosec) {
  const int64_t sec = r.i32(field_sec);
  const int64_t nsec = r.u32(field_nanosec);
  // nanosec should be below 1e9; a larger one still means sec*1e9 + nanosec, which fits.
  return sec * 1000000000 + nsec;
}

void write_header(cdr::Writer& w, int64_t stamp_ns, const std::string& frame_id) {
  write_time(w, stamp_ns);
  w.string(frame_id);
}

void read_header(cdr::Reader& r, Ros2Header& h) {
  h.stamp_ns = read_time(r, "header.stamp.sec", "header.stamp.nanosec");
  h.has_stamp = true;
  h.frame_id = r.string("header.frame_id");
}

void write_pose(cdr::Writer& w, double x, double y, double z, double qz, double qw) {
  w.f64(x);
  w.f64(y);
  w.f64(z);
  w.f64(0);
  w.f64(0);
  w.f64(qz);
  w.f64(qw);
}

Pose read_pose(cdr::Reader& r, const std::string& field) {
  const std::string pos = field + ".position", ori = field + ".orientation";
  Pose p;
  p.x = r.f64((pos + ".x").c_str());
  p.y = r.f64((pos + ".y").c_str());
  p.z = r.f64((pos + ".z").c_str());
  p.qx = r.f64((ori + ".x").c_str());
  p.qy = r.f64((ori + ".y").c_str());
  p.qz = r.f64((ori + ".z").c_str());
  p.qw = r.f64((ori + ".w").c_str());
  return p;
}

double yaw_of(const Pose& p) {
  return std::atan2(2.0 * (p.qw * p.qz + p.qx * p.qy), 1.0 - 2.0 * (p.qy * p.qy + p.qz * p.qz));
}

void write_zero_covariance(cdr::Writer& w) {
  for (int i = 0; i < 36; ++i) w.f64(0);
}

void skip_covariance(cdr::Reader& r, const char* field) {
  for (int i = 0; i < 36; ++i) r.f64(field);
}

}  // namespace ros2
}  // namespace tether

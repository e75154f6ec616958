// Motion: VelocityCommand as geometry_msgs/msg/Twist and TwistStamped, OdometryPose as
// nav_msgs/msg/Odometry, Path2D as nav_msgs/msg/Path, PanTiltCommand as
// sensor_msgs/msg/JointState. A planar base only has forward speed and turn rate, so the
// other components are written as 0 and ignored on read (docs/ros2.md).
#include <fmt/ranges.h>

#include <cmath>
#include <tether/types.hpp>

#include "ros2_common.hpp"

namespace tether::ros2 {

namespace {

void write_twist(cdr::Writer& w, double linear, double angular) {
  w.f64(linear);  // linear.x
  w.f64(0);
  w.f64(0);
  w.f64(0);  // angular.x
  w.f64(0);
  w.f64(angular);  // angular.z
}

VelocityCommand read_twist(cdr::Reader& r, const std::string& field) {
  const std::string f = field.empty() ? "" : field + ".";
  VelocityCommand v;
  v.linear = r.f64((f + "linear.x").c_str());
  r.f64((f + "linear.y").c_str());
  r.f64((f + "linear.z").c_str());
  r.f64((f + "angular.x").c_str());
  r.f64((f + "angular.y").c_str());
  v.angular = r.f64((f + "angular.z").c_str());
  return v;
}

std::string option(const CodecOptions& o, const char* key, const char* fallback) {
  auto it = o.find(key);
  return it == o.end() || it->second.empty() ? fallback : it->second;
}

// JointState: the index of joint `name`, or -1.
int joint_index(const std::vector<std::string>& names, const char* name) {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

}  // namespace

void register_motion(MessageRegistry& registry) {
  registry.add_ros2<VelocityCommand>(make_codec<VelocityCommand>(
      "geometry_msgs/msg/Twist",
      [](cdr::Writer& w, const VelocityCommand& m, const Ros2Header&, const CodecOptions&) {
        write_twist(w, m.linear, m.angular);
        return true;
      },
      // No header: the packet's stamp is 0 and has_stamp false, so the receiver stamps it
      // (ros2_subscriber: the DDS source timestamp, else the arrival time).
      [](cdr::Reader& r, Ros2Header&) { return read_twist(r, ""); }));
  registry.add_ros2<VelocityCommand>(make_codec<VelocityCommand>(
      "geometry_msgs/msg/TwistStamped",
      [](cdr::Writer& w, const VelocityCommand& m, const Ros2Header& h, const CodecOptions&) {
        write_header(w, h.stamp_ns, h.frame_id);
        write_twist(w, m.linear, m.angular);
        return true;
      },
      [](cdr::Reader& r, Ros2Header& h) {
        read_header(r, h);
        return read_twist(r, "twist");
      }));

  registry.add_ros2<OdometryPose>(make_codec<OdometryPose>(
      "nav_msgs/msg/Odometry",
      [](cdr::Writer& w, const OdometryPose& m, const Ros2Header& h, const CodecOptions& o) {
        write_header(w, h.stamp_ns, h.frame_id);
        w.string(option(o, "child_frame_id", "base_link"));
        write_pose(w, m.x, m.y, 0, std::sin(m.theta / 2), std::cos(m.theta / 2));
        write_zero_covariance(w);
        write_twist(w, m.linear, m.angular);
        write_zero_covariance(w);
        return true;
      },
      [](cdr::Reader& r, Ros2Header& h) {
        read_header(r, h);
        r.string("child_frame_id");
        OdometryPose m;
        const Pose p = read_pose(r, "pose.pose");
        m.x = p.x;
        m.y = p.y;
        m.theta = yaw_of(p);
        skip_covariance(r, "pose.covariance");
        const VelocityCommand v = read_twist(r, "twist.twist");
        m.linear = v.linear;
        m.angular = v.angular;
        skip_covariance(r, "twist.covariance");
        return m;
      }));

  registry.add_ros2<Path2D>(make_codec<Path2D>(
      "nav_msgs/msg/Path",
      [](cdr::Writer& w, const Path2D& m, const Ros2Header& h, const CodecOptions&) {
        // The points are in the path's own frame: it names the frame, the publisher's only
        // when the path has none.
        const std::string& frame = frame_or(m.frame_id, h);
        write_header(w, h.stamp_ns, frame);
        w.sequence_length(m.points.size());
        for (const cv::Point2d& p : m.points) {
          write_header(w, h.stamp_ns, frame);
          write_pose(w, p.x, p.y, 0, 0, 1);  // tether paths have no heading: identity
        }
        return true;
      },
      [](cdr::Reader& r, Ros2Header& h) {
        read_header(r, h);
        Path2D m;
        // A PoseStamped takes at least 8 (stamp) + 4 (frame_id length) + 56 (pose) bytes.
        const size_t n = r.sequence_length("poses", 68);
        m.points.reserve(n);
        std::string first_frame;
        for (size_t i = 0; i < n; ++i) {
          read_time(r, "poses[].header.stamp.sec", "poses[].header.stamp.nanosec");
          std::string frame = r.string("poses[].header.frame_id");
          if (i == 0) first_frame = std::move(frame);
          const Pose p = read_pose(r, "poses[].pose");
          m.points.emplace_back(p.x, p.y);
        }
        m.frame_id = !h.frame_id.empty() ? h.frame_id : first_frame;
        return m;
      }));

  registry.add_ros2<PanTiltCommand>(make_codec<PanTiltCommand>(
      "sensor_msgs/msg/JointState",
      [](cdr::Writer& w, const PanTiltCommand& m, const Ros2Header& h, const CodecOptions&) {
        write_header(w, h.stamp_ns, h.frame_id);
        w.sequence_length(2);
        w.string("pan");
        w.string("tilt");
        // Angles: position (and velocity, the speed of the move, when one is set); rates: only
        // velocity, so that a reader tells the two commands apart (JointState's rule: each
        // array is empty or has one value per name).
        const bool with_rates = m.rates || m.pan_rate != 0 || m.tilt_rate != 0;
        if (m.rates) {
          w.sequence_length(0);
        } else {
          w.sequence_length(2);
          w.f64(m.pan);
          w.f64(m.tilt);
        }
        if (with_rates) {
          w.sequence_length(2);
          w.f64(m.pan_rate);
          w.f64(m.tilt_rate);
        } else {
          w.sequence_length(0);
        }
        w.sequence_length(0);  // effort
        return true;
      },
      [](cdr::Reader& r, Ros2Header& h) {
        read_header(r, h);
        const size_t n = r.sequence_length("name", 4);
        std::vector<std::string> names;
        for (size_t i = 0; i < n; ++i) names.push_back(r.string("name[]"));
        const auto position = r.sequence<double>("position");
        const auto velocity = r.sequence<double>("velocity");
        r.sequence<double>("effort");
        const int pan = joint_index(names, "pan"), tilt = joint_index(names, "tilt");
        if (pan < 0 || tilt < 0)
          r.fail(fmt::format("JointState names {} joints without both 'pan' and 'tilt' ({})",
                             names.size(), fmt::join(names, ", ")));
        for (const auto* v : {&position, &velocity})
          if (!v->empty() && v->size() != names.size())
            r.fail(fmt::format("JointState has {} names but {} {} values: each array must be "
                               "empty or have one value per name",
                               names.size(), v->size(), v == &position ? "position" : "velocity"));
        if (position.empty() && velocity.empty())
          r.fail("JointState for pan and tilt has neither positions nor velocities");
        PanTiltCommand m;
        m.rates = position.empty();
        if (!position.empty()) {
          m.pan = position[pan];
          m.tilt = position[tilt];
        }
        if (!velocity.empty()) {
          m.pan_rate = velocity[pan];
          m.tilt_rate = velocity[tilt];
        }
        return m;
      }));
}

}  // namespace tether::ros2

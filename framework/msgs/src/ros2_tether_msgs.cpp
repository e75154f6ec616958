// tether's own types as tether_msgs/msg/* (ros2/tether_msgs, the ROS 2 package whose .msg
// texts are embedded as these definitions): FollowerState, StateEstimate, Window, GroundTruth,
// SonarScan. Every field round-trips exactly.
#include <tether/sonar_scan.hpp>
#include <tether/types.hpp>

#include "ros2_common.hpp"

namespace tether::ros2 {

void register_tether_msgs(MessageRegistry& registry) {
  registry.add_ros2<FollowerState>(make_codec<FollowerState>(
      "tether_msgs/msg/FollowerState",
      [](cdr::Writer& w, const FollowerState& m, const Ros2Header& h, const CodecOptions&) {
        write_header(w, h.stamp_ns, h.frame_id);
        w.u8(static_cast<uint8_t>(m.mode));
        w.boolean(m.target_visible);
        w.f64(m.unseen_s);
        w.boolean(m.target_known);
        w.f64(m.target_x);
        w.f64(m.target_y);
        w.i32(m.path_points);
        w.i32(m.path_index);
        w.f64(m.searched_rad);
        return true;
      },
      [](cdr::Reader& r, Ros2Header& h) {
        read_header(r, h);
        FollowerState m;
        const uint8_t mode = r.u8("mode");
        if (mode > 3)
          r.fail(fmt::format("mode {} is not one of MODE_FOLLOWING (0), MODE_REPLICATING (1), "
                             "MODE_SEARCHING (2), MODE_STOPPED (3)",
                             mode));
        m.mode = static_cast<FollowMode>(mode);
        m.target_visible = r.boolean("target_visible");
        m.unseen_s = r.f64("unseen_s");
        m.target_known = r.boolean("target_known");
        m.target_x = r.f64("target_x");
        m.target_y = r.f64("target_y");
        m.path_points = r.i32("path_points");
        m.path_index = r.i32("path_index");
        m.searched_rad = r.f64("searched_rad");
        return m;
      }));

  registry.add_ros2<StateEstimate>(make_codec<StateEstimate>(
      "tether_msgs/msg/StateEstimate",
      [](cdr::Writer& w, const StateEstimate& m, const Ros2Header& h, const CodecOptions&) {
        const auto n = m.x.size();
        if (m.P.size() != 0 && (m.P.rows() != n || m.P.cols() != n))
          throw CodecError(fmt::format("tether_msgs/msg/StateEstimate: P is {}x{} for a state "
                                       "of {}",
                                       m.P.rows(), m.P.cols(), n));
        if (!m.labels.empty() && m.labels.size() != static_cast<size_t>(n))
          throw CodecError(fmt::format("tether_msgs/msg/StateEstimate: {} labels for a state "
                                       "of {}",
                                       m.labels.size(), n));
        write_header(w, h.stamp_ns, h.frame_id);
        w.sequence_length(m.labels.size());
        for (const auto& l : m.labels) w.string(l);
        w.sequence_length(static_cast<size_t>(n));
        for (Eigen::Index i = 0; i < n; ++i) w.f64(m.x[i]);
        w.sequence_length(static_cast<size_t>(m.P.size()));
        for (Eigen::Index i = 0; i < m.P.rows(); ++i)
          for (Eigen::Index j = 0; j < m.P.cols(); ++j) w.f64(m.P(i, j));  // row-major
        w.boolean(m.predicted_only);
        return true;
      },
      [](cdr::Reader& r, Ros2Header& h) {
        read_header(r, h);
        StateEstimate m;
        const size_t nl = r.sequence_length("labels", 4);
        for (size_t i = 0; i < nl; ++i) m.labels.push_back(r.string("labels[]"));
        const auto x = r.sequence<double>("x");
        const auto p = r.sequence<double>("covariance");
        m.predicted_only = r.boolean("predicted_only");
        const size_t n = x.size();
        if (!p.empty() && p.size() != n * n)
          r.fail(fmt::format("covariance has {} values for a state of {} ({} expected)",
                             p.size(), n, n * n));
        if (nl != 0 && nl != n)
          r.fail(fmt::format("{} labels for a state of {}", nl, n));
        m.x = Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(n));
        if (!p.empty())
          m.P = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic,
                                               Eigen::RowMajor>>(
              p.data(), static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
        return m;
      }));

  registry.add_ros2<Window>(make_codec<Window>(
      "tether_msgs/msg/Window",
      [](cdr::Writer& w, const Window& m, const Ros2Header& h, const CodecOptions&) {
        write_header(w, h.stamp_ns, h.frame_id);
        w.f64(m.box.x);
        w.f64(m.box.y);
        w.f64(m.box.width);
        w.f64(m.box.height);
        w.boolean(m.full_frame);
        return true;
      },
      [](cdr::Reader& r, Ros2Header& h) {
        read_header(r, h);
        Window m;
        m.box.x = r.f64("x");
        m.box.y = r.f64("y");
        m.box.width = r.f64("width");
        m.box.height = r.f64("height");
        m.full_frame = r.boolean("full_frame");
        return m;
      }));

  registry.add_ros2<GroundTruth>(make_codec<GroundTruth>(
      "tether_msgs/msg/GroundTruth",
      [](cdr::Writer& w, const GroundTruth& m, const Ros2Header& h, const CodecOptions&) {
        write_header(w, h.stamp_ns, h.frame_id);
        w.boolean(m.present);
        w.f64(m.box.x);
        w.f64(m.box.y);
        w.f64(m.box.width);
        w.f64(m.box.height);
        w.f64(m.center.x);
        w.f64(m.center.y);
        w.f64(m.area);
        w.i32(m.frame);
        return true;
      },
      [](cdr::Reader& r, Ros2Header& h) {
        read_header(r, h);
        GroundTruth m;
        m.present = r.boolean("present");
        m.box.x = r.f64("box_x");
        m.box.y = r.f64("box_y");
        m.box.width = r.f64("box_width");
        m.box.height = r.f64("box_height");
        m.center.x = r.f64("center_x");
        m.center.y = r.f64("center_y");
        m.area = r.f64("area");
        m.frame = r.i32("frame");
        return m;
      }));

  registry.add_ros2<SonarScan>(make_codec<SonarScan>(
      "tether_msgs/msg/SonarScan",
      [](cdr::Writer& w, const SonarScan& m, const Ros2Header& h, const CodecOptions&) {
        const size_t n = m.ranges.size();
        for (size_t k : {m.x.size(), m.y.size(), m.heading.size(), m.updated.size()})
          if (k != n)
            throw CodecError(fmt::format("tether_msgs/msg/SonarScan: {} ranges but x, y, "
                                         "heading, updated have {}, {}, {}, {}",
                                         n, m.x.size(), m.y.size(), m.heading.size(),
                                         m.updated.size()));
        // The transducers' poses are in the scan's own frame.
        write_header(w, h.stamp_ns, frame_or(m.frame_id, h));
        w.sequence(m.ranges);
        w.sequence(m.x);
        w.sequence(m.y);
        w.sequence(m.heading);
        w.sequence_length(n);
        for (bool u : m.updated) w.boolean(u);
        w.f64(m.max_range);
        return true;
      },
      [](cdr::Reader& r, Ros2Header& h) {
        read_header(r, h);
        SonarScan m;
        m.ranges = r.sequence<double>("ranges");
        m.x = r.sequence<double>("x");
        m.y = r.sequence<double>("y");
        m.heading = r.sequence<double>("heading");
        const size_t nu = r.sequence_length("updated", 1);
        m.updated.resize(nu);
        for (size_t i = 0; i < nu; ++i) m.updated[i] = r.boolean("updated[]");
        m.max_range = r.f64("max_range");
        const size_t n = m.ranges.size();
        if (m.x.size() != n || m.y.size() != n || m.heading.size() != n || nu != n)
          r.fail(fmt::format("{} ranges but x, y, heading, updated have {}, {}, {}, {}: each "
                             "array has one element per transducer",
                             n, m.x.size(), m.y.size(), m.heading.size(), nu));
        m.frame_id = h.frame_id;
        return m;
      }));
}

}  // namespace tether::ros2

// Target as vision_msgs/msg/Detection2D (vision_msgs 4.x, Humble and Jazzy): the person's box
// as bbox, results[0] = {class_id "person", score = confidence, pose.position = (face centre
// x, y in px, depth in m)}, id "person". A Target that is not present is an empty results
// list, or nothing sent with the option absent: skip (docs/ros2.md).
#include <tether/types.hpp>

#include "ros2_common.hpp"

namespace tether::ros2 {

namespace {

// float64s of one ObjectHypothesisWithPose after its class_id: score, pose (7), covariance (36).
constexpr size_t kHypothesisMinBytes = 4 + 8 * (1 + 7 + 36);

bool skip_absent(const CodecOptions& o) {
  auto it = o.find("absent");
  if (it == o.end() || it->second.empty() || it->second == "empty") return false;
  if (it->second == "skip") return true;
  throw CodecError("vision_msgs/msg/Detection2D: option absent: '" + it->second +
                   "' is not empty or skip");
}

}  // namespace

void register_detection(MessageRegistry& registry) {
  registry.add_ros2<Target>(make_codec<Target>(
      "vision_msgs/msg/Detection2D",
      [](cdr::Writer& w, const Target& m, const Ros2Header& h, const CodecOptions& o) {
        if (!m.present && skip_absent(o)) return false;
        write_header(w, h.stamp_ns, h.frame_id);
        w.sequence_length(m.present ? 1 : 0);
        if (m.present) {
          w.string("person");           // hypothesis.class_id
          w.f64(m.confidence);          // hypothesis.score
          write_pose(w, m.center.x, m.center.y, m.depth_m, 0, 1);
          write_zero_covariance(w);
        }
        w.f64(m.box.x + m.box.width / 2);  // bbox.center.position.x
        w.f64(m.box.y + m.box.height / 2);
        w.f64(0);  // bbox.center.theta
        w.f64(m.box.width);
        w.f64(m.box.height);
        w.string("person");  // id
        return true;
      },
      [](cdr::Reader& r, Ros2Header& h) {
        read_header(r, h);
        const size_t n = r.sequence_length("results", kHypothesisMinBytes);
        // The person hypothesis (a detector of many classes sends one per class), else the first.
        bool found = false, person = false;
        double score = 0;
        Pose pose;
        for (size_t i = 0; i < n; ++i) {
          const std::string cls = r.string("results[].hypothesis.class_id");
          const double s = r.f64("results[].hypothesis.score");
          const Pose p = read_pose(r, "results[].pose.pose");
          skip_covariance(r, "results[].pose.covariance");
          if (!found || (!person && cls == "person")) {
            found = true;
            person = cls == "person";
            score = s;
            pose = p;
          }
        }
        const double cx = r.f64("bbox.center.position.x"), cy = r.f64("bbox.center.position.y");
        r.f64("bbox.center.theta");
        const double sx = r.f64("bbox.size_x"), sy = r.f64("bbox.size_y");
        r.string("id");
        Target t;
        t.present = found;
        t.confidence = score;
        t.box = cv::Rect2d(cx - sx / 2, cy - sy / 2, sx, sy);
        // A detector that fills no pose leaves it at 0: the face centre is then the box's.
        const bool has_pose = pose.x != 0 || pose.y != 0;
        t.center = has_pose ? cv::Point2d(pose.x, pose.y) : cv::Point2d(cx, cy);
        t.depth_m = pose.z;
        return t;
      }));
}

}  // namespace tether::ros2

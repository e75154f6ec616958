// Pure pursuit along a stored polyline (path replication): the robot steers on the arc
// through a point `lookahead` ahead along the path, and stops at the path's last point.
#pragma once

#include <opencv2/core/types.hpp>
#include <tether/types.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace tether::control {

struct PurePursuitConfig {
  double lookahead = 0.4;      ///< m along the path
  double speed = 0.5;          ///< cruise speed, m/s
  double arrive_radius = 0.1;  ///< within this of the last point: arrived, m
  double slow_radius = 0.6;    ///< the speed falls off linearly inside this of the end, m
  double min_speed = 0.1;      ///< m/s, floor of the fall-off so the end is reached
  double turn_in_place = 1.0;  ///< heading error beyond which it turns on the spot, rad
  double turn_rate = 0.8;      ///< rad/s when turning on the spot

  /// Throws std::invalid_argument naming `who`, the field and its value when not positive.
  void validate(const std::string& who) const;
};

class PurePursuit {
 public:
  explicit PurePursuit(const PurePursuitConfig& c = {});
  /// A new path (oldest point first); driving starts at the point nearest to `from`.
  void set_path(std::vector<cv::Point2d> path, const OdometryPose& from);

  struct Step {
    double linear = 0, angular = 0;  ///< before the base's speed/acceleration limits
    bool arrived = false;
    double distance_to_end = 0;
  };
  Step step(const OdometryPose& pose);

  const std::vector<cv::Point2d>& path() const { return path_; }
  std::size_t segment() const { return segment_; }

 private:
  /// Nearest point of segment i to p, as the parameter t in [0, 1].
  double project(std::size_t i, const cv::Point2d& p) const;

  PurePursuitConfig c_;
  std::vector<cv::Point2d> path_;
  std::size_t segment_ = 0;  ///< never decreases: progress along the path
};

}  // namespace tether::control

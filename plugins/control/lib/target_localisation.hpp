// The followed person's position in the odometry frame, from its depth, its image column and
// the camera's focal length (paper Sec. IV, Fig. 4a), and the recent history of positions
// that path replication drives along.
//
// Frames (REP 103): the odometry frame and the robot frame are x forward, y left, z up;
// theta > 0 turns left. Image columns grow to the right, so a target right of the principal
// point (x > cx) has bearing b = atan((x - cx) / fx) > 0 and lies at negative y in the robot
// frame.
#pragma once

#include <opencv2/core/types.hpp>
#include <tether/types.hpp>

#include <cstddef>
#include <deque>

namespace tether::control {

/// What the depth of a target measures.
enum class DepthKind {
  OpticalAxis,  ///< Z along the optical axis (stereo depth maps): point (Z, -Z tan b)
  Range,        ///< distance along the ray: point (d cos b, -d sin b)
};

/// A forward-looking pinhole camera on the base.
struct CameraModel {
  double fx = 0;         ///< focal length, px
  double cx = 0;         ///< principal point column, px
  double forward_m = 0;  ///< camera position ahead of the base's origin, m
  DepthKind depth = DepthKind::OpticalAxis;
};

/// b = atan((x - cx) / fx), > 0 right of the principal point. Throws std::invalid_argument
/// when fx is not a positive number.
double bearing(double column_px, const CameraModel& cam);

/// The target in the robot frame (x forward, y left), m.
cv::Point2d target_in_robot(double depth_m, double column_px, const CameraModel& cam);

/// point = pose + R(theta) * target_in_robot: the target in the odometry frame.
cv::Point2d target_in_world(const OdometryPose& robot, double depth_m, double column_px,
                            const CameraModel& cam);

/// The last `capacity` target positions (paper: p = 100), oldest first. A position closer than
/// `min_spacing` to the newest one stored is not added (a person standing still does not
/// shorten the path that replication has to drive).
class TargetHistory {
 public:
  explicit TargetHistory(std::size_t capacity = 100, double min_spacing_m = 0);
  /// False when the point was too close to the last one and not stored.
  bool add(const cv::Point2d& p);
  void clear() { points_.clear(); }
  const std::deque<cv::Point2d>& points() const { return points_; }
  std::size_t capacity() const { return capacity_; }

 private:
  std::size_t capacity_;
  double min_spacing_;
  std::deque<cv::Point2d> points_;
};

}  // namespace tether::control

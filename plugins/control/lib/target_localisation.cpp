#include "target_localisation.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tether::control {

double bearing(double column_px, const CameraModel& cam) {
  if (!(cam.fx > 0) || !std::isfinite(cam.fx))
    throw std::invalid_argument("camera focal length fx must be > 0 px, got " +
                                std::to_string(cam.fx));
  return std::atan((column_px - cam.cx) / cam.fx);
}

cv::Point2d target_in_robot(double depth_m, double column_px, const CameraModel& cam) {
  const double b = bearing(column_px, cam);
  if (cam.depth == DepthKind::OpticalAxis) return {cam.forward_m + depth_m, -depth_m * std::tan(b)};
  return {cam.forward_m + depth_m * std::cos(b), -depth_m * std::sin(b)};
}

cv::Point2d target_in_world(const OdometryPose& robot, double depth_m, double column_px,
                            const CameraModel& cam) {
  const cv::Point2d r = target_in_robot(depth_m, column_px, cam);
  const double c = std::cos(robot.theta), s = std::sin(robot.theta);
  return {robot.x + c * r.x - s * r.y, robot.y + s * r.x + c * r.y};
}

TargetHistory::TargetHistory(std::size_t capacity, double min_spacing_m)
    : capacity_(capacity), min_spacing_(min_spacing_m) {
  if (capacity == 0) throw std::invalid_argument("target history needs a capacity >= 1");
}

bool TargetHistory::add(const cv::Point2d& p) {
  if (!points_.empty() && cv::norm(p - points_.back()) < min_spacing_) return false;
  points_.push_back(p);
  while (points_.size() > capacity_) points_.pop_front();
  return true;
}

}  // namespace tether::control

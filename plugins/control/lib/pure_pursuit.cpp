#include "pure_pursuit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace tether::control {

void PurePursuitConfig::validate(const std::string& who) const {
  const std::pair<const char*, double> positive[] = {
      {"lookahead", lookahead},     {"speed", speed},         {"arrive_radius", arrive_radius},
      {"slow_radius", slow_radius}, {"min_speed", min_speed}, {"turn_in_place", turn_in_place},
      {"turn_rate", turn_rate}};
  for (const auto& [name, v] : positive)
    if (!(v > 0) || !std::isfinite(v))
      throw std::invalid_argument(who + ": path '" + name + "' must be a positive number, got " +
                                  std::to_string(v));
}

PurePursuit::PurePursuit(const PurePursuitConfig& c) : c_(c) { c.validate("PurePursuit"); }

double PurePursuit::project(std::size_t i, const cv::Point2d& p) const {
  const cv::Point2d a = path_[i], d = path_[i + 1] - path_[i];
  const double len2 = d.dot(d);
  return len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
}

void PurePursuit::set_path(std::vector<cv::Point2d> path, const OdometryPose& from) {
  path_ = std::move(path);
  segment_ = 0;
  if (path_.size() < 2) return;
  const cv::Point2d p(from.x, from.y);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < path_.size(); ++i) {
    const cv::Point2d q = path_[i] + project(i, p) * (path_[i + 1] - path_[i]);
    if (const double d = cv::norm(p - q); d < best) best = d, segment_ = i;
  }
}

PurePursuit::Step PurePursuit::step(const OdometryPose& pose) {
  Step s;
  if (path_.empty()) {
    s.arrived = true;
    return s;
  }
  const cv::Point2d p(pose.x, pose.y);
  s.distance_to_end = cv::norm(path_.back() - p);
  if (s.distance_to_end < c_.arrive_radius) {
    s.arrived = true;
    return s;
  }
  cv::Point2d goal = path_.back();
  if (path_.size() >= 2) {
    // Advance while a later segment is nearer (a few ahead: the path may cross itself).
    auto dist = [&](std::size_t i) {
      return cv::norm(p - (path_[i] + project(i, p) * (path_[i + 1] - path_[i])));
    };
    const std::size_t last = path_.size() - 2;
    for (std::size_t i = segment_ + 1; i <= std::min(last, segment_ + 5); ++i)
      if (dist(i) <= dist(segment_)) segment_ = i;
    // The look-ahead point: `lookahead` along the path from the projection.
    double t = project(segment_, p);
    cv::Point2d at = path_[segment_] + t * (path_[segment_ + 1] - path_[segment_]);
    double left = c_.lookahead;
    std::size_t i = segment_;
    goal = path_.back();
    while (i + 1 < path_.size()) {
      const double seg = cv::norm(path_[i + 1] - at);
      if (seg >= left) {
        goal = at + (path_[i + 1] - at) * (left / seg);
        break;
      }
      left -= seg;
      at = path_[++i];
    }
  }
  // The goal in the robot frame.
  const double c = std::cos(pose.theta), sn = std::sin(pose.theta);
  const cv::Point2d d = goal - p;
  const double gx = c * d.x + sn * d.y, gy = -sn * d.x + c * d.y;
  const double alpha = std::atan2(gy, gx), L = std::hypot(gx, gy);
  if (std::abs(alpha) > c_.turn_in_place) {
    s.angular = std::copysign(c_.turn_rate, alpha);
    return s;
  }
  const double v = c_.speed * std::clamp(s.distance_to_end / c_.slow_radius,
                                         std::min(1.0, c_.min_speed / c_.speed), 1.0);
  s.linear = v;
  s.angular = v * 2 * std::sin(alpha) / std::max(L, 1e-6);  // curvature of the arc to the goal
  return s;
}

}  // namespace tether::control

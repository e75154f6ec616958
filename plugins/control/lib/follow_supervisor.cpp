#include "follow_supervisor.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "odometry.hpp"

namespace tether::control {

void SupervisorConfig::validate(const std::string& who) const {
  const std::pair<const char*, double> positive[] = {{"lost_timeout", lost_timeout_s},
                                                     {"search_angle", search_angle},
                                                     {"search_rate", search_rate},
                                                     {"search_timeout", search_timeout_s}};
  for (const auto& [name, v] : positive)
    if (!(v > 0) || !std::isfinite(v))
      throw std::invalid_argument(who + ": '" + name + "' must be a positive number, got " +
                                  std::to_string(v));
  if (history == 0) throw std::invalid_argument(who + ": 'history' must be >= 1");
  if (!(min_spacing_m >= 0) || !std::isfinite(min_spacing_m))
    throw std::invalid_argument(who + ": 'min_spacing' must be >= 0, got " +
                                std::to_string(min_spacing_m));
}

FollowSupervisor::FollowSupervisor(const SupervisorConfig& s, const PiFollowConfig& f,
                                   const PurePursuitConfig& p)
    : s_(s), law_(f), pursuit_(p), history_(s.history, s.min_spacing_m) {
  s.validate("FollowSupervisor");
}

Path2D FollowSupervisor::path() const {
  Path2D out;
  if (state_.mode == FollowMode::Replicating)
    out.points = pursuit_.path();
  else
    out.points.assign(history_.points().begin(), history_.points().end());
  return out;
}

void FollowSupervisor::start_replicating(const OdometryPose* pose) {
  pursuit_.set_path({history_.points().begin(), history_.points().end()}, *pose);
  state_.mode = FollowMode::Replicating;
}

void FollowSupervisor::start_searching(double now_s, const OdometryPose* pose) {
  // Turn the way the person's path turned: who went round a left corner keeps going left.
  const auto& p = history_.points();
  search_dir_ = 1;
  if (p.size() >= 3) {
    const cv::Point2d a = p[1] - p[0], b = p.back() - p[p.size() - 2];
    const double turn = wrap_angle(std::atan2(b.y, b.x) - std::atan2(a.y, a.x));
    if (turn < 0) search_dir_ = -1;
  }
  search_start_s_ = now_s;
  search_theta_.reset();
  if (pose) search_theta_ = pose->theta;
  state_.searched_rad = 0;
  state_.mode = FollowMode::Searching;
}

VelocityCommand FollowSupervisor::step(double now_s, const Observation& o, const OdometryPose* pose,
                                       const CameraModel& cam, double T) {
  if (pose && !(std::isfinite(pose->x) && std::isfinite(pose->y) && std::isfinite(pose->theta)))
    throw std::invalid_argument("odometry pose is not finite (x " + std::to_string(pose->x) +
                                ", y " + std::to_string(pose->y) + ", theta " +
                                std::to_string(pose->theta) + "): check the base driver");
  state_.target_visible = o.present;
  state_.path_points = static_cast<int>(history_.points().size());

  if (o.present && (state_.mode != FollowMode::Stopped || s_.restart_on_sight)) {
    seen_ever_ = true;
    last_seen_s_ = now_s;
    state_.unseen_s = 0;
    const bool depth_known = std::isfinite(o.depth_m) && o.depth_m > 0;
    if (pose && depth_known) {
      const cv::Point2d w = target_in_world(*pose, o.depth_m, o.column_px, cam);
      history_.add(w);
      state_.target_known = true;
      state_.target_x = w.x, state_.target_y = w.y;
      state_.path_points = static_cast<int>(history_.points().size());
    }
    state_.mode = FollowMode::Following;
    state_.path_index = 0;
    state_.searched_rad = 0;
    return law_.follow(o.depth_m, o.column_px, cam.cx, T);
  }

  state_.unseen_s = seen_ever_ ? now_s - last_seen_s_ : 0;
  if (state_.mode == FollowMode::Following) {
    if (!seen_ever_ || state_.unseen_s < s_.lost_timeout_s) return law_.stop(T);
    if (pose && !history_.points().empty())
      start_replicating(pose);
    else
      start_searching(now_s, pose);
  }
  if (state_.mode == FollowMode::Replicating && !pose) start_searching(now_s, pose);
  if (state_.mode == FollowMode::Replicating) {
    const PurePursuit::Step st = pursuit_.step(*pose);  // replicating implies a pose
    state_.path_index = static_cast<int>(pursuit_.segment());
    state_.path_points = static_cast<int>(pursuit_.path().size());
    if (!st.arrived) return law_.drive(st.linear, st.angular, T);
    start_searching(now_s, pose);
  }
  if (state_.mode == FollowMode::Searching) {
    if (pose && search_theta_) {
      state_.searched_rad += std::abs(wrap_angle(pose->theta - *search_theta_));
      search_theta_ = pose->theta;
    } else {
      state_.searched_rad += std::abs(law_.last().angular) * T;  // no odometry: commanded
    }
    if (state_.searched_rad < s_.search_angle && now_s - search_start_s_ < s_.search_timeout_s)
      return law_.drive(0, search_dir_ * s_.search_rate, T);
    state_.mode = FollowMode::Stopped;
  }
  return law_.stop(T);
}

}  // namespace tether::control

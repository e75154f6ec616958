#include "pi_follow_law.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tether::control {

void PiFollowConfig::validate(const std::string& who) const {
  const std::pair<const char*, double> values[] = {
      {"kp_distance", kp_distance}, {"ki_distance", ki_distance},
      {"kp_column", kp_column},     {"ki_column", ki_column},
      {"distance", distance},       {"deadband_m", deadband_m},
      {"deadband_px", deadband_px}, {"max_linear", max_linear},
      {"max_reverse", max_reverse}, {"max_linear_accel", max_linear_accel},
      {"max_angular", max_angular}, {"max_angular_accel", max_angular_accel}};
  for (const auto& [name, v] : values) {
    if (!std::isfinite(v))
      throw std::invalid_argument(who + ": '" + name + "' must be finite, got " +
                                  std::to_string(v));
  }
  const std::pair<const char*, double> non_negative[] = {
      {"distance", distance},       {"deadband_m", deadband_m},
      {"deadband_px", deadband_px}, {"max_linear", max_linear},
      {"max_reverse", max_reverse}, {"max_linear_accel", max_linear_accel},
      {"max_angular", max_angular}, {"max_angular_accel", max_angular_accel}};
  for (const auto& [name, v] : non_negative)
    if (v < 0)
      throw std::invalid_argument(who + ": '" + name + "' must be >= 0, got " + std::to_string(v));
}

void PiFollowLaw::configure(const PiFollowConfig& c) {
  c.validate("PiFollowLaw");
  c_ = c;
  distance_.set_gains(c.kp_distance, c.ki_distance, std::max(c.max_linear, c.max_reverse));
  distance_.set_output_limits(-c.max_reverse, c.max_linear);
  column_.set_gains(c.kp_column, c.ki_column, c.max_angular);
  column_.set_output_limits(-c.max_angular, c.max_angular);
  linear_.set_limits({c.max_linear, -c.max_reverse, c.max_linear_accel});
  angular_.set_limits({c.max_angular, -c.max_angular, c.max_angular_accel});
}

VelocityCommand PiFollowLaw::follow(double depth_m, double column_px, double xmid_px, double T) {
  double v = 0;  // unknown depth: no forward motion, integral held (no update)
  if (std::isfinite(depth_m) && depth_m > 0) {
    double e = depth_m - c_.distance;  // eq. 2
    if (std::abs(e) < c_.deadband_m) e = 0;
    v = distance_.update(e, T);
  }
  double w = 0;
  if (std::isfinite(column_px) && std::isfinite(xmid_px)) {
    double e = xmid_px - column_px;  // eq. 3, REP 103 sign: right of centre turns right
    if (std::abs(e) < c_.deadband_px) e = 0;
    w = column_.update(e, T);
  }
  return {linear_.apply(v, T), angular_.apply(w, T)};
}

VelocityCommand PiFollowLaw::stop(double T) { return drive(0, 0, T); }

VelocityCommand PiFollowLaw::drive(double linear, double angular, double T) {
  distance_.reset();
  column_.reset();
  return {linear_.apply(linear, T), angular_.apply(angular, T)};
}

}  // namespace tether::control

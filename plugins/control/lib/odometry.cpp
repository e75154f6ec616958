#include "odometry.hpp"

#include <cmath>

namespace tether::control {

double wrap_angle(double a) {
  a = std::remainder(a, 2 * M_PI);  // [-pi, pi]
  return a <= -M_PI ? a + 2 * M_PI : a;
}

OdometryPose integrate_unicycle(const OdometryPose& p, double v, double w, double T) {
  OdometryPose q = p;
  const double dtheta = w * T;
  if (std::abs(dtheta) < 1e-9) {
    // Straight line, with the first-order arc correction (the exact formula divides by ~0).
    const double heading = p.theta + dtheta / 2;
    q.x += v * T * std::cos(heading);
    q.y += v * T * std::sin(heading);
  } else {
    const double r = v / w;  // signed turn radius
    q.x += r * (std::sin(p.theta + dtheta) - std::sin(p.theta));
    q.y -= r * (std::cos(p.theta + dtheta) - std::cos(p.theta));
  }
  q.theta = wrap_angle(p.theta + dtheta);
  q.linear = v;
  q.angular = w;
  return q;
}

}  // namespace tether::control

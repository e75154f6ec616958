// Wheel-odometry dead reckoning for a differential-drive (unicycle) base, for drivers and
// simulators that give velocities but no pose.
#pragma once

#include <tether/types.hpp>

namespace tether::control {

/// The angle in (-pi, pi].
double wrap_angle(double a);

/// The pose after driving at forward speed v (m/s) and turn rate w (rad/s, > 0 left) for T
/// seconds from `p`: the exact arc of the unicycle x' = v cos(theta), y' = v sin(theta),
/// theta' = w (a straight line when w = 0). The result's linear/angular are v and w.
OdometryPose integrate_unicycle(const OdometryPose& p, double v, double w, double T);

}  // namespace tether::control

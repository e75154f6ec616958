// The simulated robot: a unicycle base whose turn rate and speed respond to VelocityCommand
// as first-order-plus-dead-time plants (Pioneer 3-DX limits), wheel odometry with seeded
// error, and a pan/tilt head whose angles respond to rate commands as integrator-plus-dead-time
// plants (Sony EVI-D31 speed and range).
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "plant.hpp"

namespace tether::sim {

struct BaseParams {
  PlantParams rotation{1.0, 0.25, 0.10};  ///< angular rate response
  PlantParams speed{1.0, 0.40, 0.15};     ///< forward speed response
  double max_speed = 1.2;                 ///< m/s (Pioneer 3-DX: 1.2)
  double max_accel = 1.0;                 ///< m/s^2
  double max_turn_rate = 300 * M_PI / 180;   ///< rad/s (300 deg/s)
  double max_turn_accel = 300 * M_PI / 180;  ///< rad/s^2
};

/// Wheel odometry error: odometry integrates v (1 + scale) + n_v and w (1 + scale) + drift + n_w
/// while the base moves (nothing while it stands still).
struct OdometryError {
  double scale = 0;          ///< relative error of the wheel radius (0.02: 2% long)
  double heading_drift = 0;  ///< rad/s bias of the measured turn rate
  double noise_linear = 0;   ///< m/s std of the measured speed, drawn per frame
  double noise_angular = 0;  ///< rad/s std of the measured turn rate, drawn per frame
  uint64_t seed = 1;
};

struct Pose2 {
  double x = 0, y = 0, theta = 0;
};

class Base {
 public:
  Base(const BaseParams& p, const OdometryError& e, Pose2 start, double t0 = 0);
  void command(double t, double linear, double angular);
  /// Advances the true pose and the odometry to time t (steps of at most max_step).
  void advance(double t, double max_step = 1e-3);

  const Pose2& pose() const { return pose_; }  ///< true pose, world frame
  /// Moves the true pose where the world puts it (pushed back from a wall); the wheels, and
  /// so the odometry, do not notice.
  void place(double x, double y) { pose_.x = x, pose_.y = y; }
  void place(const Pose2& p) { pose_ = p; }
  bool moving() const { return std::abs(linear()) > 1e-4 || std::abs(angular()) > 1e-4; }
  double linear() const { return speed_.y(); }
  double angular() const { return rotation_.y(); }
  /// Odometry: pose in its own frame (starts at 0, 0, 0) and the measured velocities.
  const Pose2& odom() const { return odom_; }
  double odom_linear() const { return moving() ? linear() * (1 + e_.scale) + n_v_ : 0; }
  double odom_angular() const {
    return moving() ? angular() * (1 + e_.scale) + e_.heading_drift + n_w_ : 0;
  }
  double time() const { return now_; }

 private:
  Plant rotation_, speed_;
  OdometryError e_;
  Pose2 pose_, odom_;
  double now_;
  std::mt19937_64 rng_;
  double n_v_ = 0, n_w_ = 0;
  double next_noise_t_;
};

struct HeadParams {
  PlantParams pan{1.0, 0.10, 0.12};
  PlantParams tilt{1.0, 0.10, 0.12};
  double max_pan_rate = 80 * M_PI / 180;  ///< rad/s (EVI-D31: 80 deg/s)
  double max_tilt_rate = 50 * M_PI / 180; ///< rad/s (EVI-D31: 50 deg/s)
  double pan_range = 100 * M_PI / 180;    ///< +-rad (EVI-D31: +-100 deg)
  double tilt_range = 25 * M_PI / 180;    ///< +-rad (EVI-D31: +-25 deg)
  double position_gain = 4.0;     ///< 1/s: the head's own loop on absolute angle commands
  double resolution = 100 * M_PI / 180 / 880;  ///< rad per reported step (EVI-D31: 100 deg / 0x370); 0: exact
};

class Head {
 public:
  explicit Head(const HeadParams& p, double t0 = 0);
  /// rates: pan/tilt are rates (rad/s); else target angles (rad).
  void command(double t, double pan, double tilt, bool rates);
  void advance(double t, double max_step = 1e-3);
  double pan() const { return pan_.y(); }   ///< true angle, rad, > 0 left
  double tilt() const { return tilt_.y(); }  ///< true angle, rad, > 0 up
  double pan_rate() const { return pan_.w(); }
  double tilt_rate() const { return tilt_.w(); }
  /// What the head reports: angles in its position steps.
  double measured_pan() const { return quantise(pan()); }
  double measured_tilt() const { return quantise(tilt()); }

 private:
  double quantise(double a) const;
  HeadParams p_;
  Plant pan_, tilt_;
};

}  // namespace tether::sim

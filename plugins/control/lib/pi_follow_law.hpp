// The stereo follower's PI following (paper eq. 2-3) on the target's depth and image column,
// with deadbands, anti-windup and the speed/acceleration limits of control_laws.hpp.
#pragma once

#include <tether/types.hpp>

#include <string>

#include "control_laws.hpp"

namespace tether::control {

/// Gains, reference and limits of PiFollowLaw.
struct PiFollowConfig {
  double kp_distance = 0.6;        ///< Kp, (m/s)/m
  double ki_distance = 0.05;       ///< Ki, (m/s)/(m s)
  double kp_column = 0.003;        ///< Kp', (rad/s)/px
  double ki_column = 0.0005;       ///< Ki', (rad/s)/(px s)
  double distance = 1.0;           ///< D, m
  double deadband_m = 0.05;        ///< |d - D| below this: no forward correction
  double deadband_px = 10;         ///< |x - Xmid| below this: no turn
  double max_linear = 1.0;         ///< m/s (the paper runs up to 1.0 m/s)
  double max_reverse = 0.0;        ///< m/s backwards (0: never reverse)
  double max_linear_accel = 0.8;   ///< m/s^2
  double max_angular = 1.2;        ///< rad/s
  double max_angular_accel = 3.0;  ///< rad/s^2

  /// Throws std::invalid_argument naming `who` and the value for a negative limit or
  /// distance, or a value that is not finite.
  void validate(const std::string& who) const;
};

/// v = Kp (d - D) + Ki int (d - D) dt                                             (eq. 2)
/// w = Kp' (Xmid - x) + Ki' int (Xmid - x) dt                                     (eq. 3)
/// Eq. 3 with its error sign turned to REP 103: a target right of Xmid (x > Xmid) gives
/// w < 0, a right turn, for positive gains. Each loop integrates conditionally (held while its
/// output saturates at the speed limit) and its integral is bounded by that limit; the output
/// then passes the speed and acceleration limits.
class PiFollowLaw {
 public:
  explicit PiFollowLaw(const PiFollowConfig& c = {}) { configure(c); }
  /// New gains and limits from the next command on; integrals and last command kept.
  void configure(const PiFollowConfig& c);
  const PiFollowConfig& config() const { return c_; }

  /// One period T (s) of following a target at depth `depth_m` (not finite or <= 0: unknown:
  /// no forward motion, the distance integral held) and column `column_px`.
  VelocityCommand follow(double depth_m, double column_px, double xmid_px, double T);
  /// Target absent: both speeds ramp to zero within the acceleration limits; integrals reset.
  VelocityCommand stop(double T);
  /// Velocities of another mode (path replication, search) through the same limits, so that
  /// switching modes never jumps; integrals reset.
  VelocityCommand drive(double linear, double angular, double T);

  const PiController& distance_loop() const { return distance_; }
  const PiController& column_loop() const { return column_; }
  VelocityCommand last() const { return {linear_.last(), angular_.last()}; }

 private:
  PiFollowConfig c_;
  PiController distance_, column_;
  SlewLimiter linear_, angular_;
};

}  // namespace tether::control

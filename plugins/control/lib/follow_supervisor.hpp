// The stereo follower's behaviour (paper Sec. IV): PI following while the target is seen,
// replication of the target's recent path once it has been unseen for `lost_timeout_s`, a
// turn on the spot at the path's end, and a stop when that finds nothing. One object owns
// every mode, so one set of speed/acceleration limits shapes the command across switches.
#pragma once

#include <tether/types.hpp>

#include <cstddef>
#include <optional>
#include <string>

#include "pi_follow_law.hpp"
#include "pure_pursuit.hpp"
#include "target_localisation.hpp"

namespace tether::control {

struct SupervisorConfig {
  double lost_timeout_s = 0.5;     ///< unseen this long: replicate the path (paper: 0.5 s)
  double search_angle = 2 * M_PI;  ///< turn this far on the spot before giving up, rad
  double search_rate = 0.6;        ///< rad/s while searching
  double search_timeout_s = 20;    ///< give up after searching this long, s
  std::size_t history = 100;       ///< target positions kept (paper: p = 100)
  double min_spacing_m = 0.05;     ///< closer positions are not stored
  bool restart_on_sight = false;   ///< once stopped, a sighting starts following again

  /// Throws std::invalid_argument naming `who`, the field and its value.
  void validate(const std::string& who) const;
};

class FollowSupervisor {
 public:
  FollowSupervisor(const SupervisorConfig& s, const PiFollowConfig& f, const PurePursuitConfig& p);

  /// What the tracker reported this frame.
  struct Observation {
    bool present = false;
    double depth_m = 0;  ///< 0 or not finite: unknown
    double column_px = 0;
  };

  /// One frame at time `now_s` (s), period T. `pose`: the base in the odometry frame, null
  /// while none has arrived (then no target positions are stored and a loss goes straight to
  /// searching). Throws std::invalid_argument for a pose that is not finite.
  VelocityCommand step(double now_s, const Observation& o, const OdometryPose* pose,
                       const CameraModel& cam, double T);

  /// New PI gains and limits from the next step on (state kept).
  void configure_follow(const PiFollowConfig& f) { law_.configure(f); }
  const FollowerState& state() const { return state_; }
  /// While replicating: the path being driven; otherwise the stored target positions.
  Path2D path() const;
  const TargetHistory& history() const { return history_; }

 private:
  void start_replicating(const OdometryPose* pose);
  void start_searching(double now_s, const OdometryPose* pose);

  SupervisorConfig s_;
  PiFollowLaw law_;
  PurePursuit pursuit_;
  TargetHistory history_;
  FollowerState state_;
  bool seen_ever_ = false;
  double last_seen_s_ = 0;
  double search_start_s_ = 0, search_dir_ = 1;
  std::optional<double> search_theta_;  ///< last heading while searching (odometry)
};

}  // namespace tether::control

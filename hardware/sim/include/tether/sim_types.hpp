// What the simulator knows and a follower must not: the true state of its world at one camera
// frame, for scoring a run (sim_score) and for plots. Follower graphs never read it.
#pragma once

#include <string>
#include <vector>

#include "tether/packet.hpp"

namespace tether::sim {

/// A person of the world, true pose in the world frame (m, rad).
struct SimPerson {
  double x = 0, y = 0, heading = 0, speed = 0;
  bool visible = false;  ///< some of the body is in the camera's view and not hidden
  bool target = false;   ///< the person to follow (the others are distractors)
};

/// True world state at the stamp of a camera frame.
struct SimState {
  double t_s = 0;                            ///< sim time since the start
  double robot_x = 0, robot_y = 0, robot_theta = 0;  ///< true base pose, world frame
  double robot_linear = 0, robot_angular = 0;        ///< true base velocities
  bool robot_bumped = false;                 ///< the base was pushed back from a wall or occluder
  double head_pan = 0, head_tilt = 0;        ///< true head angles, rad
  std::vector<SimPerson> people;             ///< [0] is the target
  double target_walked_m = 0;                ///< distance the target has walked so far
  bool target_done = false;                  ///< the target reached the end of its script
  std::string scenario;                      ///< the world file's name
};

}  // namespace tether::sim

TETHER_MESSAGE_TYPE(tether::sim::SimState, "SimState")

// Closed-loop step of a controller of plugins/control on an identified plant, to score gains:
// ITAE of the error with limits on overshoot and on the time the command is saturated.
//   pan, tilt: e = r - y, y the head angle (integrator plant); PD (eq. 9) on e -> rate
//   rotation:  e = r - theta, theta' = measured turn rate (first-order plant); PI -> turn rate
//   speed:     e = (d - d_ref)/d_ref, d' = -measured speed (first-order plant); PI -> speed
// The controllers are tether_control_laws' PdController / PiController / SlewLimiter, run at
// the controller period; the plant is integrated exactly on a finer grid.
#pragma once

#include <vector>

#include "plant_model.hpp"
#include "response_log.hpp"

namespace tether::fit {

struct LoopSpec {
  Channel channel = Channel::Pan;
  double period_s = 1.0 / 30;  ///< controller period
  double max_command = 1e9;    ///< |u| limit (speed: forward limit)
  double min_command = -1e9;   ///< speed: -max_reverse
  double max_accel = 1e9;      ///< command slew limit per second
  double step = 0.3;           ///< initial error (rad, or relative distance)
  double ref_distance_m = 1.5; ///< speed: distance held
  double horizon_s = 6;
  double max_overshoot = 0.1;  ///< of the step
  double max_saturated = 0.3;  ///< share of the horizon with the command at its limit
};

struct Gains {
  double kp = 0, k2 = 0;  ///< k2: kd (pan, tilt) or ki (rotation, speed)
};

struct StepResponse {
  std::vector<double> t, e, u;
  double itae = 0;        ///< integral of t |e| / step, s^2
  double overshoot = 0;   ///< largest error of the other sign, share of the step
  double saturated = 0;   ///< share of the time the command is at a limit
  double cost = 0;        ///< ITAE with penalties beyond the limits
};

bool is_pd(Channel c);
StepResponse simulate_step(const Plant& plant, const LoopSpec& loop, const Gains& g);

}  // namespace tether::fit

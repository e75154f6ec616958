// Where a scripted person is at a time: walks its path leg by leg at each leg's speed, stands
// (and turns on the spot) at stops; the gait phase follows the distance walked.
#pragma once

#include <vector>

#include "world.hpp"

namespace tether::sim {

struct PersonPose {
  double x = 0, y = 0, heading = 0;
  double speed = 0;    ///< m/s now
  double walked = 0;   ///< m walked since the start
  double gait = 0;     ///< gait phase, rad (one stride per 2 pi)
  bool done = false;   ///< the script has ended (the person stands at its last point)
};

class PersonMotion {
 public:
  explicit PersonMotion(const Person& p);
  PersonPose at(double t) const;
  double end_time() const { return end_t_; }  ///< s, when the script ends

  /// One leg of the script (a walk to a point or a stop), with its times.
  struct Leg {
    double t0, t1;            ///< s
    double x0, y0, x1, y1;    ///< m
    double h0, h1;            ///< heading at its start and end
    double walked0;           ///< m walked before this leg
    bool stop;
    // Walking: speed v0 at the start, cruise vc, v1 at the end; accelerating for ta, then
    // cruising for tc, then changing to v1 (at the person's accel).
    double v0 = 0, vc = 0, v1 = 0, ta = 0, tc = 0, accel = 0;
    double along(double t) const;  ///< m along the leg at time t in [t0, t1]
    double speed_at(double t) const;
  };

 private:
  std::vector<Leg> legs_;
  double start_x_, start_y_, start_h_, end_t_;
};

}  // namespace tether::sim

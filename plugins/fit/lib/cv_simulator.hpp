// Simulated detections from the constant-velocity model with known noise, for testing the fit
// and benchmarking it: exact discretisation of white acceleration, optional jitter of the
// period and missed detections.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "track_data.hpp"

namespace tether::fit {

struct CvSimulation {
  Eigen::Vector2d q{2000.0, 1000.0};  ///< (px/s^2)^2 * s
  Eigen::Matrix2d R = Eigen::Vector2d(9.0, 4.0).asDiagonal();  ///< px^2
  int samples = 10000;   ///< time steps in all tracks together (detections and misses)
  int tracks = 1;
  double period_s = 1.0 / 30;
  double jitter = 0.0;   ///< period varies uniformly by +-jitter * period_s
  double miss = 0.0;     ///< probability that a step has no detection
  double speed_std = 50; ///< initial speed per axis, px/s
  uint64_t seed = 1;
};

/// Tracks named "sim:1", "sim:2"...; throws std::invalid_argument on bad options.
TrackSet simulate_cv(const CvSimulation& s);

/// Writes `track,t,x,y` (misses with empty x, y), full double precision.
void write_track_csv(const TrackSet& data, const std::string& path);

}  // namespace tether::fit

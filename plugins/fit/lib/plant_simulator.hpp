// Synthetic command/response logs from a known plant, for tests and demonstrations: random
// steps of the command (held 0.3 to 2 s), the plant's exact response, and Gaussian noise.
#pragma once

#include <cstdint>

#include "plant_model.hpp"
#include "response_log.hpp"

namespace tether::fit {

struct PlantSimulation {
  Channel channel = Channel::Rotation;
  Plant plant;
  double duration_s = 60;
  double period_s = 1.0 / 30;
  double amplitude = 0.5;  ///< commands uniform in [-amplitude, amplitude] (speed: [0, a])
  double noise_std = 0.01; ///< on the response
  uint64_t seed = 1;
};

ResponseLog simulate_response_log(const PlantSimulation& s);

}  // namespace tether::fit

#include "plant_simulator.hpp"

#include <random>
#include <stdexcept>

namespace tether::fit {

ResponseLog simulate_response_log(const PlantSimulation& s) {
  if (!(s.duration_s > 0 && s.period_s > 0 && s.plant.tau > 0 && s.plant.delay >= 0))
    throw std::invalid_argument("simulate: need duration, period, tau > 0 and delay >= 0");
  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<double> hold(0.3, 2.0), level(-1, 1);
  std::normal_distribution<double> noise(0, s.noise_std);
  ResponseLog log;
  log.channel = s.channel;
  log.file = "sim";
  double next_change = 0, u = 0;
  for (double t = 0; t < s.duration_s; t += s.period_s) {
    if (t >= next_change) {
      u = s.amplitude * (s.channel == Channel::Speed ? 0.5 * (level(rng) + 1) : level(rng));
      next_change = t + hold(rng);
    }
    log.t.push_back(t);
    log.u.push_back(u);
  }
  log.y = plant_response(s.plant, 0, 0, log.t, log.u);
  for (double& y : log.y) y += noise(rng);
  return log;
}

}  // namespace tether::fit

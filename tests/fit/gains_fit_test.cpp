// Plant identification and gain tuning on synthetic logs from known plants with noise: the
// identified time constant and delay within 10%, and fitted gains that beat the controllers'
// defaults on the true plant.
#include <gtest/gtest.h>

#include "gain_tuning.hpp"
#include "plant_identification.hpp"
#include "plant_simulator.hpp"
#include "plugin_defaults.hpp"

using namespace tether::fit;

namespace {

struct Case {
  Channel channel;
  Plant truth;
  double amplitude, noise;
  const char* plugin;
  const char* kp;
  const char* k2;
  const char* limit;
  const char* accel;
  double step;
};

void check(const Case& c, uint64_t seed) {
  PlantSimulation s;
  s.channel = c.channel;
  s.plant = c.truth;
  s.amplitude = c.amplitude;
  s.noise_std = c.noise;
  s.seed = seed;
  const ResponseLog log = simulate_response_log(s);
  const PlantFit fit = identify_plant(log, c.truth.kind);
  EXPECT_NEAR(fit.plant.tau, c.truth.tau, 0.1 * c.truth.tau) << channel_name(c.channel);
  EXPECT_NEAR(fit.plant.delay, c.truth.delay, 0.1 * c.truth.delay) << channel_name(c.channel);
  EXPECT_NEAR(fit.plant.K, c.truth.K, 0.05 * c.truth.K);
  EXPECT_GT(fit.r_squared, 0.9);

  load_plugin_module("tether_control");
  LoopSpec loop;
  loop.channel = c.channel;
  loop.max_command = plugin_default_double(c.plugin, c.limit);
  loop.min_command = c.channel == Channel::Speed ? 0 : -loop.max_command;
  loop.max_accel = plugin_default_double(c.plugin, c.accel);
  loop.step = c.step;
  const Gains defaults{plugin_default_double(c.plugin, c.kp), plugin_default_double(c.plugin, c.k2)};
  const GainTuning tuned = tune_gains(fit.plant, loop);
  // Judged on the true plant, not the identified one.
  const double before = simulate_step(c.truth, loop, defaults).cost;
  const double after = simulate_step(c.truth, loop, tuned.gains).cost;
  EXPECT_LT(after, before) << channel_name(c.channel) << " kp " << tuned.gains.kp << " k2 "
                           << tuned.gains.k2;
  EXPECT_LE(simulate_step(c.truth, loop, tuned.gains).overshoot, loop.max_overshoot + 0.05);
}

}  // namespace

TEST(GainsFit, BaseRotationFirstOrderPlusDeadTime) {
  check({Channel::Rotation, {PlantKind::FirstOrderDeadTime, 0.9, 0.35, 0.15}, 0.6, 0.02,
         "base_rotation", "kp", "ki", "max_angular", "max_angular_accel", 0.5}, 1);
}

TEST(GainsFit, BaseSpeedFirstOrderPlusDeadTime) {
  check({Channel::Speed, {PlantKind::FirstOrderDeadTime, 0.95, 0.5, 0.2}, 0.25, 0.005,
         "face_area_speed", "kp", "ki", "max_linear", "max_linear_accel", 0.3}, 2);
}

TEST(GainsFit, CameraPanIntegratorPlusDeadTime) {
  check({Channel::Pan, {PlantKind::IntegratorDeadTime, 1.0, 0.08, 0.1}, 1.0, 0.003,
         "pan_tilt_pd", "kp_pan", "kd_pan", "max_pan_rate", "max_pan_accel", 0.3}, 3);
}

TEST(GainsFit, IdentificationIsSharpAtOtherSeeds) {
  for (uint64_t seed : {11u, 12u}) {
    PlantSimulation s;
    s.plant = {PlantKind::FirstOrderDeadTime, 1.2, 0.25, 0.1};
    s.noise_std = 0.02;
    s.seed = seed;
    const PlantFit fit = identify_plant(simulate_response_log(s), PlantKind::FirstOrderDeadTime);
    EXPECT_NEAR(fit.plant.tau, 0.25, 0.025);
    EXPECT_NEAR(fit.plant.delay, 0.1, 0.01);
    EXPECT_LT(std::abs(fit.plant.delay - 0.1), 4 * fit.delay_stderr + 1e-3);
  }
}

// The `tether fit gains` round trip: the simulation driven with random held steps on rotation,
// speed and pan, logged as docs/fitting.md's CSV (channel,t,command,response) from what
// sim_world sends (odometry, measured head angle), fitted by the built `tether`: K, tau and
// delay of each channel come back within 10% of the simulation's.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <random>

#include "cli_run.hpp"
#include "simulation.hpp"

using namespace tether::sim;

TEST(SimFitRoundTrip, FitGainsRecoversTheSimulatedPlants) {
  SimConfig c;
  c.width = 32, c.height = 24, c.fps = 30, c.noise = 0;
  c.duration_s = 120;
  c.base.rotation = {0.9, 0.3, 0.13};
  c.base.speed = {0.95, 0.5, 0.2};
  c.head.pan = {1.05, 0.12, 0.10};
  c.odom.noise_linear = 0.005, c.odom.noise_angular = 0.005, c.odom.seed = 3;
  Simulation sim(load_world(std::string(TETHER_SOURCE_DIR) + "/graphs/sim/worlds/corridor.yaml"), c);

  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> hold(0.8, 2.5), speed(0.05, 0.4), turn(-0.6, 0.6),
      rate(0.2, 0.8);
  double v = 0, w = 0, pan_rate = 0, next_v = 0, next_w = 0, next_p = 0;
  const std::string csv = tether_test::scratch_path("sim_gains.csv");
  std::ofstream out(csv);
  out << "channel,t,command,response\n";
  std::ostringstream rot, spd, pan;
  rot.precision(10), spd.precision(10), pan.precision(10);
  while (!sim.done()) {
    const SimFrame f = sim.frame();
    const double t = f.t;
    if (t >= next_v) v = speed(rng), next_v = t + hold(rng);
    if (t >= next_w) w = turn(rng), next_w = t + hold(rng);
    if (t >= next_p) {  // a rate towards the middle once the head is far out, else either way
      const double sign = std::abs(f.head.pan) > 0.8 ? -std::copysign(1.0, f.head.pan)
                                                     : (rng() % 2 ? 1.0 : -1.0);
      pan_rate = sign * rate(rng), next_p = t + hold(rng) * 0.6;
    }
    sim.command_base(v, w);
    sim.command_head(pan_rate, 0, true);
    rot << "rotation," << t << "," << w << "," << f.odom.angular << "\n";
    spd << "speed," << t << "," << v << "," << f.odom.linear << "\n";
    pan << "pan," << t << "," << pan_rate << "," << f.head.pan << "\n";
    sim.step();
  }
  out << rot.str() << spd.str() << pan.str();
  out.close();

  const auto r = tether_test::run_tether("fit gains " + csv + " --out " +
                                         tether_test::scratch_path("sim_gains.yaml"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = r.last();
  ASSERT_EQ(j["channels"].size(), 3u) << r.out;
  int seen = 0;
  for (const auto& ch : j["channels"]) {
    const std::string name = ch["channel"];
    const PlantParams truth = name == "rotation" ? c.base.rotation
                              : name == "speed"  ? c.base.speed
                                                 : c.head.pan;
    SCOPED_TRACE(name);
    std::cout << name << ": K " << ch["K"] << " tau " << ch["tau"] << " delay " << ch["delay"]
              << " (sim " << truth.K << ", " << truth.tau << ", " << truth.delay << ")\n";
    EXPECT_NEAR(ch["K"].get<double>(), truth.K, 0.1 * truth.K);
    EXPECT_NEAR(ch["tau"].get<double>(), truth.tau, 0.1 * truth.tau);
    EXPECT_NEAR(ch["delay"].get<double>(), truth.delay, 0.1 * truth.delay);
    ++seen;
  }
  EXPECT_EQ(seen, 3);
}

// The visca_ptz node (harness, deterministic rounds) against the simulated EVI-D31.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <tether/testing.hpp>
#include <tether/types.hpp>
#include <thread>

#include "tether/hw/visca.hpp"
#include "visca_device_sim.hpp"

namespace v = tether::hw::visca;
using Bytes = v::Bytes;
using tether::PanTiltCommand;
using tether::testing::Harness;
using tether_test::ViscaDeviceSim;

namespace {

bool contains(const Bytes& hay, const Bytes& needle) {
  return std::search(hay.begin(), hay.end(), needle.begin(), needle.end()) != hay.end();
}

Harness ptz(const ViscaDeviceSim& sim, tether::testing::ParamMap extra = {}) {
  tether::testing::ParamMap p{{"device", sim.device_path()}, {"reply_timeout_ms", 300}};
  for (auto& [k, val] : extra) p[k] = val;
  return Harness::node("visca_ptz", p);
}

PanTiltCommand rates(double pan, double tilt) {
  PanTiltCommand c;
  c.pan_rate = pan, c.tilt_rate = tilt, c.rates = true;
  return c;
}

// Runs single rounds for `s` seconds of wall time, feeding `cmd` before each when given.
void run_for(Harness& h, double s, const PanTiltCommand* cmd = nullptr) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(s);
  int64_t stamp = 0;
  while (std::chrono::steady_clock::now() < end) {
    if (cmd) h.feed("command", *cmd, ++stamp);
    ASSERT_TRUE(h.run(1)) << h.error();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace

TEST(ViscaPtz, RatesDriveTheHeadAndStateFollows) {
  ViscaDeviceSim sim;
  auto h = ptz(sim);
  // 0.35 rad/s left (20 deg/s = speed 06h), 0.2 rad/s up (11.5 deg/s: speed 05h, 12.5 deg/s).
  const PanTiltCommand cmd = rates(0.35, 0.2);
  run_for(h, 0.6, &cmd);
  EXPECT_TRUE(contains(sim.received(), {0x81, 0x01, 0x06, 0x01, 0x06, 0x05, 0x01, 0x01, 0xFF}))
      << v::hex(sim.received());
  // The device decoded the speeds the manual gives: 20 deg/s left, 12.5 deg/s up.
  EXPECT_DOUBLE_EQ(sim.state().pan_vel, -20 * 8.8);
  EXPECT_DOUBLE_EQ(sim.state().tilt_vel, 12.5 * 12);
  const auto st = h.outputs<PanTiltCommand>("state");
  ASSERT_GE(st.size(), 5u);
  const PanTiltCommand& last = *st.back();
  EXPECT_GT(last.pan, 0.1);  // left is positive, as pan_tilt_pd expects
  EXPECT_GT(last.tilt, 0.05);
  EXPECT_FALSE(last.rates);
  // Rates from the inquiries, over the whole run (each period's is a difference of whole counts,
  // and reply latency on a loaded machine shifts single ones).
  const double rate = (last.pan - st[1]->pan) / ((st.back().stamp_ns - st[1].stamp_ns) * 1e-9);
  EXPECT_NEAR(rate, 20 * M_PI / 180, 0.1);
  EXPECT_GT(last.pan_rate, 0);

  const PanTiltCommand zero = rates(0, 0);
  sim.clear_received();
  run_for(h, 0.1, &zero);
  EXPECT_TRUE(contains(sim.received(), {0x81, 0x01, 0x06, 0x01, 0x01, 0x01, 0x03, 0x03, 0xFF}))
      << v::hex(sim.received());
  const double p = sim.state().pan;
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(sim.state().pan, p);
  // Standing still, the state is the camera's own answer (VISCA: right positive, 8.8/deg).
  run_for(h, 0.05, &zero);
  EXPECT_NEAR(h.outputs<PanTiltCommand>("state").back()->pan,
              -std::round(sim.state().pan) / 8.8 * M_PI / 180, 1e-9);
}

TEST(ViscaPtz, StoppingTheGraphStopsTheHead) {
  ViscaDeviceSim sim;
  {
    auto h = ptz(sim);
    const PanTiltCommand cmd = rates(-0.5, 0);
    run_for(h, 0.2, &cmd);
    EXPECT_NE(sim.state().pan_vel, 0);
    sim.clear_received();
  }  // the run ends: stop() is called
  EXPECT_TRUE(contains(sim.received(), {0x81, 0x01, 0x06, 0x01, 0x01, 0x01, 0x03, 0x03, 0xFF}))
      << v::hex(sim.received());
  EXPECT_EQ(sim.state().pan_vel, 0);
}

TEST(ViscaPtz, AnglesGoThereAtTheSpeedLimit) {
  ViscaDeviceSim sim;
  auto h = ptz(sim, {{"max_pan_rate", 0.7}});  // 40 deg/s: speed 0Ch
  PanTiltCommand cmd;
  cmd.pan = -0.5, cmd.tilt = 0.2;  // 28.65 deg right = 252 counts, 11.46 deg up = 138
  run_for(h, 1.2, &cmd);
  EXPECT_TRUE(contains(sim.received(), {0x81, 0x01, 0x06, 0x02, 0x0C, 0x14, 0x00, 0x00, 0x0F, 0x0C,
                                        0x00, 0x00, 0x08, 0x0A, 0xFF}))
      << v::hex(sim.received());
  // Sent once, not every round.
  const Bytes r = sim.received();
  const Bytes abs = {0x81, 0x01, 0x06, 0x02};
  int n = 0;
  for (auto it = r.begin(); (it = std::search(it, r.end(), abs.begin(), abs.end())) != r.end();
       ++it)
    ++n;
  EXPECT_EQ(n, 1);
  const auto st = h.outputs<PanTiltCommand>("state");
  ASSERT_FALSE(st.empty());
  EXPECT_NEAR(st.back()->pan, -0.5, 0.003);
  EXPECT_NEAR(st.back()->tilt, 0.2, 0.003);
}

TEST(ViscaPtz, AQuietControllerStopsTheHead) {
  ViscaDeviceSim sim;
  auto h = ptz(sim, {{"command_timeout_s", 0.3}});
  h.feed("command", rates(0.5, 0), 1);
  run_for(h, 0.8);  // no new command after the first
  EXPECT_TRUE(contains(sim.received(), {0x81, 0x01, 0x06, 0x01, 0x01, 0x01, 0x03, 0x03, 0xFF}));
  EXPECT_EQ(sim.state().pan_vel, 0);
}

TEST(ViscaPtz, ZoomParameter) {
  ViscaDeviceSim sim;
  auto h = ptz(sim, {{"zoom", 0x100}});
  run_for(h, 0.3);
  EXPECT_TRUE(contains(sim.received(), {0x81, 0x01, 0x04, 0x47, 0x00, 0x01, 0x00, 0x00, 0xFF}));
  EXPECT_EQ(h.set_param("zoom", 0x300), "");
  run_for(h, 1.5);
  EXPECT_NEAR(sim.state().zoom, 0x300, 1);
}

TEST(ViscaPtz, ADeviceThatStopsAnsweringFailsTheNodeNamingPortAndReply) {
  ViscaDeviceSim sim;
  auto h = ptz(sim);
  run_for(h, 0.1);
  sim.set_silent(true);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(h.run(1));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(1500));
  EXPECT_NE(h.error().find(sim.device_path()), std::string::npos) << h.error();
  EXPECT_NE(h.error().find("no answer"), std::string::npos) << h.error();
  EXPECT_NE(h.error().find("last reply: 90 50"), std::string::npos) << h.error();
}

TEST(ViscaPtz, ADisconnectFailsTheNode) {
  ViscaDeviceSim sim;
  auto h = ptz(sim);
  run_for(h, 0.1);
  sim.disconnect();
  EXPECT_FALSE(h.run(1));
  EXPECT_NE(h.error().find(sim.device_path()), std::string::npos) << h.error();
  EXPECT_NE(h.error().find("disconnected"), std::string::npos) << h.error();
}

TEST(ViscaPtz, AMissingDeviceIsNamed) {
  auto h = Harness::node("visca_ptz", {{"device", "/dev/tether-no-camera"}});
  EXPECT_FALSE(h.run(1));
  EXPECT_NE(h.error().find("/dev/tether-no-camera"), std::string::npos) << h.error();
  EXPECT_NE(h.error().find("No such file"), std::string::npos) << h.error();
}

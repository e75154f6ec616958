// `tether hw probe visca` (the built binary) against the simulated EVI-D31.
#include <gtest/gtest.h>

#include "cli_run.hpp"
#include "visca_device_sim.hpp"

using tether_test::run_tether;
using tether_test::ViscaDeviceSim;

TEST(ViscaProbe, PrintsTheHeadsPosition) {
  ViscaDeviceSim sim;
  sim.set_position(-88, 24);  // 10 deg right (REP 103: -10), 2 deg up
  const auto r = run_tether("hw probe visca --device " + sim.device_path());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = r.last();
  EXPECT_EQ(j.dump(), nlohmann::ordered_json::parse(
                          R"({"connected": true, "device": ")" + sim.device_path() +
                          R"(", "protocol": "visca", "pan_deg": 10.0, "tilt_deg": 2.0, "zoom": 0})")
                          .dump());
}

TEST(ViscaProbe, GotoMovesTheHead) {
  ViscaDeviceSim sim;
  const auto r = run_tether("hw probe visca --device " + sim.device_path() + " --goto 30,-10");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = r.last();
  EXPECT_TRUE(j["connected"].get<bool>());
  EXPECT_NEAR(j["pan_deg"].get<double>(), 30, 0.12);
  EXPECT_NEAR(j["tilt_deg"].get<double>(), -10, 0.09);
  EXPECT_NEAR(sim.state().pan, -264, 0.5);  // left in REP 103 is negative VISCA pan
  EXPECT_NEAR(sim.state().tilt, -120, 0.5);
}

TEST(ViscaProbe, SilentDeviceIsNotConnected) {
  ViscaDeviceSim sim;
  sim.set_silent(true);
  const auto r = run_tether("hw probe visca --timeout-ms 200 --device " + sim.device_path());
  EXPECT_EQ(r.code, 1) << r.err;
  const auto j = r.last();
  EXPECT_FALSE(j["connected"].get<bool>());
  EXPECT_EQ(j["device"], sim.device_path());
  EXPECT_EQ(j["protocol"], "visca");
  EXPECT_NE(j["reason"].get<std::string>().find("AddressSet"), std::string::npos) << j.dump();
}

TEST(ViscaProbe, BadGotoIsBadInput) {
  ViscaDeviceSim sim;
  EXPECT_EQ(run_tether("hw probe visca --device " + sim.device_path() + " --goto 30").code, 2);
  EXPECT_EQ(run_tether("hw probe visca --device " + sim.device_path() + " --goto 150,0").code, 2);
}

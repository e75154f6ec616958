// p2os_base in tether's runner (the test harness) against the simulated Pioneer on a pty: the
// commands the robot gets stay within the limits, odometry comes back, and the safety stops
// (stale command, graph stop, robot silent, cable pulled) reach the robot in time, measured
// with the simulator's clock.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <tether/testing.hpp>
#include <tether/types.hpp>
#include <thread>

#include "p2os_device.hpp"
#include "tether/p2os/base_status.hpp"

using tether::OdometryPose;
using tether::VelocityCommand;
using tether::p2os::BaseStatus;
using tether::testing::Harness;
using tether::testing::P2osDevice;
using Log = std::vector<P2osDevice::Received>;

namespace {

constexpr int kVel = 11, kRvel = 21, kClose = 2;

std::vector<P2osDevice::Received> of(const Log& log, int cmd) {
  std::vector<P2osDevice::Received> out;
  for (const auto& r : log)
    if (r.cmd == cmd) out.push_back(r);
  return out;
}

// Feeds the same command before each of `rounds` firings (about 100 ms each).
void drive(Harness& h, VelocityCommand c, int rounds, int64_t& stamp) {
  for (int k = 0; k < rounds; ++k) {
    h.feed("command", c, ++stamp);
    ASSERT_TRUE(h.run(1)) << h.error();
  }
}

}  // namespace

TEST(P2osBase, CommandsReachTheRobotWithinSpeedAndAccelerationLimits) {
  P2osDevice dev;
  int64_t stamp = 0;
  {
    auto h = Harness::node("p2os_base", {{"device", dev.device_path()},
                                         {"max_linear", 0.4},
                                         {"max_angular", 0.5},
                                         {"max_linear_accel", 1.0},
                                         {"max_angular_accel", 2.0}});
    drive(h, {2.0, -3.0}, 15, stamp);
    EXPECT_NEAR(dev.v_set_mps(), 0.4, 1e-9);
    EXPECT_NEAR(dev.w_set_radps(), -29 * M_PI / 180, 1e-9);  // -0.5 rad/s to whole deg/s
    EXPECT_TRUE(dev.motors_enabled());
    EXPECT_EQ(dev.bad_packets(), 0);

    const auto vel = of(dev.commands(), kVel), rvel = of(dev.commands(), kRvel);
    ASSERT_GE(vel.size(), 10u);
    // VEL and RVEL go out in one write; the simulated robot's thread may be between the two
    // when the commands are read here, so RVEL may lag by one.
    ASSERT_LE(vel.size() - std::min(vel.size(), rvel.size()), 1u);
    ASSERT_LE(rvel.size(), vel.size());
    for (size_t i = 1; i < vel.size(); ++i) {
      EXPECT_LE(std::abs(vel[i].arg), 400);
      if (i < rvel.size()) EXPECT_GE(rvel[i].arg, -29);
      // 1 m/s^2 over at most 0.2 s per firing (the node's own clock), and a rounding.
      EXPECT_LE(vel[i].arg - vel[i - 1].arg, 201) << i;
    }
    // 0 to 0.4 m/s at 1 m/s^2 takes 0.4 s: at least 0.3 s from the first step to the top, on
    // the robot's clock (which sees the packets a little late, never early).
    const auto moving = std::find_if(vel.begin(), vel.end(), [](auto& r) { return r.arg > 0; });
    const auto top = std::find_if(vel.begin(), vel.end(), [](auto& r) { return r.arg == 400; });
    ASSERT_NE(top, vel.end());
    EXPECT_GE((top->t_ns - moving->t_ns) / 1e9, 0.25);
    EXPECT_LE(moving->arg, 201);

    const auto odom = h.outputs<OdometryPose>("odom");
    ASSERT_GE(odom.size(), 10u);
    for (size_t i = 1; i < odom.size(); ++i) EXPECT_GT(odom[i].stamp_ns, odom[i - 1].stamp_ns);
    EXPECT_NEAR(odom.back()->x, dev.x_m(), 0.1);
    EXPECT_GT(odom.back()->x, 0.15);
    EXPECT_LT(odom.back()->theta, -0.1);
    EXPECT_NEAR(odom.back()->linear, 0.4, 0.03);
    EXPECT_NEAR(odom.back()->angular, -29 * M_PI / 180, 0.03);
    const auto status = h.outputs<BaseStatus>("status");
    ASSERT_EQ(status.size(), odom.size());
    EXPECT_NEAR(status.back()->battery_v, 12.4, 1e-9);
    EXPECT_TRUE(status.back()->motors_enabled);
    EXPECT_TRUE(status.back()->moving);
  }
}

TEST(P2osBase, NoNewCommandStopsTheBaseWithinTheTimeout) {
  P2osDevice dev;
  auto h = Harness::node("p2os_base", {{"device", dev.device_path()}, {"max_linear_accel", 5.0}});
  h.feed("command", VelocityCommand{0.3, 0.2}, 1);  // once, never renewed
  ASSERT_TRUE(h.run(12)) << h.error();
  const auto vel = of(dev.commands(), kVel);
  // vel[0]: the zero sent at start; vel[1]: the first firing, which saw the command (and may
  // still round its first ramp step to 0 mm/s).
  ASSERT_GE(vel.size(), 3u);
  const auto first = vel.begin() + 1;
  EXPECT_GT(vel[2].arg, 0);
  const auto zero = std::find_if(first + 1, vel.end(), [](auto& r) { return r.arg == 0; });
  ASSERT_NE(zero, vel.end()) << "the stale command was never replaced by zero";
  const double after_s = (zero->t_ns - first->t_ns) / 1e9;
  // Default command_timeout_s, and a margin for a late firing on a loaded machine.
  EXPECT_LE(after_s, 0.5 + 0.05);
  std::printf("stale command replaced by zero %.3f s after the robot got it\n", after_s);
  EXPECT_GE(after_s, 0.35);
  for (auto it = zero; it != vel.end(); ++it) EXPECT_EQ(it->arg, 0);
  const auto rvel = of(dev.commands(), kRvel);
  EXPECT_EQ(rvel.back().arg, 0);
  EXPECT_EQ(dev.watchdog_stops(), 0);  // PULSEs and commands kept the robot's watchdog fed

  // A new command moves it again.
  h.feed("command", VelocityCommand{0.25, 0}, 2);
  ASSERT_TRUE(h.run(2)) << h.error();
  EXPECT_NEAR(dev.v_set_mps(), 0.25, 1e-9);
}

TEST(P2osBase, GraphStopSendsZeroVelocityAndClose) {
  P2osDevice dev;
  int64_t stamp = 0;
  {
    auto h = Harness::node("p2os_base", {{"device", dev.device_path()}});
    drive(h, {0.3, 0.5}, 6, stamp);
    ASSERT_GT(dev.v_set_mps(), 0.1);
  }  // the run ends: stop()
  const int64_t t_stop = P2osDevice::now_ns();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const Log log = dev.commands();
  ASSERT_GE(log.size(), 3u);
  EXPECT_EQ(log[log.size() - 1].cmd, kClose);
  EXPECT_EQ(log[log.size() - 2].cmd, kRvel);
  EXPECT_EQ(log[log.size() - 2].arg, 0);
  EXPECT_EQ(log[log.size() - 3].cmd, kVel);
  EXPECT_EQ(log[log.size() - 3].arg, 0);
  EXPECT_LT(log.back().t_ns - t_stop, 100'000'000);
  EXPECT_EQ(dev.closes(), 1);
  EXPECT_EQ(dev.state(), P2osDevice::State::kWaitSync0);
  EXPECT_EQ(dev.v_set_mps(), 0);
}

TEST(P2osBase, RobotThatStopsAnsweringIsStoppedAndReported) {
  P2osDevice dev;
  int64_t stamp = 0;
  auto h = Harness::node("p2os_base", {{"device", dev.device_path()}});
  drive(h, {0.3, 0}, 6, stamp);
  ASSERT_GT(dev.v_set_mps(), 0.1);
  dev.mute(true);  // still obeys, sends nothing
  const int64_t t_mute = P2osDevice::now_ns();
  for (int k = 0; k < 20 && h.ok(); ++k) {
    h.feed("command", VelocityCommand{0.3, 0}, ++stamp);
    h.run(1);
  }
  ASSERT_FALSE(h.ok()) << "the node went on without replies";
  const std::string e = h.error();
  EXPECT_NE(e.find("device '" + dev.device_path() + "' stopped answering"), std::string::npos) << e;
  EXPECT_NE(e.find("last reply"), std::string::npos) << e;
  EXPECT_NE(e.find("SIP 0x33"), std::string::npos) << e;        // it was moving
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the last bytes reach it
  const auto vel = of(dev.commands(), kVel);
  const auto zero =
      std::find_if(vel.begin(), vel.end(), [&](auto& r) { return r.t_ns > t_mute && r.arg == 0; });
  ASSERT_NE(zero, vel.end());
  EXPECT_LE((zero->t_ns - t_mute) / 1e9, 0.5 + 0.05);  // default reply_timeout_s
  std::printf("zero velocity %.3f s after the robot fell silent\n", (zero->t_ns - t_mute) / 1e9);
  EXPECT_EQ(dev.v_set_mps(), 0);
}

TEST(P2osBase, DisconnectIsReportedWithThePathAndTheLastReply) {
  P2osDevice dev;
  int64_t stamp = 0;
  auto h = Harness::node("p2os_base", {{"device", dev.device_path()}});
  drive(h, {0.2, 0}, 4, stamp);
  dev.disconnect();
  for (int k = 0; k < 10 && h.ok(); ++k) h.run(1);
  ASSERT_FALSE(h.ok());
  const std::string e = h.error();
  EXPECT_NE(e.find("device '" + dev.device_path() + "' disconnected"), std::string::npos) << e;
  EXPECT_NE(e.find("last reply"), std::string::npos) << e;
  EXPECT_NE(e.find("SIP"), std::string::npos) << e;
}

TEST(P2osBase, DroppedCorruptAndNoisySipsAreRidden) {
  P2osDevice dev;
  dev.drop_every(3);
  dev.corrupt_every(4);
  dev.garbage(true);
  int64_t stamp = 0;
  auto h = Harness::node("p2os_base", {{"device", dev.device_path()}});
  drive(h, {0.2, 0}, 20, stamp);
  EXPECT_NEAR(dev.v_set_mps(), 0.2, 1e-9);
  const auto odom = h.outputs<OdometryPose>("odom");
  EXPECT_GE(odom.size(), 8u);
  EXPECT_LE(odom.size(), 16u);
  const auto status = h.outputs<BaseStatus>("status");
  ASSERT_FALSE(status.empty());
  EXPECT_GT(status.back()->checksum_errors + status.back()->framing_errors, 3u);
  EXPECT_NEAR(odom.back()->x, dev.x_m(), 0.1);
}

TEST(P2osBase, RobotThatNeverAnswersFailsTheStartWithTheReason) {
  P2osDevice dev;
  dev.set_silent(true);
  auto h = Harness::node("p2os_base", {{"device", dev.device_path()}, {"reply_timeout_s", 0.3}});
  EXPECT_FALSE(h.run(1));
  EXPECT_NE(h.error().find("no answer to SYNC0 from " + dev.device_path()), std::string::npos)
      << h.error();

  auto missing = Harness::node("p2os_base", {{"device", "/dev/no-such-pioneer"}});
  EXPECT_FALSE(missing.run(1));
  EXPECT_NE(missing.error().find("/dev/no-such-pioneer"), std::string::npos) << missing.error();
}

TEST(P2osBase, BadParametersAreRefused) {
  EXPECT_THROW(Harness::node("p2os_base"), std::invalid_argument);  // device is required
  EXPECT_THROW(Harness::node("p2os_base", {{"device", "/dev/x"}, {"command_timeout_s", 2.0}}),
               std::invalid_argument);
  P2osDevice dev;
  auto h = Harness::node("p2os_base", {{"device", dev.device_path()}, {"model", "p9zz"}});
  EXPECT_FALSE(h.run(1));
  EXPECT_NE(h.error().find("unknown model 'p9zz'"), std::string::npos) << h.error();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(dev.state(), P2osDevice::State::kWaitSync0);  // closed again
}

// The P2OS client session against the simulated Pioneer on a pseudo-terminal (real termios
// I/O): the handshake's bytes, OPEN/ENABLE/VEL/RVEL/CLOSE as the robot sees them, SIPs parsed,
// corrupt and noisy SIPs rejected, a robot that does not answer or is still open.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "p2os_device.hpp"
#include "tether/p2os/client.hpp"

using namespace tether::p2os;
using tether::testing::P2osDevice;
using Bytes = std::vector<uint8_t>;

namespace {

std::vector<ReceivedSip> poll_for(Client& c, double seconds) {
  std::vector<ReceivedSip> all;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    auto got = c.poll(20);
    all.insert(all.end(), got.begin(), got.end());
  }
  return all;
}

}  // namespace

TEST(P2osClient, HandshakeSendsSync012AndReadsTheRobotsName) {
  P2osDevice dev("Ada");
  auto port = tether::hw::SerialPort::open(dev.device_path(), 9600);
  Client c(*port);
  const RobotId id = c.handshake(0.5);
  EXPECT_EQ(id.name, "Ada");
  EXPECT_EQ(id.robot_class, "Pioneer");
  EXPECT_EQ(id.subclass, "p2dx");
  EXPECT_EQ(dev.received(), (Bytes{0xFA, 0xFB, 0x03, 0x00, 0x00, 0x00,     // SYNC0
                                   0xFA, 0xFB, 0x03, 0x01, 0x00, 0x01,     // SYNC1
                                   0xFA, 0xFB, 0x03, 0x02, 0x00, 0x02}));  // SYNC2
  EXPECT_EQ(dev.state(), P2osDevice::State::kReady);
}

TEST(P2osClient, OpenEnableVelocityAndCloseReachTheRobot) {
  P2osDevice dev;
  auto port = tether::hw::SerialPort::open(dev.device_path(), 9600);
  Client c(*port);
  c.handshake(0.5);
  dev.clear_received();
  c.open();
  c.enable_motors(true);
  c.set_velocity(300, -20);
  const auto sips = poll_for(c, 0.6);
  EXPECT_GE(sips.size(), 4u);  // 10 Hz
  EXPECT_EQ(dev.state(), P2osDevice::State::kOpen);
  EXPECT_TRUE(dev.motors_enabled());
  EXPECT_EQ(dev.bad_packets(), 0);
  const Bytes want = {0xFA, 0xFB, 0x03, 0x01, 0x00, 0x01,                     // OPEN
                      0xFA, 0xFB, 0x03, 0x00, 0x00, 0x00,                     // PULSE
                      0xFA, 0xFB, 0x06, 0x04, 0x3B, 0x01, 0x00, 0x05, 0x3B,   // ENABLE 1
                      0xFA, 0xFB, 0x06, 0x0B, 0x3B, 0x2C, 0x01, 0x37, 0x3C,   // VEL 300
                      0xFA, 0xFB, 0x06, 0x15, 0x1B, 0x14, 0x00, 0x29, 0x1B};  // RVEL -20
  EXPECT_EQ(dev.received(), want);
  EXPECT_NEAR(dev.v_set_mps(), 0.3, 1e-9);
  EXPECT_NEAR(dev.w_set_radps(), -20 * M_PI / 180, 1e-9);
  // The SIPs say the robot moves forward and turns right.
  ASSERT_FALSE(sips.empty());
  const RobotModel& m = *find_model("p2dx");
  Odometry odo(m);
  for (const auto& s : sips) odo.update(s.sip);
  EXPECT_TRUE(sips.back().sip.moving());
  EXPECT_GT(odo.x_m(), 0.05);
  EXPECT_LT(odo.theta_rad(), -0.05);
  EXPECT_NEAR(odo.linear_mps(), 0.3, 0.02);
  EXPECT_NEAR(odo.angular_radps(), -20 * M_PI / 180, 0.02);
  EXPECT_NEAR(odo.x_m(), dev.x_m(), 0.06);  // within the motion of one SIP period
  EXPECT_NEAR(sips.back().sip.battery_dv, 124, 0);

  c.close();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(dev.closes(), 1);
  EXPECT_EQ(dev.state(), P2osDevice::State::kWaitSync0);
  EXPECT_EQ(dev.v_set_mps(), 0);
}

TEST(P2osClient, RobotThatDoesNotAnswerIsReportedWithThePath) {
  P2osDevice dev;
  dev.set_silent(true);
  auto port = tether::hw::SerialPort::open(dev.device_path(), 9600);
  Client c(*port);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    c.handshake(0.2, 2);
    FAIL() << "handshake with a silent robot succeeded";
  } catch (const P2osError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("no answer to SYNC0 from " + dev.device_path()), std::string::npos) << m;
    EXPECT_NE(m.find("9600 baud"), std::string::npos) << m;
  }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2));
}

TEST(P2osClient, RobotStillOpenFromAnEarlierClientIsClosedAndResynchronised) {
  P2osDevice dev;
  {
    auto port = tether::hw::SerialPort::open(dev.device_path(), 9600);
    Client first(*port);
    first.handshake(0.5);
    first.open();  // and goes away without CLOSE
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(dev.state(), P2osDevice::State::kOpen);
  auto port = tether::hw::SerialPort::open(dev.device_path(), 9600);
  Client c(*port);
  EXPECT_EQ(c.handshake(0.5).subclass, "p2dx");
  EXPECT_EQ(dev.closes(), 1);
  EXPECT_EQ(dev.state(), P2osDevice::State::kReady);
}

TEST(P2osClient, CorruptAndNoisySipsAreCountedAndSkipped) {
  P2osDevice dev;
  dev.set_pose(1.0, -2.0, 0.5);
  dev.corrupt_every(2);
  auto port = tether::hw::SerialPort::open(dev.device_path(), 9600);
  Client c(*port);
  c.handshake(0.5);
  c.open();
  auto sips = poll_for(c, 1.0);
  EXPECT_GE(sips.size(), 3u);
  EXPECT_LE(sips.size(), 6u);  // the other half had bad checksums
  EXPECT_GE(c.reader().checksum_errors(), 3u);
  // Then noise with stray headers before every SIP, one with a count running into the SIP.
  dev.corrupt_every(0);
  dev.garbage(true);
  const auto noisy = poll_for(c, 1.0);
  EXPECT_GE(noisy.size(), 7u);
  EXPECT_GE(c.reader().framing_errors(), 7u);
  EXPECT_GT(c.reader().skipped_bytes(), 7u * 24);
  sips.insert(sips.end(), noisy.begin(), noisy.end());
  Odometry odo(*find_model("p2dx"));
  for (const auto& s : sips) {
    odo.update(s.sip);
    EXPECT_NEAR(odo.x_m(), 1.0, 0.001);
    EXPECT_NEAR(odo.y_m(), -2.0, 0.001);
    EXPECT_NEAR(odo.theta_rad(), 0.5, 0.002);
  }
  c.close();
}

TEST(P2osClient, DisconnectIsAnException) {
  P2osDevice dev;
  auto port = tether::hw::SerialPort::open(dev.device_path(), 9600);
  Client c(*port);
  c.handshake(0.5);
  c.open();
  poll_for(c, 0.2);
  dev.disconnect();
  EXPECT_THROW(poll_for(c, 0.5), tether::hw::SerialDisconnected);
}

TEST(P2osClient, SimulatedRobotTakesVel2WheelVelocities) {
  // VEL2 (32): low byte the right wheel, high byte the left, signed, in 20 mm/s units.
  P2osDevice dev;
  auto port = tether::hw::SerialPort::open(dev.device_path(), 9600);
  Client c(*port);
  c.handshake(0.5);
  c.open();
  const auto vel2 = command_int(kVel2, (5 << 8) | 10);  // left 100 mm/s, right 200 mm/s
  port->write(vel2.data(), vel2.size());
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_NEAR(dev.v_set_mps(), 0.150, 1e-9);
  EXPECT_NEAR(dev.w_set_radps(), (200 - 100) / 2.0 * 0.0056, 1e-9);
  c.close();
}

TEST(P2osClient, SimulatedRobotsWatchdogStopsItWithoutPackets) {
  // A Pioneer stops on its own about 2 s after the last packet from its client.
  P2osDevice dev;
  auto port = tether::hw::SerialPort::open(dev.device_path(), 9600);
  Client c(*port);
  c.handshake(0.5);
  c.open();
  c.enable_motors(true);
  c.set_velocity(200, 0);
  poll_for(c, 1.5);
  EXPECT_NEAR(dev.v_set_mps(), 0.2, 1e-9);
  EXPECT_EQ(dev.watchdog_stops(), 0);
  poll_for(c, 1.0);  // 2.5 s since the last packet
  EXPECT_EQ(dev.v_set_mps(), 0);
  EXPECT_EQ(dev.watchdog_stops(), 1);
  c.close();
}

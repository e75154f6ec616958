// ViscaCamera (the driver's serial session) against the simulated EVI-D31 on a pty.
#include "tether/hw/visca_camera.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "visca_device_sim.hpp"

namespace v = tether::hw::visca;
using Bytes = v::Bytes;
using tether_test::ViscaDeviceSim;

namespace {

bool contains(const Bytes& hay, const Bytes& needle) {
  return std::search(hay.begin(), hay.end(), needle.begin(), needle.end()) != hay.end();
}

std::string what_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ViscaCamera, InitializeNumbersTheChainAndClears) {
  ViscaDeviceSim sim;
  v::ViscaCamera cam(sim.device_path(), 9600, 1, 500);
  cam.initialize();
  EXPECT_EQ(sim.received(), (Bytes{0x88, 0x30, 0x01, 0xFF, 0x88, 0x01, 0x00, 0x01, 0xFF}));
  EXPECT_EQ(sim.state().address, 1);
  EXPECT_EQ(cam.last_reply(), "88 01 00 01 FF");
}

TEST(ViscaCamera, AnAddressPastTheChainIsAnError) {
  ViscaDeviceSim sim;
  v::ViscaCamera cam(sim.device_path(), 9600, 2, 500);
  const std::string e = what_of([&] { cam.initialize(); });
  EXPECT_NE(e.find("1 camera"), std::string::npos) << e;
  EXPECT_NE(e.find(sim.device_path()), std::string::npos) << e;
}

TEST(ViscaCamera, AbsoluteMoveCompletesAtThePosition) {
  ViscaDeviceSim sim;
  v::ViscaCamera cam(sim.device_path(), 9600, 1, 500);
  cam.initialize();
  sim.clear_received();
  const auto t0 = std::chrono::steady_clock::now();
  // 20 deg right at speed 0x18 (80 deg/s): a quarter of a second.
  cam.command(v::pan_tilt_absolute(1, 0x18, 0x14, 176, -120), "abs", true, 3000);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GT(s, 0.2);
  EXPECT_LT(s, 1.0);
  const v::PanTiltCounts pt = cam.pan_tilt_position();
  EXPECT_EQ(pt.pan, 176);
  EXPECT_EQ(pt.tilt, -120);
  EXPECT_TRUE(contains(sim.received(), v::pan_tilt_absolute(1, 0x18, 0x14, 176, -120)));
  EXPECT_TRUE(contains(sim.received(), {0x81, 0x09, 0x06, 0x12, 0xFF}));
}

TEST(ViscaCamera, DriveMovesAtTheCommandedSpeed) {
  ViscaDeviceSim sim;
  v::ViscaCamera cam(sim.device_path(), 9600, 1, 500);
  cam.initialize();
  // Speed 06h: 20 deg/s = 176 counts/s to the right.
  cam.command(v::pan_tilt_drive(1, v::PanDir::Right, v::TiltDir::Stop, 0x06, 0x01), "drive");
  EXPECT_DOUBLE_EQ(sim.state().pan_vel, 176);
  const auto t0 = std::chrono::steady_clock::now();
  const int p0 = cam.pan_tilt_position().pan;
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const int p1 = cam.pan_tilt_position().pan;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  cam.command(v::pan_tilt_stop(1), "stop");
  EXPECT_DOUBLE_EQ(sim.state().pan_vel, 0);
  EXPECT_GT(p1 - p0, 176 * 0.25);  // loose: the simulator thread may be starved on a busy box
  EXPECT_LT((p1 - p0) / s, 176 * 1.2);
  const int p2 = cam.pan_tilt_position().pan;
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(cam.pan_tilt_position().pan, p2);
}

TEST(ViscaCamera, ZoomDirectAndInquiry) {
  ViscaDeviceSim sim;
  v::ViscaCamera cam(sim.device_path(), 9600, 1, 500);
  cam.initialize();
  cam.command(v::zoom_direct(1, 0x200), "zoom", true, 3000);
  EXPECT_EQ(cam.zoom_position(), 0x200);
}

TEST(ViscaCamera, ErrorRepliesAreNamed) {
  ViscaDeviceSim sim;
  v::ViscaCamera cam(sim.device_path(), 9600, 1, 500);
  cam.initialize();
  try {
    cam.command({0x81, 0x01, 0x06, 0x7E, 0xFF}, "nonsense");
    FAIL() << "accepted";
  } catch (const v::ViscaCommandError& e) {
    EXPECT_EQ(e.code, 0x02);
    EXPECT_NE(std::string(e.what()).find("syntax error"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("90 60 02 FF"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(sim.device_path()), std::string::npos) << e.what();
  }
  // During Reset the mechanism takes no other pan/tilt command.
  cam.command(v::pan_tilt_reset(1), "reset");
  try {
    cam.command(v::pan_tilt_absolute(1, 1, 1, 10, 10), "abs");
    FAIL() << "accepted during reset";
  } catch (const v::ViscaCommandError& e) {
    EXPECT_EQ(e.code, 0x41);
    EXPECT_NE(std::string(e.what()).find("not executable"), std::string::npos) << e.what();
  }
}

TEST(ViscaCamera, BufferFullCancelsAndRetries) {
  ViscaDeviceSim sim;
  v::ViscaCamera cam(sim.device_path(), 9600, 1, 500);
  cam.initialize();
  sim.set_busy(true);
  sim.clear_received();
  cam.command(v::pan_tilt_home(1), "home", true, 3000);
  const Bytes r = sim.received();
  EXPECT_TRUE(contains(r, {0x81, 0x21, 0xFF})) << v::hex(r);
  EXPECT_TRUE(contains(r, {0x81, 0x22, 0xFF})) << v::hex(r);
  EXPECT_EQ(cam.pan_tilt_position().pan, 0);
}

TEST(ViscaCamera, SilentDeviceTimesOutNamingThePortAndLastReply) {
  ViscaDeviceSim sim;
  v::ViscaCamera cam(sim.device_path(), 9600, 1, 200);
  cam.initialize();
  sim.set_silent(true);
  const auto t0 = std::chrono::steady_clock::now();
  const std::string e = what_of([&] { cam.pan_tilt_position(); });
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(s, 0.18);
  EXPECT_LT(s, 1.0);
  EXPECT_NE(e.find("no answer to Pan-tiltPosInq"), std::string::npos) << e;
  EXPECT_NE(e.find(sim.device_path()), std::string::npos) << e;
  EXPECT_NE(e.find("last reply: 88 01 00 01 FF"), std::string::npos) << e;
}

TEST(ViscaCamera, NoCameraAtAllIsReportedAtAddressSet) {
  ViscaDeviceSim sim;
  sim.set_silent(true);
  v::ViscaCamera cam(sim.device_path(), 9600, 1, 200);
  const std::string e = what_of([&] { cam.initialize(); });
  EXPECT_NE(e.find("no reply to AddressSet"), std::string::npos) << e;
  EXPECT_NE(e.find("last reply: none"), std::string::npos) << e;
}

TEST(ViscaCamera, GarbledRepliesAreFramingErrors) {
  ViscaDeviceSim sim;
  v::ViscaCamera cam(sim.device_path(), 9600, 1, 200);
  cam.initialize();
  sim.set_garble(true);
  const std::string e = what_of([&] { cam.pan_tilt_position(); });
  EXPECT_NE(e.find("framing error"), std::string::npos) << e;
  EXPECT_NE(e.find(sim.device_path()), std::string::npos) << e;
  EXPECT_NE(e.find("6F"), std::string::npos) << e;  // 90 flipped
}

TEST(ViscaCamera, DisconnectIsReportedNotAHang) {
  ViscaDeviceSim sim;
  v::ViscaCamera cam(sim.device_path(), 9600, 1, 2000);
  cam.initialize();
  cam.pan_tilt_position();
  sim.disconnect();
  const auto t0 = std::chrono::steady_clock::now();
  const std::string e = what_of([&] { cam.pan_tilt_position(); });
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(1500));
  EXPECT_NE(e.find("disconnected"), std::string::npos) << e;
  EXPECT_NE(e.find(sim.device_path()), std::string::npos) << e;
  EXPECT_NE(e.find("last reply: 90 50"), std::string::npos) << e;
}

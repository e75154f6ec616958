// SerialPort over a real pseudo-terminal: bytes both ways, timeouts, hangup, bad paths.
#include "tether/hw/serial_port.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "tether/hw/device_simulator.hpp"
#include "tether/hw/pty_pair.hpp"

using tether::hw::PtyPair;
using tether::hw::SerialDisconnected;
using tether::hw::SerialError;
using tether::hw::SerialPort;

namespace {

std::vector<uint8_t> read_master(int fd, size_t n) {
  std::vector<uint8_t> out;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  uint8_t buf[64];
  while (out.size() < n && std::chrono::steady_clock::now() < deadline) {
    const ssize_t got = ::read(fd, buf, sizeof buf);
    if (got > 0) out.insert(out.end(), buf, buf + got);
  }
  return out;
}

// Echoes every chunk back with each byte plus one.
class PlusOne : public tether::hw::DeviceSimulator {
 public:
  ~PlusOne() override { stop(); }
  void on_bytes(const uint8_t* data, size_t n) override {
    std::vector<uint8_t> out(data, data + n);
    for (auto& b : out) ++b;
    send(out);
  }
};

}  // namespace

TEST(SerialPort, BytesBothWaysUnchanged) {
  PtyPair pty;
  auto port = SerialPort::open(pty.slave_path(), 9600);
  EXPECT_EQ(port->path(), pty.slave_path());
  // Bytes a cooked tty would mangle: CR, LF, XON/XOFF, ^C, 0xFF, 0x00.
  const std::vector<uint8_t> out = {0x81, 0x01, 0x0D, 0x0A, 0x11, 0x13, 0x03, 0x00, 0xFF};
  port->write(out.data(), out.size());
  EXPECT_EQ(read_master(pty.master_fd(), out.size()), out);

  const std::vector<uint8_t> in = {0x90, 0x41, 0x0D, 0x0A, 0x13, 0xFF};
  ASSERT_EQ(::write(pty.master_fd(), in.data(), in.size()), static_cast<ssize_t>(in.size()));
  std::vector<uint8_t> got;
  uint8_t buf[16];
  while (got.size() < in.size()) {
    const size_t n = port->read(buf, sizeof buf, 1000);
    ASSERT_GT(n, 0u) << "timed out with " << got.size() << " bytes";
    got.insert(got.end(), buf, buf + n);
  }
  EXPECT_EQ(got, in);
}

TEST(SerialPort, ReadTimesOutWithZero) {
  PtyPair pty;
  auto port = SerialPort::open(pty.slave_path(), 9600);
  uint8_t buf[4];
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(port->read(buf, sizeof buf, 100), 0u);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(ms, 90.0);
  EXPECT_LT(ms, 1000.0);
}

TEST(SerialPort, DrainInputDropsPendingBytes) {
  PtyPair pty;
  auto port = SerialPort::open(pty.slave_path(), 9600);
  const uint8_t junk[] = {1, 2, 3};
  ASSERT_EQ(::write(pty.master_fd(), junk, 3), 3);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  port->drain_input();
  uint8_t buf[4];
  EXPECT_EQ(port->read(buf, sizeof buf, 50), 0u);
}

TEST(SerialPort, ClosingTheMasterIsDisconnected) {
  PtyPair pty;
  auto port = SerialPort::open(pty.slave_path(), 9600);
  pty.close_master();
  uint8_t buf[4];
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_THROW(port->read(buf, sizeof buf, 2000), SerialDisconnected);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(1000))
      << "a hangup must be reported at once, not after the timeout";
  const uint8_t b = 0x88;
  EXPECT_THROW(port->write(&b, 1), SerialDisconnected);
}

TEST(SerialPort, BadPathNamesThePathAndTheCause) {
  try {
    SerialPort::open("/dev/tether-no-such-port", 9600);
    FAIL() << "no error";
  } catch (const SerialError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/tether-no-such-port"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file"), std::string::npos) << e.what();
  }
}

TEST(SerialPort, NotATerminalIsRefused) {
  try {
    SerialPort::open("/dev/null", 9600);
    FAIL() << "no error";
  } catch (const SerialError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/null"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not a terminal"), std::string::npos) << e.what();
  }
}

TEST(SerialPort, UnsupportedBaudIsNamed) {
  PtyPair pty;
  try {
    SerialPort::open(pty.slave_path(), 9601);
    FAIL() << "no error";
  } catch (const SerialError& e) {
    EXPECT_NE(std::string(e.what()).find("9601"), std::string::npos) << e.what();
  }
}

TEST(DeviceSimulator, AnswersRecordsAndDisconnects) {
  PlusOne sim;
  sim.start();
  auto port = SerialPort::open(sim.device_path(), 9600);
  const uint8_t out[] = {0x10, 0x20};
  port->write(out, 2);
  std::vector<uint8_t> got;
  uint8_t buf[8];
  while (got.size() < 2) {
    const size_t n = port->read(buf, sizeof buf, 1000);
    ASSERT_GT(n, 0u);
    got.insert(got.end(), buf, buf + n);
  }
  EXPECT_EQ(got, (std::vector<uint8_t>{0x11, 0x21}));
  EXPECT_EQ(sim.received(), (std::vector<uint8_t>{0x10, 0x20}));

  sim.set_garble(true);
  port->write(out, 1);
  ASSERT_EQ(port->read(buf, 1, 1000), 1u);
  EXPECT_EQ(buf[0], 0x11 ^ 0xFF);

  sim.set_garble(false);
  sim.set_silent(true);
  port->write(out, 1);
  EXPECT_EQ(port->read(buf, 1, 100), 0u);

  sim.disconnect();
  EXPECT_THROW(port->read(buf, 1, 1000), SerialDisconnected);
}

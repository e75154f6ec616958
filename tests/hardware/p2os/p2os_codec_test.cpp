// The P2OS codec against packets worked out by hand from the Pioneer operations manual: header
// 0xFA 0xFB, byte count = data + 2, checksum = byte pairs summed as big-endian 16-bit words,
// an odd last byte XORed in, sent high byte first; integer arguments low byte first.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tether/p2os/packet.hpp"
#include "tether/p2os/sip.hpp"

using namespace tether::p2os;
using Bytes = std::vector<uint8_t>;

TEST(P2osChecksum, HandComputed) {
  EXPECT_EQ(checksum(Bytes{0x00}.data(), 1), 0x0000);
  EXPECT_EQ(checksum(Bytes{0x01}.data(), 1), 0x0001);
  // 0x043B + 0x0100 = 0x053B
  EXPECT_EQ(checksum(Bytes{0x04, 0x3B, 0x01, 0x00}.data(), 4), 0x053B);
  // 0xFFFF + 0x0002 = 0x10001: the carry is dropped
  EXPECT_EQ(checksum(Bytes{0xFF, 0xFF, 0x00, 0x02}.data(), 4), 0x0001);
  // 0x1234, then 0x56 XORed into the low byte: 0x1262
  EXPECT_EQ(checksum(Bytes{0x12, 0x34, 0x56}.data(), 3), 0x1262);
}

TEST(P2osCommands, HandshakeBytes) {
  EXPECT_EQ(command(kSync0), (Bytes{0xFA, 0xFB, 0x03, 0x00, 0x00, 0x00}));
  EXPECT_EQ(command(kSync1), (Bytes{0xFA, 0xFB, 0x03, 0x01, 0x00, 0x01}));
  EXPECT_EQ(command(kSync2), (Bytes{0xFA, 0xFB, 0x03, 0x02, 0x00, 0x02}));
  // OPEN, PULSE and CLOSE share SYNC1's, SYNC0's and SYNC2's numbers.
  EXPECT_EQ(command(kOpen), command(kSync1));
  EXPECT_EQ(command(kPulse), command(kSync0));
  EXPECT_EQ(command(kClose), command(kSync2));
}

TEST(P2osCommands, IntegerArguments) {
  EXPECT_EQ(command_int(kEnable, 1), (Bytes{0xFA, 0xFB, 0x06, 0x04, 0x3B, 0x01, 0x00, 0x05, 0x3B}));
  // VEL 300 mm/s: 300 = 0x012C; 0x0B3B + 0x2C01 = 0x373C
  EXPECT_EQ(command_int(kVel, 300), (Bytes{0xFA, 0xFB, 0x06, 0x0B, 0x3B, 0x2C, 0x01, 0x37, 0x3C}));
  // VEL -300: negative type 0x1B, magnitude; 0x0B1B + 0x2C01 = 0x371C
  EXPECT_EQ(command_int(kVel, -300), (Bytes{0xFA, 0xFB, 0x06, 0x0B, 0x1B, 0x2C, 0x01, 0x37, 0x1C}));
  // RVEL -20 deg/s: 0x151B + 0x1400 = 0x291B
  EXPECT_EQ(command_int(kRvel, -20), (Bytes{0xFA, 0xFB, 0x06, 0x15, 0x1B, 0x14, 0x00, 0x29, 0x1B}));
  EXPECT_EQ(command_int(kRvel, 0), (Bytes{0xFA, 0xFB, 0x06, 0x15, 0x3B, 0x00, 0x00, 0x15, 0x3B}));
  EXPECT_THROW(command_int(kVel, 40000), std::invalid_argument);
  EXPECT_THROW(command_int(kVel, -32768), std::invalid_argument);
}

TEST(P2osCommands, StringArgument) {
  // 0x10 0x2B, length 2, "ab": 0x102B + 0x0261 = 0x128C, then 0x62 XORed: 0x12EE
  EXPECT_EQ(command_string(0x10, "ab"),
            (Bytes{0xFA, 0xFB, 0x07, 0x10, 0x2B, 0x02, 0x61, 0x62, 0x12, 0xEE}));
  EXPECT_NO_THROW(command_string(0x10, std::string(195, 'x')));
  EXPECT_THROW(command_string(0x10, std::string(196, 'x')), std::invalid_argument);
  EXPECT_THROW(frame(Bytes{}), std::invalid_argument);
}

namespace {

void put16(Bytes& d, int v) {
  d.push_back(static_cast<uint8_t>(v & 0xFF));
  d.push_back(static_cast<uint8_t>((v >> 8) & 0xFF));
}

// A standard SIP's data, laid out as in the manual.
Bytes sip_data(int xpos, int ypos, int th, int lvel, int rvel, int battery, bool lstall = false,
               uint8_t type = 0x33) {
  Bytes d{type};
  put16(d, xpos);
  put16(d, ypos);
  put16(d, th);
  put16(d, lvel);
  put16(d, rvel);
  d.push_back(static_cast<uint8_t>(battery));
  d.push_back(lstall ? 0x01 : 0x00);
  d.push_back(0x00);
  put16(d, 0);       // control
  put16(d, 0x0001);  // flags: motors enabled
  d.push_back(0);    // compass
  d.push_back(0);    // sonar count
  for (int i = 0; i < 5; ++i) d.push_back(0);
  return d;
}

std::vector<Bytes> read_all(PacketReader& r) {
  std::vector<Bytes> out;
  Bytes d;
  while (r.next(d)) out.push_back(d);
  return out;
}

}  // namespace

TEST(P2osSip, ParsesFieldsWithTheModelsFactors) {
  // Hand-written bytes: type 0x33, XPOS 1000 (e8 03), YPOS 0xfff0 (only its 15 ls-bits
  // count: 0x7ff0 = -16), THPOS 1024 (a quarter turn), L VEL 100, R VEL 300, 12.3 V, left stall.
  const Bytes d = {0x33, 0xE8, 0x03, 0xF0, 0xFF, 0x00, 0x04, 0x64, 0x00, 0x2C, 0x01, 0x7B, 0x01,
                   0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0,    0,    0,    0,    0};
  auto s = parse_sip(d);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->xpos, 1000);
  EXPECT_EQ(s->ypos, 0x7FF0);
  EXPECT_EQ(s->thpos, 1024);
  EXPECT_EQ(s->lvel, 100);
  EXPECT_EQ(s->rvel, 300);
  EXPECT_EQ(s->battery_dv, 123);
  EXPECT_TRUE(s->left_stall);
  EXPECT_FALSE(s->right_stall);
  EXPECT_TRUE(s->moving());
  EXPECT_TRUE(s->motors_enabled());

  const RobotModel* p2dx = find_model("P2DX");
  ASSERT_TRUE(p2dx);
  Odometry odo(*p2dx);
  odo.update(*s);
  EXPECT_NEAR(odo.x_m(), 1000 * 0.840 / 1000, 1e-9);
  EXPECT_NEAR(odo.y_m(), -16 * 0.840 / 1000, 1e-9);
  EXPECT_NEAR(odo.theta_rad(), 1024 * 0.001534, 1e-9);  // ~pi/2
  EXPECT_NEAR(odo.linear_mps(), 0.2, 1e-9);
  EXPECT_NEAR(odo.angular_radps(), (300 - 100) / 2.0 * 0.0056, 1e-9);

  // A heading past half a turn reads as negative: (-pi, pi].
  odo.update(*parse_sip(sip_data(1000, 0x7FF0, 3072, 0, 0, 120)));
  EXPECT_NEAR(odo.theta_rad(), 3072 * 0.001534 - 2 * M_PI, 1e-9);
}

TEST(P2osSip, ShortOrOtherPacketsAreRefused) {
  std::string why;
  Bytes d = sip_data(0, 0, 0, 0, 0, 120);
  d.resize(19);
  EXPECT_FALSE(parse_sip(d, &why));
  EXPECT_NE(why.find("19 data bytes"), std::string::npos) << why;
  EXPECT_FALSE(parse_sip(Bytes{0x20, 1, 2}, &why));
  EXPECT_FALSE(parse_sip(Bytes{}, &why));
}

TEST(P2osSip, PositionWrapsAround15Bits) {
  const RobotModel m = *find_model("p3dx-sh");  // 1 mm per unit
  Odometry odo(m);
  odo.update(*parse_sip(sip_data(32700, 5, 0, 0, 0, 120)));  // first: signed 15-bit, -68 mm
  EXPECT_NEAR(odo.x_m(), -0.068, 1e-9);
  odo.update(*parse_sip(sip_data(100, 5, 0, 0, 0, 120)));  // forward across the roll-over
  EXPECT_NEAR(odo.x_m(), 0.100, 1e-9);
  // Forward 30 m in steps of 400 mm: past the 32.767 m range, never jumping back.
  int raw = 100;
  for (int i = 0; i < 75; ++i) {
    raw = (raw + 400) & 0x7FFF;
    odo.update(*parse_sip(sip_data(raw, 5, 0, 0, 0, 120)));
  }
  EXPECT_NEAR(odo.x_m(), 30.1, 1e-9);
  // And back again.
  for (int i = 0; i < 75; ++i) {
    raw = (raw - 400) & 0x7FFF;
    odo.update(*parse_sip(sip_data(raw, 5, 0, 0, 0, 120)));
  }
  EXPECT_NEAR(odo.x_m(), 0.1, 1e-9);
  EXPECT_EQ(wrap15_delta(32767, 0), 1);
  EXPECT_EQ(wrap15_delta(0, 32767), -1);
  EXPECT_EQ(wrap15_delta(100, 200), 100);
}

TEST(P2osSync2, NamesTheRobot) {
  Bytes d{0x02};
  for (const char* s : {"Ada", "Pioneer", "p2dx"}) {
    for (const char* c = s; *c; ++c) d.push_back(static_cast<uint8_t>(*c));
    d.push_back(0);
  }
  auto id = parse_sync2(d);
  ASSERT_TRUE(id);
  EXPECT_EQ(id->name, "Ada");
  EXPECT_EQ(id->robot_class, "Pioneer");
  EXPECT_EQ(id->subclass, "p2dx");
  d.pop_back();  // the subclass without its NUL
  EXPECT_FALSE(parse_sync2(d));
  EXPECT_FALSE(parse_sync2(Bytes{0x01}));
  EXPECT_EQ(find_model("unknown-bot"), nullptr);
  EXPECT_NE(known_models().find("p3dx-sh"), std::string::npos);
}

TEST(P2osReader, RoundTripsByteByByte) {
  const Bytes a = frame(sip_data(10, 20, 30, 40, 50, 121));
  const Bytes b = command_int(kVel, -1234);
  Bytes stream = a;
  stream.insert(stream.end(), b.begin(), b.end());
  PacketReader r;
  std::vector<Bytes> got;
  Bytes d;
  for (uint8_t byte : stream) {
    r.feed(&byte, 1);
    while (r.next(d)) got.push_back(d);
  }
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0], sip_data(10, 20, 30, 40, 50, 121));
  EXPECT_EQ(got[1], (Bytes{kVel, kArgNegInt, 0xD2, 0x04}));  // 1234 = 0x04D2
  EXPECT_EQ(r.checksum_errors() + r.framing_errors() + r.skipped_bytes(), 0u);
}

TEST(P2osReader, CorruptChecksumAndGarbageAreRejectedAndResynchronised) {
  const Bytes good1 = frame(sip_data(1, 2, 3, 4, 5, 120));
  Bytes bad = frame(sip_data(9, 9, 9, 9, 9, 99));
  bad.back() ^= 0x01;  // wrong checksum
  const Bytes good2 = frame(sip_data(6, 7, 8, 9, 10, 119));
  Bytes stream = {0x00, 0x13, 0xFA, 0x42};  // noise, with a lone 0xFA
  stream.insert(stream.end(), good1.begin(), good1.end());
  stream.insert(stream.end(), bad.begin(), bad.end());
  stream.insert(stream.end(), {0xFA, 0xFB, 0x01, 0x77});  // count below 3: framing error
  stream.insert(stream.end(), {0xFA, 0xFB, 0xC9});        // count above 200: framing error
  stream.insert(stream.end(), good2.begin(), good2.end());
  PacketReader r;
  r.feed(stream.data(), stream.size());
  auto got = read_all(r);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0], sip_data(1, 2, 3, 4, 5, 120));
  EXPECT_EQ(got[1], sip_data(6, 7, 8, 9, 10, 119));
  EXPECT_EQ(r.checksum_errors(), 1u);
  EXPECT_EQ(r.framing_errors(), 2u);
  EXPECT_GT(r.skipped_bytes(), 4u);
}

TEST(P2osReader, ALongCountFromNoiseDoesNotHoldBackTheNextPacket) {
  // 0xFA 0xFB 0xC8 would wait for 200 bytes; the good SIP right after it is read at once.
  Bytes stream = {0xFA, 0xFB, 0xC8, 0x05};
  const Bytes good = frame(sip_data(1, 2, 3, 4, 5, 120));
  stream.insert(stream.end(), good.begin(), good.end());
  PacketReader r;
  r.feed(stream.data(), stream.size());
  auto got = read_all(r);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], sip_data(1, 2, 3, 4, 5, 120));
  EXPECT_EQ(r.framing_errors(), 1u);
}

TEST(P2osReader, RandomBytesNeverCrashAndGoodPacketsStillComeThrough) {
  std::mt19937 rng(7);
  PacketReader r;
  size_t good = 0;
  Bytes d;
  for (int round = 0; round < 200; ++round) {
    Bytes noise(rng() % 64);
    for (auto& b : noise) b = static_cast<uint8_t>(rng() % 4 == 0 ? 0xFA + rng() % 2 : rng());
    r.feed(noise.data(), noise.size());
    while (r.next(d)) {
    }
    const Bytes p = frame(sip_data(round, 0, 0, 0, 0, 120));
    r.feed(p.data(), p.size());
    while (r.next(d))
      if (d == sip_data(round, 0, 0, 0, 0, 120)) ++good;
  }
  // Noise may swallow a packet now and then (a stray header whose count covers it), never many.
  EXPECT_GE(good, 180u);
  EXPECT_LT(r.pending(), 210u);
}

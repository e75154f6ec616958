// VISCA packets against the EVI-D30/D31 command list, byte for byte; replies and framing.
#include <gtest/gtest.h>

#include <cmath>

#include "tether/hw/visca.hpp"

namespace v = tether::hw::visca;
using Bytes = v::Bytes;

TEST(ViscaProtocol, CommandsAreTheManualsBytes) {
  EXPECT_EQ(v::address_set(), (Bytes{0x88, 0x30, 0x01, 0xFF}));
  EXPECT_EQ(v::if_clear_broadcast(), (Bytes{0x88, 0x01, 0x00, 0x01, 0xFF}));
  EXPECT_EQ(v::if_clear(1), (Bytes{0x81, 0x01, 0x00, 0x01, 0xFF}));
  EXPECT_EQ(v::pan_tilt_drive(1, v::PanDir::Left, v::TiltDir::Stop, 0x10, 0x08),
            (Bytes{0x81, 0x01, 0x06, 0x01, 0x10, 0x08, 0x01, 0x03, 0xFF}));
  EXPECT_EQ(v::pan_tilt_drive(2, v::PanDir::Right, v::TiltDir::Up, 0x18, 0x14),
            (Bytes{0x82, 0x01, 0x06, 0x01, 0x18, 0x14, 0x02, 0x01, 0xFF}));
  EXPECT_EQ(v::pan_tilt_drive(1, v::PanDir::Stop, v::TiltDir::Down, 0x01, 0x05),
            (Bytes{0x81, 0x01, 0x06, 0x01, 0x01, 0x05, 0x03, 0x02, 0xFF}));
  EXPECT_EQ(v::pan_tilt_stop(1), (Bytes{0x81, 0x01, 0x06, 0x01, 0x01, 0x01, 0x03, 0x03, 0xFF}));
  // Pan FC90h (-100 deg), tilt 012Ch (+25 deg): the ends of the EVI-D31's range.
  EXPECT_EQ(v::pan_tilt_absolute(1, 0x18, 0x14, -880, 300),
            (Bytes{0x81, 0x01, 0x06, 0x02, 0x18, 0x14, 0x0F, 0x0C, 0x09, 0x00, 0x00, 0x01, 0x02,
                   0x0C, 0xFF}));
  EXPECT_EQ(v::pan_tilt_relative(1, 0x05, 0x03, 88, -1),
            (Bytes{0x81, 0x01, 0x06, 0x03, 0x05, 0x03, 0x00, 0x00, 0x05, 0x08, 0x0F, 0x0F, 0x0F,
                   0x0F, 0xFF}));
  EXPECT_EQ(v::pan_tilt_home(1), (Bytes{0x81, 0x01, 0x06, 0x04, 0xFF}));
  EXPECT_EQ(v::pan_tilt_reset(1), (Bytes{0x81, 0x01, 0x06, 0x05, 0xFF}));
  EXPECT_EQ(v::zoom_stop(1), (Bytes{0x81, 0x01, 0x04, 0x07, 0x00, 0xFF}));
  EXPECT_EQ(v::zoom_tele(1), (Bytes{0x81, 0x01, 0x04, 0x07, 0x02, 0xFF}));
  EXPECT_EQ(v::zoom_wide(1), (Bytes{0x81, 0x01, 0x04, 0x07, 0x03, 0xFF}));
  EXPECT_EQ(v::zoom_tele(1, 7), (Bytes{0x81, 0x01, 0x04, 0x07, 0x27, 0xFF}));
  EXPECT_EQ(v::zoom_wide(1, 2), (Bytes{0x81, 0x01, 0x04, 0x07, 0x32, 0xFF}));
  EXPECT_EQ(v::zoom_direct(1, 0x3FF),
            (Bytes{0x81, 0x01, 0x04, 0x47, 0x00, 0x03, 0x0F, 0x0F, 0xFF}));
  EXPECT_EQ(v::pan_tilt_position_inquiry(1), (Bytes{0x81, 0x09, 0x06, 0x12, 0xFF}));
  EXPECT_EQ(v::zoom_position_inquiry(1), (Bytes{0x81, 0x09, 0x04, 0x47, 0xFF}));
  EXPECT_EQ(v::command_cancel(1, 2), (Bytes{0x81, 0x22, 0xFF}));
}

TEST(ViscaProtocol, OutOfRangeParametersAreRefused) {
  EXPECT_THROW(v::pan_tilt_drive(1, v::PanDir::Left, v::TiltDir::Stop, 0x19, 1),
               v::ViscaRangeError);
  EXPECT_THROW(v::pan_tilt_drive(1, v::PanDir::Left, v::TiltDir::Stop, 1, 0x15),
               v::ViscaRangeError);
  EXPECT_THROW(v::pan_tilt_drive(1, v::PanDir::Left, v::TiltDir::Stop, 0, 1), v::ViscaRangeError);
  EXPECT_THROW(v::pan_tilt_absolute(1, 1, 1, 881, 0), v::ViscaRangeError);
  EXPECT_THROW(v::pan_tilt_absolute(1, 1, 1, 0, -301), v::ViscaRangeError);
  EXPECT_THROW(v::zoom_direct(1, 0x400), v::ViscaRangeError);
  EXPECT_THROW(v::zoom_tele(1, 8), v::ViscaRangeError);
  EXPECT_THROW(v::pan_tilt_home(0), v::ViscaRangeError);
  EXPECT_THROW(v::pan_tilt_home(8), v::ViscaRangeError);
  try {
    v::pan_tilt_drive(1, v::PanDir::Left, v::TiltDir::Stop, 0x19, 1);
  } catch (const v::ViscaRangeError& e) {
    EXPECT_NE(std::string(e.what()).find("pan speed 25"), std::string::npos) << e.what();
  }
}

TEST(ViscaProtocol, EviD31Units) {
  EXPECT_EQ(v::pan_counts_from_deg(100), 880);
  EXPECT_EQ(v::pan_counts_from_deg(-100), -880);
  EXPECT_EQ(v::pan_counts_from_deg(10), 88);    // the manual: 88 steps turn 10 degrees
  EXPECT_EQ(v::pan_counts_from_deg(170), 880);  // clamped to the mechanism
  EXPECT_EQ(v::tilt_counts_from_deg(25), 300);
  EXPECT_EQ(v::tilt_counts_from_deg(-30), -300);
  EXPECT_DOUBLE_EQ(v::pan_deg_from_counts(-880), -100);
  EXPECT_DOUBLE_EQ(v::tilt_deg_from_counts(0x12C), 25);
  EXPECT_EQ(v::pan_speed_for(80), 0x18);
  EXPECT_EQ(v::pan_speed_for(300), 0x18);
  EXPECT_EQ(v::pan_speed_for(-10), 3);  // 3 * 80/24 = 10 deg/s
  EXPECT_EQ(v::pan_speed_for(1), 0);    // under half a step: stop
  EXPECT_EQ(v::tilt_speed_for(50), 0x14);
  EXPECT_EQ(v::tilt_speed_for(12.5), 5);
  EXPECT_EQ(v::pan_speed_for(80, 0x0A), 0x0A);
  EXPECT_THROW(v::pan_counts_from_deg(NAN), v::ViscaRangeError);
}

TEST(ViscaProtocol, RepliesAreParsed) {
  v::Reply r = v::parse_reply({0x90, 0x41, 0xFF});
  EXPECT_EQ(r.kind, v::ReplyKind::Ack);
  EXPECT_EQ(r.address, 1);
  EXPECT_EQ(r.socket, 1);
  r = v::parse_reply({0xA0, 0x52, 0xFF});
  EXPECT_EQ(r.kind, v::ReplyKind::Completion);
  EXPECT_EQ(r.address, 2);
  EXPECT_EQ(r.socket, 2);
  struct {
    uint8_t code;
    const char* name;
  } errors[] = {{0x02, "syntax error"},
                {0x03, "command buffer full"},
                {0x04, "command cancelled"},
                {0x05, "no socket"},
                {0x41, "command not executable"}};
  for (auto e : errors) {
    r = v::parse_reply({0x90, 0x61, e.code, 0xFF});
    EXPECT_EQ(r.kind, v::ReplyKind::Error);
    EXPECT_EQ(r.error, e.code);
    EXPECT_NE(v::error_name(r.error).find(e.name), std::string::npos) << v::error_name(r.error);
  }
  r = v::parse_reply({0x90, 0x50, 0x0F, 0x0C, 0x09, 0x00, 0x00, 0x01, 0x02, 0x0C, 0xFF});
  EXPECT_EQ(r.kind, v::ReplyKind::Inquiry);
  const v::PanTiltCounts pt = v::decode_pan_tilt_position(r);
  EXPECT_EQ(pt.pan, -880);
  EXPECT_EQ(pt.tilt, 300);
  r = v::parse_reply({0x90, 0x50, 0x00, 0x03, 0x0F, 0x0F, 0xFF});
  EXPECT_EQ(v::decode_zoom_position(r), 0x3FF);
  EXPECT_THROW(v::decode_pan_tilt_position(r), v::ViscaFramingError);  // a zoom answer
  r = v::parse_reply({0x88, 0x30, 0x02, 0xFF});
  EXPECT_EQ(r.kind, v::ReplyKind::AddressSet);
  EXPECT_EQ(r.next_address, 2);
  EXPECT_EQ(v::parse_reply({0x88, 0x01, 0x00, 0x01, 0xFF}).kind, v::ReplyKind::IfClear);
  EXPECT_EQ(v::parse_reply({0x90, 0x38, 0xFF}).kind, v::ReplyKind::NetworkChange);
}

TEST(ViscaProtocol, MalformedRepliesAreRejectedWithTheirBytes) {
  const Bytes bad[] = {
      {0x90, 0xFF},        // too short
      {0x10, 0x41, 0xFF},  // no header
      {0x91, 0x41, 0xFF},  // addressed to a camera, not the controller
      {0x90, 0x71, 0xFF},  // no such reply type
      {0x90, 0x50, 0x1F, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xFF},  // not nibbles
      {0x90, 0xC1, 0x41, 0xFF},                                            // bit 7 inside
  };
  for (const Bytes& b : bad) {
    try {
      v::Reply r = v::parse_reply(b);
      if (r.kind == v::ReplyKind::Inquiry) v::decode_pan_tilt_position(r);
      ADD_FAILURE() << "accepted " << v::hex(b);
    } catch (const v::ViscaFramingError& e) {
      EXPECT_NE(std::string(e.what()).find(v::hex(b)), std::string::npos) << e.what();
    }
  }
}

TEST(ViscaProtocol, ReaderSplitsAStreamAndSkipsJunk) {
  v::ReplyReader rd;
  const Bytes stream = {0x90, 0x41, 0xFF, 0x12, 0x34, 0xFF, 0x90, 0x51};
  rd.push(stream.data(), stream.size());
  auto r = rd.next();
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, v::ReplyKind::Ack);
  try {
    rd.next();
    FAIL() << "junk accepted";
  } catch (const v::ViscaFramingError& e) {
    EXPECT_NE(std::string(e.what()).find("12 34 FF"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(rd.next());  // half a packet: wait for the rest
  const uint8_t ff = 0xFF;
  rd.push(&ff, 1);
  r = rd.next();
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, v::ReplyKind::Completion);

  // A header followed by 17 bytes and no FF: a framing error, not an endless buffer.
  Bytes lng(18, 0x01);
  lng[0] = 0x90;
  rd.push(lng.data(), lng.size());
  EXPECT_THROW(rd.next(), v::ViscaFramingError);
  EXPECT_EQ(rd.buffered(), 0u);
}

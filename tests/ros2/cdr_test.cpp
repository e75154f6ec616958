// The XCDR1 writer and reader (framework/msgs/include/tether/cdr.hpp): alignment counted from the end of
// the encapsulation header, strings, sequences and arrays, big-endian samples, and the errors
// for every way a sample can lie.
#include <tether/cdr.hpp>
#include "error_of.hpp"

#include <gtest/gtest.h>

#include <limits>

using tether::CodecError;
using tether::cdr::Reader;
using tether::cdr::Writer;

namespace {

std::string bytes(std::initializer_list<int> v) {
  std::string s;
  for (int b : v) s.push_back(static_cast<char>(b));
  return s;
}


}  // namespace

TEST(Cdr, WriterStartsWithTheLittleEndianHeaderAndAlignsFromItsEnd) {
  Writer w;
  w.u8(1);     // offset 0 (after the header)
  w.u32(2);    // padded to 4
  w.u8(3);     // 8
  w.f64(4.0);  // padded to 16
  w.u16(5);    // 24
  const std::string& d = w.data();
  ASSERT_EQ(d.size(), 4u + 26u);
  EXPECT_EQ(d.substr(0, 4), bytes({0, 1, 0, 0}));
  EXPECT_EQ(d.substr(4, 8), bytes({1, 0, 0, 0, 2, 0, 0, 0}));
  EXPECT_EQ(d[12], 3);
  EXPECT_EQ(d.substr(13, 7), std::string(7, '\0'));  // padding up to offset 16
  double v;
  std::memcpy(&v, d.data() + 20, 8);
  EXPECT_EQ(v, 4.0);
  EXPECT_EQ(d.substr(28, 2), bytes({5, 0}));
}

TEST(Cdr, StringsCountTheirNulAndSequencesTheirElements) {
  Writer w;
  w.string("ab");
  w.string("");
  w.sequence(std::vector<double>{1.5});
  w.bytes("xyz", 3);
  const double arr[2] = {2, 3};
  w.array(arr, 2);
  Reader r(w.data(), "test/msg/T");
  EXPECT_EQ(w.data().substr(4, 7), bytes({3, 0, 0, 0, 'a', 'b', 0}));
  EXPECT_EQ(r.string("a"), "ab");
  EXPECT_EQ(r.string("b"), "");
  EXPECT_EQ(r.sequence<double>("c"), std::vector<double>{1.5});
  EXPECT_EQ(r.bytes("d"), "xyz");
  double back[2];
  r.array("e", back, 2);
  EXPECT_EQ(back[1], 3);
  EXPECT_EQ(r.remaining(), 0u);
}

TEST(Cdr, WriterRefusesStringsWithNul) {
  Writer w;
  EXPECT_NE(error_of([&] { w.string(std::string("a\0b", 3)); }).find("NUL"), std::string::npos);
}

TEST(Cdr, ReaderTakesBigEndianSamples) {
  // 00 00: CDR_BE; a uint32 7 then a float64 1.0, aligned from the header's end.
  const std::string s = bytes({0, 0, 0, 0, 0, 0, 0, 7, 0, 0, 0, 0, 0x3f, 0xf0, 0, 0, 0, 0, 0, 0});
  Reader r(s, "test/msg/T");
  EXPECT_TRUE(r.big_endian());
  EXPECT_EQ(r.u32("a"), 7u);
  EXPECT_EQ(r.f64("b"), 1.0);
}

TEST(Cdr, ReaderAcceptsAnEmptyStringWrittenAsLengthZero) {
  const std::string s = bytes({0, 1, 0, 0, 0, 0, 0, 0});  // a Reader views its sample
  Reader r(s, "test/msg/T");
  EXPECT_EQ(r.string("s"), "");
}

TEST(Cdr, WrongEncapsulationIsNamed) {
  const std::string e2 = error_of([] { Reader r(bytes({0, 7, 0, 0, 1}), "sensor_msgs/msg/Image"); });
  EXPECT_NE(e2.find("sensor_msgs/msg/Image"), std::string::npos) << e2;
  EXPECT_NE(e2.find("wrong encapsulation header 00 07"), std::string::npos) << e2;
  EXPECT_NE(e2.find("XCDR2"), std::string::npos) << e2;
  const std::string pl = error_of([] { Reader r(bytes({0, 3, 0, 0}), "x/msg/Y"); });
  EXPECT_NE(pl.find("PL_CDR"), std::string::npos) << pl;
  const std::string junk = error_of([] { Reader r(bytes({'{', '"', 'a', '"'}), "x/msg/Y"); });
  EXPECT_NE(junk.find("not a CDR encapsulation"), std::string::npos) << junk;
  const std::string shorter = error_of([] { Reader r(bytes({0, 1}), "x/msg/Y"); });
  EXPECT_NE(shorter.find("shorter than the 4-byte"), std::string::npos) << shorter;
}

TEST(Cdr, TruncationNamesOffsetAndField) {
  const std::string s = bytes({0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 9, 9});
  Reader r(s, "geometry_msgs/msg/Twist");
  EXPECT_EQ(r.u64("a"), 1u);
  const std::string e = error_of([&] { r.f64("linear.x"); });
  EXPECT_NE(e.find("geometry_msgs/msg/Twist: truncated at offset 12 reading field 'linear.x' "
                   "(float64, 8 bytes): 2 left (sample of 14 bytes)"),
            std::string::npos)
      << e;
  // The padding before an aligned field may be what is missing.
  const std::string s2 = bytes({0, 1, 0, 0, 1, 0, 0, 0, 9, 9});
  Reader r2(s2, "x/msg/Y");
  r2.u32("a");
  const std::string e2 = error_of([&] { r2.f64("b"); });
  EXPECT_NE(e2.find("truncated at offset 8 reading field 'b': 4 bytes of alignment padding"),
            std::string::npos)
      << e2;
}

TEST(Cdr, SequenceLengthPastTheEndIsRefusedBeforeAnyAllocation) {
  Writer w;
  w.u32(0xffffffffu);  // 4 G elements, nothing after
  Reader r(w.data(), "nav_msgs/msg/Path");
  const std::string e = error_of([&] { r.sequence<double>("poses"); });
  EXPECT_NE(e.find("sequence 'poses' length 4294967295"), std::string::npos) << e;
  EXPECT_NE(e.find("past the end"), std::string::npos) << e;
  Reader r2(w.data(), "x/msg/Y");
  EXPECT_NE(error_of([&] { r2.bytes("data"); }).find("past the end"), std::string::npos);
}

TEST(Cdr, StringPastTheEndOrWithoutNulIsRefused) {
  Writer w;
  w.u32(100);
  w.raw("abc", 3);
  Reader r(w.data(), "x/msg/Y");
  EXPECT_NE(error_of([&] { r.string("encoding"); }).find("string 'encoding' of length 100"),
            std::string::npos);
  Writer w2;
  w2.u32(3);
  w2.raw("abc", 3);
  Reader r2(w2.data(), "x/msg/Y");
  const std::string e = error_of([&] { r2.string("frame_id"); });
  EXPECT_NE(e.find("missing its terminating NUL"), std::string::npos) << e;
}

TEST(Cdr, EveryPrefixOfASampleIsACodecErrorNeverACrash) {
  Writer w;
  w.i32(-5);
  w.string("frame");
  w.u8(1);
  w.sequence(std::vector<double>{1, 2, 3});
  w.string("tail");
  const std::string full = w.data();
  for (size_t n = 0; n < full.size(); ++n) {
    SCOPED_TRACE(n);
    error_of([&] {
      Reader r(std::string_view(full).substr(0, n), "x/msg/Y");
      r.i32("a");
      r.string("b");
      r.u8("c");
      r.sequence<double>("d");
      r.string("e");
    });
  }
}

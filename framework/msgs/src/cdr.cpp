#include "tether/cdr.hpp"

#include <fmt/format.h>

#include <limits>

namespace tether::cdr {

static_assert(sizeof(double) == 8 && sizeof(float) == 4, "IEEE 754 floats expected");
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "the CDR writer assumes a little-endian host"
#endif

namespace {
// Alignment counts from the end of the 4-byte encapsulation header.
constexpr std::size_t kOrigin = 4;

std::size_t padding(std::size_t pos, std::size_t n) {
  const std::size_t rel = (pos - kOrigin) % n;
  return rel == 0 ? 0 : n - rel;
}
}  // namespace

Writer::Writer(std::size_t reserve) {
  buf_.reserve(reserve + 4);
  buf_.append(kHeaderLE, 4);
}

void Writer::align(std::size_t n) { buf_.append(padding(buf_.size(), n), '\0'); }

void Writer::string(std::string_view s) {
  if (s.find('\0') != std::string_view::npos)
    throw CodecError(fmt::format("a string field holds a NUL byte at {} ('{}'): CDR strings "
                                 "end at the first NUL, so it cannot be sent",
                                 s.find('\0'), s.substr(0, s.find('\0'))));
  if (s.size() >= std::numeric_limits<uint32_t>::max())
    throw CodecError(fmt::format("a string of {} bytes is longer than CDR can count", s.size()));
  u32(static_cast<uint32_t>(s.size() + 1));
  buf_.append(s.data(), s.size());
  buf_.push_back('\0');
}

void Writer::sequence_length(std::size_t n) {
  if (n > std::numeric_limits<uint32_t>::max())
    throw CodecError(fmt::format("a sequence of {} elements is longer than CDR can count", n));
  u32(static_cast<uint32_t>(n));
}

void Writer::bytes(const void* data, std::size_t n) {
  sequence_length(n);
  buf_.append(static_cast<const char*>(data), n);
}

Reader::Reader(std::string_view sample, std::string what) : data_(sample), what_(std::move(what)) {
  if (data_.size() < 4)
    throw CodecError(fmt::format("{}: a sample of {} bytes is shorter than the 4-byte CDR "
                                 "encapsulation header",
                                 what_, data_.size()));
  const auto b0 = static_cast<uint8_t>(data_[0]), b1 = static_cast<uint8_t>(data_[1]);
  if (b0 == 0x00 && b1 == 0x01) {
    swap_ = false;
  } else if (b0 == 0x00 && b1 == 0x00) {
    swap_ = true;
  } else {
    const char* name = nullptr;
    if (b0 == 0x00) {
      switch (b1) {
        case 0x02: case 0x03: name = "PL_CDR (XCDR1 parameter list, mutable types)"; break;
        case 0x06: case 0x07: name = "PLAIN_CDR2 (XCDR2)"; break;
        case 0x08: case 0x09: name = "DELIMITED_CDR2 (XCDR2, appendable types)"; break;
        case 0x0a: case 0x0b: name = "PL_CDR2 (XCDR2, mutable types)"; break;
        default: break;
      }
    }
    throw CodecError(fmt::format(
        "{}: wrong encapsulation header {:02x} {:02x} ({}): ROS 2 samples are XCDR1 "
        "CDR_LE (00 01) or CDR_BE (00 00)",
        what_, b0, b1, name ? name : "not a CDR encapsulation"));
  }
}

bool Reader::boolean(const char* field) {
  const uint8_t v = u8(field);
  // ROS writes 0 or 1; anything else is read as true, as the C++ and Python ROS readers do.
  return v != 0;
}

std::string Reader::string(const char* field) {
  const std::size_t at = pos_;
  const uint32_t n = u32(field);
  if (n == 0) return {};  // some writers send an empty string as length 0, with no NUL
  if (n > remaining())
    fail(fmt::format("string '{}' of length {} (at byte {}) runs past the end: {} bytes left",
                     field, n, at, remaining()));
  const char* p = data_.data() + pos_;
  if (p[n - 1] != '\0')
    fail(fmt::format("string '{}' of length {} (at byte {}) is missing its terminating NUL", field,
                     n, at));
  pos_ += n;
  return std::string(p, n - 1);
}

std::size_t Reader::sequence_length(const char* field, std::size_t min_element_size) {
  const std::size_t at = pos_;
  const uint32_t n = u32(field);
  if (min_element_size == 0) min_element_size = 1;
  // The first element may be padded to its alignment; every element needs its size.
  if (n > 0) {
    const bool primitive = min_element_size == 2 || min_element_size == 4 || min_element_size == 8;
    const std::size_t pad = primitive ? padding(pos_, min_element_size) : 0;
    if (pad > remaining() || static_cast<uint64_t>(n) > (remaining() - pad) / min_element_size)
      fail(fmt::format("sequence '{}' length {} (at byte {}) is past the end: its elements "
                       "need at least {} bytes, {} are left",
                       field, n, at, static_cast<uint64_t>(n) * min_element_size + pad,
                       remaining()));
  }
  return n;
}

std::string_view Reader::bytes(const char* field) {
  const std::size_t n = sequence_length(field, 1);
  std::string_view v = data_.substr(pos_, n);
  pos_ += n;
  return v;
}

void Reader::fail(const std::string& message) const {
  throw CodecError(fmt::format("{}: {} (sample of {} bytes)", what_, message, data_.size()));
}

void Reader::swap_bytes(char* p, std::size_t n) {
  for (std::size_t i = 0; i < n / 2; ++i) std::swap(p[i], p[n - 1 - i]);
}

void Reader::align(std::size_t n, const char* field) {
  const std::size_t pad = padding(pos_, n);
  if (pad > remaining())
    fail(fmt::format("truncated at offset {} reading field '{}': {} bytes of alignment padding "
                     "needed, {} left",
                     pos_, field, pad, remaining()));
  pos_ += pad;
}

void Reader::need(std::size_t n, const char* field, const char* reading) {
  if (n > remaining())
    fail(fmt::format("truncated at offset {} reading field '{}' ({}, {} bytes): {} left", pos_,
                     field, reading, n, remaining()));
}

}  // namespace tether::cdr

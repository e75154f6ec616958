// CDR (OMG XCDR1, "plain CDR" version 1) as ROS 2 puts it on the wire and in rosbag2: a 4-byte
// encapsulation header (00 01 = little-endian, then two option bytes), then each field at an
// offset aligned to its own size (8 at most), counted from the end of that header. Strings are
// a uint32 length that counts the terminating NUL, the bytes and the NUL; sequences a uint32
// count and their elements; fixed arrays only their elements.
//
// The writer always writes little-endian (00 01 00 00). The reader takes little- and big-endian
// samples (00 01 and 00 00) and refuses every other encapsulation (XCDR2, parameter lists) by
// name. Every length is checked against the bytes left before it is used, so a truncated or
// lying sample is a tether::CodecError naming the offset, the field and what was wrong, never a
// read past the end or a huge allocation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <tether/message_registry.hpp>

namespace tether::cdr {

/// The encapsulation header of every sample this writer makes: CDR_LE, no options.
inline constexpr char kHeaderLE[4] = {0x00, 0x01, 0x00, 0x00};

class Writer {
 public:
  explicit Writer(std::size_t reserve = 64);

  void u8(uint8_t v) { put(v); }
  void i8(int8_t v) { put(v); }
  void boolean(bool v) { put(static_cast<uint8_t>(v ? 1 : 0)); }
  void u16(uint16_t v) { put(v); }
  void i16(int16_t v) { put(v); }
  void u32(uint32_t v) { put(v); }
  void i32(int32_t v) { put(v); }
  void u64(uint64_t v) { put(v); }
  void i64(int64_t v) { put(v); }
  void f32(float v) { put(v); }
  void f64(double v) { put(v); }

  /// uint32 length (bytes + NUL), the bytes, NUL. Throws CodecError for a string holding a NUL
  /// (CDR cannot carry it) or longer than a uint32 counts.
  void string(std::string_view s);
  /// A sequence's element count (uint32); the elements follow with their own calls.
  void sequence_length(std::size_t n);
  /// uint8[] / byte[]: count and the bytes.
  void bytes(const void* data, std::size_t n);
  /// Room for `n` more bytes (an image's data), so a large sample is not copied as it grows.
  void reserve(std::size_t n) { buf_.reserve(buf_.size() + n + 8); }
  /// Bytes appended as they are, with no alignment (a uint8[]'s data after its count).
  void raw(const void* data, std::size_t n) { buf_.append(static_cast<const char*>(data), n); }
  /// T[] of a primitive: count and the elements.
  template <class T>
  void sequence(const std::vector<T>& v) {
    sequence_length(v.size());
    for (const T& x : v) put(x);
  }
  /// T[N] of a primitive: the elements only (N is in the definition).
  template <class T>
  void array(const T* v, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) put(v[i]);
  }

  /// The sample so far, header included.
  const std::string& data() const { return buf_; }
  std::string take() { return std::move(buf_); }

 private:
  template <class T>
  void put(T v) {
    static_assert(std::is_arithmetic_v<T>, "CDR primitives only");
    align(sizeof(T));
    char raw[sizeof(T)];
    std::memcpy(raw, &v, sizeof(T));  // this build is little-endian (checked in cdr.cpp)
    buf_.append(raw, sizeof(T));
  }
  void align(std::size_t n);

  std::string buf_;
};

class Reader {
 public:
  /// Checks the encapsulation header; `what` (the ROS type) starts every error message.
  Reader(std::string_view sample, std::string what);

  uint8_t u8(const char* field) { return get<uint8_t>(field); }
  int8_t i8(const char* field) { return get<int8_t>(field); }
  bool boolean(const char* field);
  uint16_t u16(const char* field) { return get<uint16_t>(field); }
  int16_t i16(const char* field) { return get<int16_t>(field); }
  uint32_t u32(const char* field) { return get<uint32_t>(field); }
  int32_t i32(const char* field) { return get<int32_t>(field); }
  uint64_t u64(const char* field) { return get<uint64_t>(field); }
  int64_t i64(const char* field) { return get<int64_t>(field); }
  float f32(const char* field) { return get<float>(field); }
  double f64(const char* field) { return get<double>(field); }

  /// A string: its length must fit the bytes left and its last byte must be the NUL.
  std::string string(const char* field);
  /// A sequence's count, checked against the bytes left: each element takes at least
  /// `min_element_size` bytes (1 for a sequence of structs that may be small).
  std::size_t sequence_length(const char* field, std::size_t min_element_size);
  /// uint8[]: a view of the bytes inside the sample (valid while the sample is).
  std::string_view bytes(const char* field);
  template <class T>
  std::vector<T> sequence(const char* field) {
    const std::size_t n = sequence_length(field, sizeof(T));
    std::vector<T> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = get<T>(field);
    return v;
  }
  template <class T>
  void array(const char* field, T* out, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) out[i] = get<T>(field);
  }

  /// Offset of the next byte from the start of the sample (header included).
  std::size_t offset() const { return pos_; }
  std::size_t remaining() const { return data_.size() - pos_; }
  bool big_endian() const { return swap_; }
  const std::string& what() const { return what_; }

  /// A CodecError "<what>: <message> (at byte <offset> of <size>)".
  [[noreturn]] void fail(const std::string& message) const;

 private:
  template <class T>
  T get(const char* field) {
    static_assert(std::is_arithmetic_v<T>, "CDR primitives only");
    align(sizeof(T), field);
    need(sizeof(T), field, type_name<T>());
    char raw[sizeof(T)];
    std::memcpy(raw, data_.data() + pos_, sizeof(T));
    if (swap_) swap_bytes(raw, sizeof(T));
    pos_ += sizeof(T);
    T v;
    std::memcpy(&v, raw, sizeof(T));
    return v;
  }
  template <class T>
  static const char* type_name() {
    if constexpr (std::is_same_v<T, double>) return "float64";
    else if constexpr (std::is_same_v<T, float>) return "float32";
    else if constexpr (sizeof(T) == 1) return std::is_signed_v<T> ? "int8" : "uint8";
    else if constexpr (sizeof(T) == 2) return std::is_signed_v<T> ? "int16" : "uint16";
    else if constexpr (sizeof(T) == 4) return std::is_signed_v<T> ? "int32" : "uint32";
    else return std::is_signed_v<T> ? "int64" : "uint64";
  }
  static void swap_bytes(char* p, std::size_t n);
  void align(std::size_t n, const char* field);
  /// Fails unless `n` bytes are left at the current offset.
  void need(std::size_t n, const char* field, const char* reading);

  std::string_view data_;
  std::string what_;
  std::size_t pos_ = 4;
  bool swap_ = false;
};

}  // namespace tether::cdr

// MCAP binary layout (https://mcap.dev/spec): magic, opcodes, little-endian primitives and the
// CRC-32 the format uses. Shared by the writer and the reader; not part of the public API.
#pragma once

#include <cstdint>
#include <cstring>
#include <map>
#include <string>

namespace tether::record::mcap {

/// "\x89MCAP0\r\n": starts and ends every file (version '0').
inline constexpr unsigned char kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
inline constexpr size_t kMagicSize = sizeof(kMagic);
/// opcode (1) + record length (8)
inline constexpr size_t kRecordPrefix = 9;

enum Opcode : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};
const char* opcode_name(uint8_t op);

/// CRC-32 (ISO-HDLC, zlib's): update with crc32_update(crc, ...) starting from 0.
uint32_t crc32_update(uint32_t crc, const void* data, size_t size);

/// Appends little-endian fields to a record body.
class RecordBuilder {
 public:
  void u8(uint8_t v) { buf_.push_back(static_cast<char>(v)); }
  void u16(uint16_t v) { le(v, 2); }
  void u32(uint32_t v) { le(v, 4); }
  void u64(uint64_t v) { le(v, 8); }
  void str(const std::string& s) { u32(static_cast<uint32_t>(s.size())); buf_ += s; }
  void bytes(const void* p, size_t n) { buf_.append(static_cast<const char*>(p), n); }
  void string_map(const std::map<std::string, std::string>& m);
  std::string& body() { return buf_; }
  /// opcode + length + body, ready to write.
  std::string record(uint8_t opcode) const;

 private:
  void le(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) buf_.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  }
  std::string buf_;
};

/// Reads fields from a record body; every read is bounds-checked and throws std::out_of_range
/// naming the field when the body is too short.
class FieldReader {
 public:
  FieldReader(const char* data, size_t size) : p_(data), n_(size) {}
  uint8_t u8(const char* field) { return static_cast<uint8_t>(take(1, field)[0]); }
  uint16_t u16(const char* field) { return static_cast<uint16_t>(le(2, field)); }
  uint32_t u32(const char* field) { return static_cast<uint32_t>(le(4, field)); }
  uint64_t u64(const char* field) { return le(8, field); }
  std::string str(const char* field);
  std::string bytes32(const char* field);  ///< uint32 length-prefixed
  std::map<std::string, std::string> string_map(const char* field);
  const char* take(size_t n, const char* field);
  size_t remaining() const { return n_ - pos_; }
  size_t position() const { return pos_; }

 private:
  uint64_t le(int n, const char* field);
  const char* p_;
  size_t n_;
  size_t pos_ = 0;
};

}  // namespace tether::record::mcap

#include "mcap_format.hpp"

#include <array>
#include <stdexcept>

namespace tether::record::mcap {

const char* opcode_name(uint8_t op) {
  switch (op) {
    case kHeader: return "Header";
    case kFooter: return "Footer";
    case kSchema: return "Schema";
    case kChannel: return "Channel";
    case kMessage: return "Message";
    case kChunk: return "Chunk";
    case kMessageIndex: return "MessageIndex";
    case kChunkIndex: return "ChunkIndex";
    case kAttachment: return "Attachment";
    case kAttachmentIndex: return "AttachmentIndex";
    case kStatistics: return "Statistics";
    case kMetadata: return "Metadata";
    case kMetadataIndex: return "MetadataIndex";
    case kSummaryOffset: return "SummaryOffset";
    case kDataEnd: return "DataEnd";
    default: return "unknown";
  }
}

namespace {
// Reflected polynomial 0xEDB88320, one table lookup per byte.
std::array<uint32_t, 256> make_crc_table() {
  std::array<uint32_t, 256> t{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}
}  // namespace

uint32_t crc32_update(uint32_t crc, const void* data, size_t size) {
  static const std::array<uint32_t, 256> table = make_crc_table();
  const auto* p = static_cast<const unsigned char*>(data);
  uint32_t c = ~crc;
  for (size_t i = 0; i < size; ++i) c = table[(c ^ p[i]) & 0xFF] ^ (c >> 8);
  return ~c;
}

void RecordBuilder::string_map(const std::map<std::string, std::string>& m) {
  RecordBuilder entries;
  for (const auto& [k, v] : m) {
    entries.str(k);
    entries.str(v);
  }
  u32(static_cast<uint32_t>(entries.body().size()));
  buf_ += entries.body();
}

std::string RecordBuilder::record(uint8_t opcode) const {
  RecordBuilder r;
  r.u8(opcode);
  r.u64(buf_.size());
  r.buf_ += buf_;
  return std::move(r.buf_);
}

const char* FieldReader::take(size_t n, const char* field) {
  if (n > n_ - pos_)
    throw std::out_of_range(std::string("field '") + field + "' needs " + std::to_string(n) +
                            " bytes, record has " + std::to_string(n_ - pos_) + " left");
  const char* p = p_ + pos_;
  pos_ += n;
  return p;
}

uint64_t FieldReader::le(int n, const char* field) {
  const auto* p = reinterpret_cast<const unsigned char*>(take(static_cast<size_t>(n), field));
  uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= static_cast<uint64_t>(p[i]) << (8 * i);
  return v;
}

std::string FieldReader::str(const char* field) {
  const uint32_t n = u32(field);
  const char* p = take(n, field);
  return std::string(p, n);
}

std::string FieldReader::bytes32(const char* field) { return str(field); }

std::map<std::string, std::string> FieldReader::string_map(const char* field) {
  const uint32_t n = u32(field);
  FieldReader entries(take(n, field), n);
  std::map<std::string, std::string> m;
  while (entries.remaining() > 0) {
    std::string k = entries.str(field);
    m[k] = entries.str(field);
  }
  return m;
}

}  // namespace tether::record::mcap

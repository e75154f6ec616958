#include "mcap_reader.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>
#include <new>
#include <sstream>

#include "mcap_format.hpp"

#ifdef TETHER_RECORD_HAVE_ZSTD
#include <zstd.h>
#endif
#ifdef TETHER_RECORD_HAVE_LZ4
#include <lz4frame.h>
#endif

namespace tether::record {

using namespace mcap;

namespace {

// A record that cannot be what it claims; the scan stops before it.
struct Corrupt : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string at(uint64_t offset) { return " at byte " + std::to_string(offset); }

std::string bytes_text(uint64_t n) {
  if (n >= (uint64_t{1} << 30) && n % (uint64_t{1} << 30) == 0)
    return std::to_string(n) + " bytes (" + std::to_string(n >> 30) + " GiB)";
  return std::to_string(n) + " bytes";
}

const char* supported_compressions() {
#if defined(TETHER_RECORD_HAVE_ZSTD) && defined(TETHER_RECORD_HAVE_LZ4)
  return "none, lz4 and zstd";
#elif defined(TETHER_RECORD_HAVE_ZSTD)
  return "none and zstd";
#elif defined(TETHER_RECORD_HAVE_LZ4)
  return "none and lz4";
#else
  return "only none";
#endif
}

bool compression_supported(const std::string& c) {
#ifdef TETHER_RECORD_HAVE_ZSTD
  if (c == "zstd") return true;
#endif
#ifdef TETHER_RECORD_HAVE_LZ4
  if (c == "lz4") return true;
#endif
  (void)c;
  return false;
}

// Refuses a declared uncompressed size no chunk of `stored` compressed bytes can have, before
// anything is allocated for it.
void check_chunk_size(const std::string& compression, uint64_t uncompressed, uint64_t stored) {
  if (uncompressed > McapLimits::kMaxChunkBytes)
    throw Corrupt("chunk declares " + bytes_text(uncompressed) +
                  " uncompressed, over this reader's limit of " +
                  bytes_text(McapLimits::kMaxChunkBytes) + " per chunk");
  const uint64_t ratio =
      compression == "lz4" ? McapLimits::kMaxLz4Ratio : McapLimits::kMaxZstdRatio;
  // stored <= McapLimits::kMaxRecordBytes (the Chunk record was read whole): no overflow.
  if (uncompressed > ratio * stored + 64)
    throw Corrupt("chunk declares " + bytes_text(uncompressed) + " uncompressed for " +
                  bytes_text(stored) + " of " + compression + " data, which expands at most " +
                  std::to_string(ratio) + " times");
}

// Decompresses a chunk's records to exactly their declared size (checked before).
std::string decompress(const std::string& compression, const char* src, uint64_t n,
                       uint64_t size) {
  std::string out(size, '\0');
#ifdef TETHER_RECORD_HAVE_ZSTD
  if (compression == "zstd") {
    const size_t got = ZSTD_decompress(out.data(), out.size(), src, n);
    if (ZSTD_isError(got))
      throw Corrupt("zstd chunk does not decompress to its " + std::to_string(size) +
                    " bytes: " + ZSTD_getErrorName(got));
    if (got != size)
      throw Corrupt("zstd chunk does not decompress to its " + std::to_string(size) +
                    " bytes (it gives " + std::to_string(got) + ")");
    return out;
  }
#endif
#ifdef TETHER_RECORD_HAVE_LZ4
  if (compression == "lz4") {
    LZ4F_dctx* ctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION)))
      throw std::bad_alloc();
    const std::unique_ptr<LZ4F_dctx, size_t (*)(LZ4F_dctx*)> owner(
        ctx, LZ4F_freeDecompressionContext);
    uint64_t in = 0, got = 0;
    size_t hint = 1;
    while (in < n) {
      size_t src_size = n - in, dst_size = size - got;
      hint = LZ4F_decompress(ctx, out.data() + got, &dst_size, src + in, &src_size, nullptr);
      if (LZ4F_isError(hint))
        throw Corrupt("lz4 chunk does not decompress to its " + std::to_string(size) +
                      " bytes: " + LZ4F_getErrorName(hint));
      in += src_size;
      got += dst_size;
      if (src_size == 0 && dst_size == 0) break;  // output full: it holds more than declared
    }
    if (hint != 0 || in != n || got != size)
      throw Corrupt("lz4 chunk does not decompress to its " + std::to_string(size) +
                    " bytes (" +
                    (hint != 0 && in == n ? "its frame ends early"
                                          : "it gives " + std::string(got < size ? "fewer"
                                                                                : "more")) +
                    ")");
    return out;
  }
#endif
  (void)src;
  (void)n;
  throw Corrupt("chunk compression '" + compression + "' is not supported (this reader reads " +
                supported_compressions() + ")");
}

// Metadata records (rosbag2's holds its metadata.yaml) are read when at most this long; a
// longer one is streamed through the CRC and left out, as Attachments are.
constexpr uint64_t kMaxMetadataBytes = uint64_t{16} << 20;

// Records read whole into memory; every other kind is streamed through the CRC.
bool read_whole(uint8_t op, uint64_t len) {
  if (op == kMetadata) return len <= kMaxMetadataBytes;
  return op == kHeader || op == kSchema || op == kChannel || op == kChunk || op == kDataEnd ||
         op == kFooter;
}

constexpr size_t kMessageHeader = 2 + 4 + 8 + 8;  // channel, sequence, log and publish time

}  // namespace

std::string McapStatus::describe(size_t messages) const {
  if (complete) return "complete log: " + std::to_string(messages) + " messages";
  std::ostringstream s;
  s << "truncated log: read " << messages << " messages up to byte " << readable_bytes << " of "
    << file_size << " (" << problem << ")";
  return s.str();
}

McapReader::McapReader(const std::string& path) : path_(path) {
  file_.open(path, std::ios::binary);
  if (!file_)
    throw McapError("cannot open log '" + path + "': " + std::strerror(errno));
  file_.seekg(0, std::ios::end);
  status_.file_size = static_cast<uint64_t>(file_.tellg());
  file_.seekg(0);
  scan();
}

std::vector<McapMessageRef> McapReader::messages_of(const McapChannel& channel) const {
  std::vector<McapMessageRef> refs;
  for (const McapMessageRef& m : messages_)
    if (m.channel_id == channel.id) refs.push_back(m);
  std::stable_sort(refs.begin(), refs.end(), [](const McapMessageRef& a, const McapMessageRef& b) {
    return a.log_time < b.log_time;
  });
  return refs;
}

std::vector<McapMessageRef> McapReader::intact_messages_of(const McapChannel& channel) const {
  std::vector<McapMessageRef> refs;
  const size_t n = std::min(status_.intact_messages, messages_.size());
  for (size_t i = 0; i < n; ++i)
    if (messages_[i].channel_id == channel.id) refs.push_back(messages_[i]);
  std::stable_sort(refs.begin(), refs.end(), [](const McapMessageRef& a, const McapMessageRef& b) {
    return a.log_time < b.log_time;
  });
  return refs;
}

const McapChannel* McapReader::find_topic(const std::string& topic) const {
  for (const auto& [id, c] : channels_)
    if (c.topic == topic) return &c;
  return nullptr;
}

const McapSchema* McapReader::schema_of(const McapChannel& channel) const {
  auto it = schemas_.find(channel.schema_id);
  return it == schemas_.end() ? nullptr : &it->second;
}

const std::string& McapReader::chunk_records(size_t chunk) const {
  for (size_t i = 0; i < chunk_cache_.size(); ++i)
    if (chunk_cache_[i].first == chunk) {
      std::rotate(chunk_cache_.begin() + static_cast<std::ptrdiff_t>(i),
                  chunk_cache_.begin() + static_cast<std::ptrdiff_t>(i) + 1, chunk_cache_.end());
      return chunk_cache_.back().second;
    }
  const CompressedChunk& c = chunks_.at(chunk);
  std::string stored(c.data_size, '\0');
  file_.clear();
  file_.seekg(static_cast<std::streamoff>(c.data_offset));
  file_.read(stored.data(), static_cast<std::streamsize>(stored.size()));
  if (static_cast<uint64_t>(file_.gcount()) != c.data_size)
    throw McapError("log '" + path_ + "': cannot read the Chunk record" + at(c.record_offset));
  std::string records;
  try {
    records = decompress(c.compression, stored.data(), stored.size(), c.uncompressed_size);
  } catch (const Corrupt& e) {
    throw McapError("log '" + path_ + "': Chunk record" + at(c.record_offset) +
                    " changed since it was read: " + e.what());
  }
  uint64_t kept = records.size();
  for (const auto& [id, r] : chunk_cache_) kept += r.size();
  while (!chunk_cache_.empty() && kept > McapLimits::kChunkCacheBytes) {
    kept -= chunk_cache_.front().second.size();
    chunk_cache_.erase(chunk_cache_.begin());
  }
  chunk_cache_.emplace_back(chunk, std::move(records));
  return chunk_cache_.back().second;
}

std::string McapReader::read_data(const McapMessageRef& ref) const {
  if (ref.data_size > McapLimits::kMaxRecordBytes)
    throw McapError("log '" + path_ + "': message" + at(ref.data_offset) + " is " +
                    bytes_text(ref.data_size) + ", over this reader's limit of " +
                    bytes_text(McapLimits::kMaxRecordBytes));
  if (ref.chunk_buffer >= 0) {
    const std::string& records = chunk_records(static_cast<size_t>(ref.chunk_buffer));
    if (ref.data_offset > records.size() || ref.data_size > records.size() - ref.data_offset)
      throw McapError("log '" + path_ + "': message outside its chunk");
    return records.substr(ref.data_offset, ref.data_size);
  }
  std::string data(ref.data_size, '\0');
  file_.clear();
  file_.seekg(static_cast<std::streamoff>(ref.data_offset));
  file_.read(data.data(), static_cast<std::streamsize>(data.size()));
  if (static_cast<uint64_t>(file_.gcount()) != ref.data_size)
    throw McapError("log '" + path_ + "': cannot read message" + at(ref.data_offset));
  return data;
}

namespace {

McapSchema parse_schema(FieldReader& r) {
  McapSchema s;
  s.id = r.u16("schema.id");
  s.name = r.str("schema.name");
  s.encoding = r.str("schema.encoding");
  s.data = r.bytes32("schema.data");
  if (s.id == 0) throw Corrupt("Schema record with the reserved id 0");
  return s;
}

McapChannel parse_channel(FieldReader& r) {
  McapChannel c;
  c.id = r.u16("channel.id");
  c.schema_id = r.u16("channel.schema_id");
  c.topic = r.str("channel.topic");
  c.message_encoding = r.str("channel.message_encoding");
  c.metadata = r.string_map("channel.metadata");
  return c;
}

McapMessageRef parse_message_header(FieldReader& r) {
  McapMessageRef m;
  m.channel_id = r.u16("message.channel_id");
  m.sequence = r.u32("message.sequence");
  m.log_time = r.u64("message.log_time");
  m.publish_time = r.u64("message.publish_time");
  return m;
}

}  // namespace

// Returns whether the chunk's CRC was checked. Nothing of a chunk is kept unless all of it
// parses.
bool McapReader::parse_chunk(const std::string& body, uint64_t record_offset) {
  const uint64_t body_offset = record_offset + kRecordPrefix;
  FieldReader r(body.data(), body.size());
  r.u64("chunk.message_start_time");
  r.u64("chunk.message_end_time");
  const uint64_t uncompressed_size = r.u64("chunk.uncompressed_size");
  const uint32_t uncompressed_crc = r.u32("chunk.uncompressed_crc");
  const std::string compression = r.str("chunk.compression");
  const uint64_t records_size = r.u64("chunk.records");
  const char* records = r.take(records_size, "chunk.records");
  const uint64_t records_pos = r.position() - records_size;

  // Uncompressed chunk records lie in the file itself; compressed ones are decompressed here,
  // indexed, and again on demand (read_data).
  const char* data = records;
  uint64_t size = records_size;
  int32_t buffer = -1;
  std::string out;
  if (!compression.empty()) {
    if (!compression_supported(compression))
      throw Corrupt("chunk compression '" + compression +
                    "' is not supported (this reader reads " + supported_compressions() + ")");
    check_chunk_size(compression, uncompressed_size, records_size);
    out = decompress(compression, records, records_size, uncompressed_size);
    buffer = static_cast<int32_t>(chunks_.size());
    data = out.data();
    size = uncompressed_size;
  } else if (uncompressed_size != records_size) {
    throw Corrupt("uncompressed chunk of " + std::to_string(records_size) +
                  " bytes says it holds " + std::to_string(uncompressed_size));
  }
  if (uncompressed_crc != 0 && crc32_update(0, data, size) != uncompressed_crc)
    throw Corrupt("chunk CRC mismatch");

  std::map<uint16_t, McapSchema> schemas;
  std::map<uint16_t, McapChannel> channels;
  std::vector<McapMessageRef> messages;
  const uint64_t base = buffer >= 0 ? 0 : body_offset + records_pos;
  uint64_t pos = 0;
  while (pos < size) {
    if (size - pos < kRecordPrefix)
      throw Corrupt("chunk ends inside a record prefix" + std::string(" at chunk byte ") +
                    std::to_string(pos));
    FieldReader prefix(data + pos, kRecordPrefix);
    const uint8_t op = prefix.u8("opcode");
    const uint64_t len = prefix.u64("length");
    if (len > size - pos - kRecordPrefix)
      throw Corrupt(std::string("a ") + opcode_name(op) + " record at chunk byte " +
                    std::to_string(pos) + " announces " + std::to_string(len) +
                    " bytes, the chunk has " + std::to_string(size - pos - kRecordPrefix) +
                    " left (chunk record overruns its chunk)");
    FieldReader rec(data + pos + kRecordPrefix, len);
    if (op == kSchema) {
      McapSchema s = parse_schema(rec);
      schemas[s.id] = std::move(s);
    } else if (op == kChannel) {
      McapChannel c = parse_channel(rec);
      channels[c.id] = std::move(c);
    } else if (op == kMessage) {
      McapMessageRef m = parse_message_header(rec);
      m.data_offset = base + pos + kRecordPrefix + rec.position();
      m.data_size = rec.remaining();
      m.chunk_buffer = buffer;
      if (!channels_.count(m.channel_id) && !channels.count(m.channel_id))
        throw Corrupt("message on channel " + std::to_string(m.channel_id) +
                      " before its Channel record");
      messages.push_back(m);
    }
    pos += kRecordPrefix + len;
  }
  for (auto& [id, s] : schemas) schemas_[id] = std::move(s);
  for (auto& [id, c] : channels) channels_[id] = std::move(c);
  ++chunk_counts_[compression.empty() ? "none" : compression];
  messages_.insert(messages_.end(), messages.begin(), messages.end());
  if (buffer >= 0) {
    CompressedChunk c;
    c.compression = compression;
    c.record_offset = record_offset;
    c.data_offset = body_offset + records_pos;
    c.data_size = records_size;
    c.uncompressed_size = uncompressed_size;
    chunks_.push_back(std::move(c));
    // The last chunks stay decompressed for read_data, within the cache's budget.
    uint64_t kept = out.size();
    for (const auto& [id, rs] : chunk_cache_) kept += rs.size();
    while (!chunk_cache_.empty() && kept > McapLimits::kChunkCacheBytes) {
      kept -= chunk_cache_.front().second.size();
      chunk_cache_.erase(chunk_cache_.begin());
    }
    if (out.size() <= McapLimits::kChunkCacheBytes)
      chunk_cache_.emplace_back(chunks_.size() - 1, std::move(out));
  }
  return uncompressed_crc != 0 || messages.empty();
}

void McapReader::scan() {
  McapStatus& st = status_;
  try {
    scan_records();
  } catch (const std::bad_alloc&) {
    st.problem = "not enough memory to read the record after byte " +
                 std::to_string(st.readable_bytes);
  } catch (const std::length_error&) {
    st.problem = "not enough memory to read the record after byte " +
                 std::to_string(st.readable_bytes);
  }
  // A file that ends with a Footer and the closing magic was closed, not cut: a record said
  // to run past its end has a damaged length.
  if (!st.complete && !st.damaged && st.file_size >= 2 * kMagicSize + kRecordPrefix + 20 &&
      st.problem.rfind("file ends inside", 0) == 0) {
    char tail[kRecordPrefix + 20 + kMagicSize];
    file_.clear();
    file_.seekg(static_cast<std::streamoff>(st.file_size - sizeof tail));
    file_.read(tail, sizeof tail);
    FieldReader footer(tail, kRecordPrefix);
    if (static_cast<size_t>(file_.gcount()) == sizeof tail && footer.u8("opcode") == kFooter &&
        footer.u64("length") == 20 &&
        std::memcmp(tail + kRecordPrefix + 20, kMagic, kMagicSize) == 0) {
      st.damaged = true;
      st.problem += "; but the file ends with its Footer and closing magic, so it was not cut "
                    "short: that length is damaged";
    }
  }
  st.intact_messages = !st.damaged || st.data_crc_checked
                           ? messages_.size()
                           : std::min(verified_messages_, messages_.size());
}

void McapReader::scan_records() {
  McapStatus& st = status_;
  const uint64_t size = st.file_size;

  std::string magic(kMagicSize, '\0');
  file_.read(magic.data(), static_cast<std::streamsize>(kMagicSize));
  const size_t got = static_cast<size_t>(file_.gcount());
  if (std::memcmp(magic.data(), kMagic, got) != 0)
    throw McapError("'" + path_ + "' is not an MCAP log (bad magic bytes at the start)");
  if (got < kMagicSize) {
    st.problem = size == 0 ? "empty file"
                           : "file ends inside the magic bytes (" + std::to_string(got) +
                                 " of " + std::to_string(kMagicSize) + ")";
    return;
  }
  uint64_t pos = kMagicSize;
  st.readable_bytes = pos;
  uint32_t crc = crc32_update(0, magic.data(), kMagicSize);

  bool seen_header = false, in_summary = false;
  uint64_t summary_start = 0;
  uint32_t summary_crc = 0;
  std::string body;
  std::vector<char> block(1 << 16);
  while (true) {
    if (pos == size) {
      st.problem = in_summary ? "file ends inside the summary section, before the footer"
                              : "no DataEnd record: the recording did not close its log";
      return;
    }
    const uint64_t record_start = pos;
    char prefix_bytes[kRecordPrefix];
    // Past DataEnd every message has been read; only the index-like summary is missing.
    const std::string where = in_summary ? " of the summary section (all messages were read)" : "";
    if (size - pos < kRecordPrefix) {
      st.problem = "file ends inside a record" + where + at(pos);
      return;
    }
    file_.read(prefix_bytes, kRecordPrefix);
    FieldReader prefix(prefix_bytes, kRecordPrefix);
    const uint8_t op = prefix.u8("opcode");
    const uint64_t len = prefix.u64("length");
    if (read_whole(op, len) && len > McapLimits::kMaxRecordBytes) {
      // Before the file size: no such record is read into memory, however large the file.
      st.problem = std::string("corrupt ") + opcode_name(op) + " record" + at(pos) +
                   ": record of " + bytes_text(len) + ", over this reader's limit of " +
                   bytes_text(McapLimits::kMaxRecordBytes) + " for a " + opcode_name(op) +
                   " record";
      st.damaged = true;
      return;
    }
    if (len > size - pos - kRecordPrefix) {
      const bool known = std::strcmp(opcode_name(op), "unknown") != 0;
      if (known) {
        st.problem = std::string("file ends inside a ") + opcode_name(op) + " record" + where +
                     at(pos) + " (" + std::to_string(len) + " bytes announced, " +
                     std::to_string(size - pos - kRecordPrefix) + " left)";
      } else {
        // A cut leaves the opcode of the record it cuts: this is damaged or misread data.
        char op_hex[8];
        std::snprintf(op_hex, sizeof op_hex, "0x%02X", op);
        st.problem = std::string("corrupt record") + at(pos) + ": unknown opcode " + op_hex +
                     " announcing " + std::to_string(len) + " bytes, " +
                     std::to_string(size - pos - kRecordPrefix) + " left in the file";
        st.damaged = true;
      }
      return;
    }
    pos += kRecordPrefix + len;
    uint32_t& record_crc = in_summary ? summary_crc : crc;

    try {
      if (!seen_header && op != kHeader)
        throw Corrupt(std::string("first record is ") + opcode_name(op) + ", not Header");
      if (read_whole(op, len)) {
        body.resize(len);
        file_.read(body.data(), static_cast<std::streamsize>(len));
        if (static_cast<uint64_t>(file_.gcount()) != len) {
          st.problem = "read error" + at(record_start);
          return;
        }
      } else {
        // Streamed: a Message's header is parsed, the rest only goes through the CRC.
        record_crc = crc32_update(record_crc, prefix_bytes, kRecordPrefix);
        uint64_t left = len;
        if (op == kMessage) {
          if (in_summary) throw Corrupt("Message record in the summary section");
          char head[kMessageHeader];
          const size_t n = static_cast<size_t>(std::min<uint64_t>(len, kMessageHeader));
          file_.read(head, static_cast<std::streamsize>(n));
          if (static_cast<size_t>(file_.gcount()) != n) {
            st.problem = "read error" + at(record_start);
            return;
          }
          FieldReader r(head, n);
          McapMessageRef m = parse_message_header(r);
          m.data_offset = record_start + kRecordPrefix + kMessageHeader;
          m.data_size = len - kMessageHeader;
          if (!channels_.count(m.channel_id))
            throw Corrupt("message on channel " + std::to_string(m.channel_id) +
                          " before its Channel record");
          record_crc = crc32_update(record_crc, head, n);
          left -= n;
          messages_.push_back(m);
          prefix_verified_ = false;  // no CRC but the data section's covers it
        }
        while (left > 0) {
          const size_t n = static_cast<size_t>(std::min<uint64_t>(left, block.size()));
          file_.read(block.data(), static_cast<std::streamsize>(n));
          if (static_cast<size_t>(file_.gcount()) != n) {
            st.problem = "read error" + at(record_start);
            return;
          }
          record_crc = crc32_update(record_crc, block.data(), n);
          left -= n;
        }
        st.readable_bytes = pos;
        continue;
      }
      FieldReader r(body.data(), body.size());
      switch (op) {
        case kHeader:
          if (seen_header) throw Corrupt("second Header record");
          seen_header = true;
          profile_ = r.str("header.profile");
          library_ = r.str("header.library");
          break;
        case kSchema: {
          McapSchema s = parse_schema(r);
          schemas_[s.id] = std::move(s);
          break;
        }
        case kChannel: {
          McapChannel c = parse_channel(r);
          channels_[c.id] = std::move(c);
          break;
        }
        case kChunk: {
          if (in_summary) throw Corrupt("Chunk record in the summary section");
          const bool checked = parse_chunk(body, record_start);
          if (!checked) prefix_verified_ = false;
          if (prefix_verified_) verified_messages_ = messages_.size();
          break;
        }
        case kMetadata: {
          // Not needed for any message: one whose inner lengths lie is left out, not an error.
          try {
            McapMetadata m;
            m.name = r.str("metadata.name");
            m.entries = r.string_map("metadata.metadata");
            if (!in_summary) metadata_.push_back(std::move(m));
          } catch (const std::out_of_range&) {
          }
          break;
        }
        case kDataEnd: {
          if (in_summary) throw Corrupt("second DataEnd record");
          const uint32_t expected = r.u32("data_end.data_section_crc");
          if (expected != 0) {
            if (expected != crc) throw Corrupt("data section CRC mismatch");
            st.data_crc_checked = true;
          }
          in_summary = true;
          summary_start = pos;
          break;
        }
        case kFooter: {
          const uint64_t declared_start = r.u64("footer.summary_start");
          r.u64("footer.summary_offset_start");
          const uint32_t expected = r.u32("footer.summary_crc");
          if (!in_summary) throw Corrupt("Footer before DataEnd");
          if (declared_start != 0 && declared_start != summary_start)
            throw Corrupt("footer says the summary starts at byte " +
                          std::to_string(declared_start) + ", it starts at " +
                          std::to_string(summary_start));
          if (expected != 0) {
            const uint32_t got_crc =
                crc32_update(summary_crc, prefix_bytes, kRecordPrefix);
            if (crc32_update(got_crc, body.data(), 16) != expected)
              throw Corrupt("summary CRC mismatch");
            st.summary_crc_checked = true;
          }
          st.readable_bytes = pos;
          std::string tail(kMagicSize, '\0');
          file_.read(tail.data(), static_cast<std::streamsize>(kMagicSize));
          if (static_cast<uint64_t>(file_.gcount()) != kMagicSize ||
              std::memcmp(tail.data(), kMagic, kMagicSize) != 0) {
            st.problem = "no closing magic bytes after the footer" + at(pos);
            st.damaged = pos + kMagicSize <= size;  // a cut may end inside the closing magic
            return;
          }
          if (pos + kMagicSize != size) {
            st.problem = std::to_string(size - pos - kMagicSize) +
                         " unexpected bytes after the closing magic";
            st.damaged = true;
            return;
          }
          st.readable_bytes = size;
          st.complete = true;
          return;
        }
        default:
          break;
      }
    } catch (const Corrupt& e) {
      st.problem = std::string("corrupt ") + opcode_name(op) + " record" + at(record_start) +
                   ": " + e.what();
      st.damaged = true;
      return;
    } catch (const std::out_of_range& e) {
      st.problem = std::string("corrupt ") + opcode_name(op) + " record" + at(record_start) +
                   ": " + e.what();
      st.damaged = true;
      return;
    } catch (const std::bad_alloc&) {
      st.problem = std::string("not enough memory for the ") + opcode_name(op) + " record" +
                   at(record_start) + " (" + bytes_text(len) + ")";
      return;
    }
    if (op != kDataEnd) {
      record_crc = crc32_update(record_crc, prefix_bytes, kRecordPrefix);
      record_crc = crc32_update(record_crc, body.data(), body.size());
    }
    st.readable_bytes = pos;
  }
}

bool is_mcap_file(const std::string& path) { return mcap_magic(path) == McapMagic::Whole; }

McapMagic mcap_magic(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[kMagicSize] = {};
  in.read(head, sizeof head);
  const size_t got = static_cast<size_t>(in.gcount());
  if (got == 0 || std::memcmp(head, kMagic, got) != 0) return McapMagic::None;
  return got == kMagicSize ? McapMagic::Whole : McapMagic::Partial;
}

std::vector<DecodedMessage> read_channel(const std::string& path, const std::string& topic,
                                         McapStatus* status) {
  McapReader reader(path);
  if (status) *status = reader.status();
  const McapChannel* channel = reader.find_topic(topic);
  if (!channel) {
    std::string topics;
    for (const auto& [id, c] : reader.channels())
      topics += (topics.empty() ? "" : ", ") + c.topic;
    std::string msg = "log '" + path + "' has no topic '" + topic + "'; its topics: " +
                      (topics.empty() ? "(none)" : topics);
    if (!reader.status().complete) msg += "; " + reader.status().describe(reader.messages().size());
    throw McapError(msg);
  }
  if (channel->message_encoding != "json")
    throw McapError("log '" + path + "' topic '" + topic + "' is encoded as '" +
                    channel->message_encoding + "', not json");
  const McapSchema* schema = reader.schema_of(*channel);
  auto meta = channel->metadata.find("tether_type");
  const std::vector<McapMessageRef> refs = reader.messages_of(*channel);
  std::vector<DecodedMessage> out;
  out.reserve(refs.size());
  for (const McapMessageRef& m : refs) {
    DecodedMessage d;
    d.stamp_ns = static_cast<int64_t>(m.log_time);
    d.sequence = m.sequence;
    d.topic = topic;
    d.schema = schema ? schema->name : "";
    d.tether_type = meta == channel->metadata.end() ? "" : meta->second;
    const std::string data = reader.read_data(m);
    try {
      d.json = nlohmann::json::parse(data);
    } catch (const nlohmann::json::exception& e) {
      throw McapError("log '" + path + "' topic '" + topic + "': message" +
                      at(m.data_offset) + " is not valid JSON: " + e.what());
    }
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace tether::record

#include "mcap_reader.hpp"

#include <algorithm>
#include <cstring>
#include <sstream>

#include "mcap_format.hpp"

#ifdef TETHER_RECORD_HAVE_ZSTD
#include <zstd.h>
#endif

namespace tether::record {

using namespace mcap;

namespace {

// A record that cannot be what it claims; the scan stops before it.
struct Corrupt : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string at(uint64_t offset) { return " at byte " + std::to_string(offset); }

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

const McapChannel* McapReader::find_topic(const std::string& topic) const {
  for (const auto& [id, c] : channels_)
    if (c.topic == topic) return &c;
  return nullptr;
}

const McapSchema* McapReader::schema_of(const McapChannel& channel) const {
  auto it = schemas_.find(channel.schema_id);
  return it == schemas_.end() ? nullptr : &it->second;
}

std::string McapReader::read_data(const McapMessageRef& ref) const {
  if (ref.chunk_buffer >= 0)
    return chunk_buffers_.at(static_cast<size_t>(ref.chunk_buffer))
        .substr(ref.data_offset, ref.data_size);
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

}  // namespace

void McapReader::parse_chunk(const std::string& body, uint64_t body_offset) {
  FieldReader r(body.data(), body.size());
  r.u64("chunk.message_start_time");
  r.u64("chunk.message_end_time");
  const uint64_t uncompressed_size = r.u64("chunk.uncompressed_size");
  const uint32_t uncompressed_crc = r.u32("chunk.uncompressed_crc");
  const std::string compression = r.str("chunk.compression");
  const uint64_t records_size = r.u64("chunk.records");
  const uint64_t records_pos = r.position();
  const char* records = r.take(records_size, "chunk.records");

  // Uncompressed chunk records lie in the file itself; compressed ones live in a buffer.
  const char* data = records;
  uint64_t size = records_size;
  int32_t buffer = -1;
  if (!compression.empty()) {
#ifdef TETHER_RECORD_HAVE_ZSTD
    if (compression != "zstd")
      throw Corrupt("chunk compression '" + compression +
                    "' is not supported (this reader reads none and zstd)");
    std::string out(uncompressed_size, '\0');
    const size_t n = ZSTD_decompress(out.data(), out.size(), records, records_size);
    if (ZSTD_isError(n) || n != uncompressed_size)
      throw Corrupt("zstd chunk does not decompress to its " +
                    std::to_string(uncompressed_size) + " bytes");
    chunk_buffers_.push_back(std::move(out));
    buffer = static_cast<int32_t>(chunk_buffers_.size() - 1);
    data = chunk_buffers_.back().data();
    size = uncompressed_size;
#else
    throw Corrupt("chunk compression '" + compression + "' is not supported (only none)");
#endif
  } else if (uncompressed_size != records_size) {
    throw Corrupt("uncompressed chunk of " + std::to_string(records_size) +
                  " bytes says it holds " + std::to_string(uncompressed_size));
  }
  if (uncompressed_crc != 0 && crc32_update(0, data, size) != uncompressed_crc)
    throw Corrupt("chunk CRC mismatch");

  const uint64_t base = buffer >= 0 ? 0 : body_offset + records_pos;
  uint64_t pos = 0;
  while (pos < size) {
    if (size - pos < kRecordPrefix) throw Corrupt("chunk ends inside a record prefix");
    FieldReader prefix(data + pos, kRecordPrefix);
    const uint8_t op = prefix.u8("opcode");
    const uint64_t len = prefix.u64("length");
    if (len > size - pos - kRecordPrefix) throw Corrupt("chunk record overruns its chunk");
    FieldReader rec(data + pos + kRecordPrefix, len);
    if (op == kSchema) {
      McapSchema s = parse_schema(rec);
      schemas_[s.id] = std::move(s);
    } else if (op == kChannel) {
      McapChannel c = parse_channel(rec);
      channels_[c.id] = std::move(c);
    } else if (op == kMessage) {
      McapMessageRef m;
      m.channel_id = rec.u16("message.channel_id");
      m.sequence = rec.u32("message.sequence");
      m.log_time = rec.u64("message.log_time");
      m.publish_time = rec.u64("message.publish_time");
      m.data_offset = base + pos + kRecordPrefix + rec.position();
      m.data_size = rec.remaining();
      m.chunk_buffer = buffer;
      if (!channels_.count(m.channel_id))
        throw Corrupt("message on channel " + std::to_string(m.channel_id) +
                      " before its Channel record");
      messages_.push_back(m);
    }
    pos += kRecordPrefix + len;
  }
}

void McapReader::scan() {
  McapStatus& st = status_;
  const uint64_t size = st.file_size;

  std::string magic(kMagicSize, '\0');
  file_.read(magic.data(), static_cast<std::streamsize>(kMagicSize));
  const size_t got = static_cast<size_t>(file_.gcount());
  if (std::memcmp(magic.data(), kMagic, got) != 0)
    throw McapError("'" + path_ + "' is not an MCAP log (bad magic bytes at the start)");
  if (got < kMagicSize) {
    st.problem = size == 0 ? "empty file" : "file ends inside the magic bytes";
    return;
  }
  uint64_t pos = kMagicSize;
  st.readable_bytes = pos;
  uint32_t crc = crc32_update(0, magic.data(), kMagicSize);

  bool seen_header = false, in_summary = false;
  uint64_t summary_start = 0;
  uint32_t summary_crc = 0;
  std::string body;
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
    if (len > size - pos - kRecordPrefix) {
      st.problem = std::string("file ends inside a ") + opcode_name(op) + " record" + where +
                   at(pos) + " (" + std::to_string(len) + " bytes announced, " +
                   std::to_string(size - pos - kRecordPrefix) + " left)";
      return;
    }
    body.resize(len);
    file_.read(body.data(), static_cast<std::streamsize>(len));
    if (static_cast<uint64_t>(file_.gcount()) != len) {
      st.problem = "read error" + at(pos);
      return;
    }
    pos += kRecordPrefix + len;

    try {
      FieldReader r(body.data(), body.size());
      if (!seen_header && op != kHeader)
        throw Corrupt(std::string("first record is ") + opcode_name(op) + ", not Header");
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
        case kMessage: {
          if (in_summary) throw Corrupt("Message record in the summary section");
          McapMessageRef m;
          m.channel_id = r.u16("message.channel_id");
          m.sequence = r.u32("message.sequence");
          m.log_time = r.u64("message.log_time");
          m.publish_time = r.u64("message.publish_time");
          m.data_offset = record_start + kRecordPrefix + r.position();
          m.data_size = r.remaining();
          if (!channels_.count(m.channel_id))
            throw Corrupt("message on channel " + std::to_string(m.channel_id) +
                          " before its Channel record");
          messages_.push_back(m);
          break;
        }
        case kChunk:
          if (in_summary) throw Corrupt("Chunk record in the summary section");
          parse_chunk(body, record_start + kRecordPrefix);
          break;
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
            return;
          }
          if (pos + kMagicSize != size) {
            st.problem = std::to_string(size - pos - kMagicSize) +
                         " unexpected bytes after the closing magic";
            return;
          }
          st.readable_bytes = size;
          st.complete = true;
          return;
        }
        default:  // indexes, attachments, metadata, statistics, unknown: skipped (spec)
          break;
      }
    } catch (const Corrupt& e) {
      st.problem = std::string("corrupt ") + opcode_name(op) + " record" + at(record_start) +
                   ": " + e.what();
      return;
    } catch (const std::out_of_range& e) {
      st.problem = std::string("corrupt ") + opcode_name(op) + " record" + at(record_start) +
                   ": " + e.what();
      return;
    }
    if (!in_summary || op == kDataEnd) {
      if (op != kDataEnd) {
        crc = crc32_update(crc, prefix_bytes, kRecordPrefix);
        crc = crc32_update(crc, body.data(), body.size());
      }
    } else {
      summary_crc = crc32_update(summary_crc, prefix_bytes, kRecordPrefix);
      summary_crc = crc32_update(summary_crc, body.data(), body.size());
    }
    st.readable_bytes = pos;
  }
}

bool is_mcap_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[kMagicSize] = {};
  in.read(head, sizeof head);
  return static_cast<size_t>(in.gcount()) == kMagicSize &&
         std::memcmp(head, kMagic, kMagicSize) == 0;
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

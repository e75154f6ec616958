#include "mcap_writer.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>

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

// Schema and Channel records: written when declared, and again in the summary.
std::string schema_record(const McapSchema& s) {
  RecordBuilder r;
  r.u16(s.id);
  r.str(s.name);
  r.str(s.encoding);
  r.str(s.data);
  return r.record(kSchema);
}

std::string channel_record(const McapChannel& c) {
  RecordBuilder r;
  r.u16(c.id);
  r.u16(c.schema_id);
  r.str(c.topic);
  r.str(c.message_encoding);
  r.string_map(c.metadata);
  return r.record(kChannel);
}

std::string compressions_text() {
  std::string s;
  for (const std::string& c : writable_compressions()) s += (s.empty() ? "" : ", ") + c;
  return s;
}

// A chunk's records, compressed as its Chunk record says ("" for none).
std::string compress(const std::string& compression, const std::string& in,
                     const std::string& path) {
#ifdef TETHER_RECORD_HAVE_ZSTD
  if (compression == "zstd") {
    std::string out(ZSTD_compressBound(in.size()), '\0');
    const size_t n = ZSTD_compress(out.data(), out.size(), in.data(), in.size(), 3);
    if (ZSTD_isError(n))
      throw McapError("log '" + path + "': zstd compression failed: " + ZSTD_getErrorName(n));
    out.resize(n);
    return out;
  }
#endif
#ifdef TETHER_RECORD_HAVE_LZ4
  if (compression == "lz4") {
    // An LZ4 frame, as @mcap/core and the mcap CLI read.
    LZ4F_preferences_t prefs;
    std::memset(&prefs, 0, sizeof prefs);
    prefs.frameInfo.contentSize = in.size();
    std::string out(LZ4F_compressFrameBound(in.size(), &prefs), '\0');
    const size_t n = LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), &prefs);
    if (LZ4F_isError(n))
      throw McapError("log '" + path + "': lz4 compression failed: " + LZ4F_getErrorName(n));
    out.resize(n);
    return out;
  }
#endif
  (void)in;
  throw McapError("log '" + path + "': compression '" + compression +
                  "' cannot be written by this build (it writes " + compressions_text() + ")");
}

}  // namespace

std::vector<std::string> writable_compressions() {
  std::vector<std::string> c{"none"};
#ifdef TETHER_RECORD_HAVE_LZ4
  c.push_back("lz4");
#endif
#ifdef TETHER_RECORD_HAVE_ZSTD
  c.push_back("zstd");
#endif
  return c;
}

McapWriter::McapWriter(const std::string& path, McapWriterOptions options)
    : path_(path), options_(std::move(options)) {
  if (options_.compression.empty()) options_.compression = "none";
  bool known = false;
  for (const std::string& c : writable_compressions()) known = known || c == options_.compression;
  if (!known)
    throw McapError("log '" + path + "': compression '" + options_.compression +
                    "' is not one this build writes (" + compressions_text() + ")");
  if (options_.chunk_size == 0) options_.chunk_size = 1;
  file_.reset(std::fopen(path.c_str(), "wb"));
  if (!file_)
    throw McapError("cannot create log '" + path + "': " + std::strerror(errno) +
                    " (check that the folder exists and is writable)");
  RecordBuilder header;
  header.str(options_.profile);
  header.str(options_.library);
  write_raw(std::string(reinterpret_cast<const char*>(kMagic), kMagicSize) +
                header.record(kHeader),
            true);
  flush_file();
}

McapWriter::~McapWriter() {
  try {
    close();
  } catch (const std::exception&) {  // a destructor must not throw; the data section stays
  }
}

void McapWriter::write_raw(const std::string& bytes, bool data_section) {
  if (!file_) throw McapError("log '" + path_ + "' is closed");
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_.get()) != bytes.size())
    throw McapError("cannot write log '" + path_ + "' at byte " + std::to_string(offset_) + ": " +
                    std::strerror(errno));
  if (data_section) data_crc_ = crc32_update(data_crc_, bytes.data(), bytes.size());
  offset_ += bytes.size();
}

void McapWriter::flush_file() {
  if (file_ && std::fflush(file_.get()) != 0)
    throw McapError("cannot flush log '" + path_ + "': " + std::strerror(errno));
}

void McapWriter::flush() {
  if (!file_) return;
  finish_chunk();
  flush_file();
}

void McapWriter::write_data_record(const std::string& record) {
  if (!file_) throw McapError("log '" + path_ + "' is closed");
  if (!chunked()) {
    write_raw(record, true);
    flush_file();
    return;
  }
  chunk_crc_ = crc32_update(chunk_crc_, record.data(), record.size());
  chunk_ += record;
}

void McapWriter::finish_chunk() {
  if (!chunked() || chunk_.empty()) return;
  const std::string compression = options_.compression == "none" ? "" : options_.compression;
  const std::string stored =
      compression.empty() ? std::string() : compress(compression, chunk_, path_);
  const std::string& records = compression.empty() ? chunk_ : stored;
  const uint64_t start = chunk_has_messages_ ? chunk_start_ : 0;
  const uint64_t end = chunk_has_messages_ ? chunk_end_ : 0;

  RecordBuilder c;
  c.u64(start);
  c.u64(end);
  c.u64(chunk_.size());
  c.u32(chunk_crc_);
  c.str(compression);
  c.u64(records.size());
  c.bytes(records.data(), records.size());
  const std::string chunk_record = c.record(kChunk);

  // One MessageIndex per channel with messages in this chunk, right after it.
  std::string indexes;
  std::map<uint16_t, uint64_t> index_offsets;
  const uint64_t chunk_offset = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    RecordBuilder mi;
    mi.u16(channel);
    mi.u32(static_cast<uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      mi.u64(t);
      mi.u64(off);
    }
    index_offsets[channel] = chunk_offset + chunk_record.size() + indexes.size();
    indexes += mi.record(kMessageIndex);
  }
  write_raw(chunk_record + indexes, true);

  RecordBuilder ci;
  ci.u64(start);
  ci.u64(end);
  ci.u64(chunk_offset);
  ci.u64(chunk_record.size());
  RecordBuilder offsets;
  for (const auto& [channel, off] : index_offsets) {
    offsets.u16(channel);
    offsets.u64(off);
  }
  ci.u32(static_cast<uint32_t>(offsets.body().size()));
  ci.bytes(offsets.body().data(), offsets.body().size());
  ci.u64(indexes.size());
  ci.str(compression);
  ci.u64(records.size());
  ci.u64(chunk_.size());
  chunk_indexes_.push_back(ci.record(kChunkIndex));

  chunk_.clear();
  chunk_crc_ = 0;
  chunk_has_messages_ = false;
  chunk_index_.clear();
  flush_file();  // a finished chunk survives a kill of this process
  on_disk_ = message_count_;
}

uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding,
                                const std::string& data) {
  for (const McapSchema& s : schemas_)
    if (s.name == name && s.encoding == encoding && s.data == data) return s.id;
  if (schemas_.size() >= std::numeric_limits<uint16_t>::max() - 1)
    throw McapError("log '" + path_ + "': too many schemas");
  McapSchema s{static_cast<uint16_t>(schemas_.size() + 1), name, encoding, data};
  write_data_record(schema_record(s));
  schemas_.push_back(std::move(s));
  return schemas_.back().id;
}

uint16_t McapWriter::add_channel(uint16_t schema_id, const std::string& topic,
                                 const std::string& message_encoding,
                                 const std::map<std::string, std::string>& metadata) {
  for (const McapChannel& c : channels_)
    if (c.topic == topic)
      throw McapError("log '" + path_ + "': topic '" + topic + "' is already a channel");
  if (schema_id != 0 && schema_id > schemas_.size())
    throw McapError("log '" + path_ + "': channel '" + topic + "' names unknown schema " +
                    std::to_string(schema_id));
  if (channels_.size() >= std::numeric_limits<uint16_t>::max())
    throw McapError("log '" + path_ + "': too many channels");
  McapChannel c{static_cast<uint16_t>(channels_.size()), schema_id, topic, message_encoding,
                metadata};
  write_data_record(channel_record(c));
  channel_counts_[c.id] = 0;
  channels_.push_back(std::move(c));
  return channels_.back().id;
}

void McapWriter::write_message(uint16_t channel_id, uint32_t sequence, uint64_t log_time,
                               uint64_t publish_time, const std::string& data) {
  if (channel_id >= channels_.size())
    throw McapError("log '" + path_ + "': message on unknown channel " +
                    std::to_string(channel_id));
  if (!file_) throw McapError("log '" + path_ + "' is closed");
  // A chunk spans at most chunk_duration_ns of log time: the next message past it opens a
  // new one, so a slow stream's messages are not held in memory for long.
  if (chunked() && chunk_has_messages_ && options_.chunk_duration_ns > 0) {
    const uint64_t lo = std::min(chunk_start_, log_time), hi = std::max(chunk_end_, log_time);
    if (hi - lo > options_.chunk_duration_ns) finish_chunk();
  }
  RecordBuilder r;
  r.u16(channel_id);
  r.u32(sequence);
  r.u64(log_time);
  r.u64(publish_time);
  r.bytes(data.data(), data.size());
  if (chunked()) {
    chunk_index_[channel_id].emplace_back(log_time, chunk_.size());
    if (!chunk_has_messages_ || log_time < chunk_start_) chunk_start_ = log_time;
    if (!chunk_has_messages_ || log_time > chunk_end_) chunk_end_ = log_time;
    chunk_has_messages_ = true;
  }
  write_data_record(r.record(kMessage));
  if (message_count_ == 0 || log_time < start_time_) start_time_ = log_time;
  if (message_count_ == 0 || log_time > end_time_) end_time_ = log_time;
  ++message_count_;
  ++channel_counts_[channel_id];
  if (!chunked()) on_disk_ = message_count_;
  if (chunked() && chunk_.size() >= options_.chunk_size) finish_chunk();
}

void McapWriter::add_metadata(const std::string& name,
                              const std::map<std::string, std::string>& entries) {
  if (!file_) throw McapError("log '" + path_ + "' is closed");
  RecordBuilder m;
  m.str(name);
  m.string_map(entries);
  const std::string record = m.record(kMetadata);
  RecordBuilder index;
  index.u64(offset_);
  index.u64(record.size());
  index.str(name);
  write_raw(record, true);  // never inside a chunk (the open one is written after it)
  metadata_indexes_.push_back(index.record(kMetadataIndex));
  flush_file();
}

std::string McapWriter::summary_records(uint64_t summary_start, std::string* offsets) {
  std::string out;
  auto group = [&](uint8_t opcode, const std::string& records) {
    if (records.empty()) return;
    RecordBuilder so;
    so.u8(opcode);
    so.u64(summary_start + out.size());
    so.u64(records.size());
    *offsets += so.record(kSummaryOffset);
    out += records;
  };
  std::string schemas, channels, chunks, metadata;
  for (const McapSchema& s : schemas_) schemas += schema_record(s);
  for (const McapChannel& c : channels_) channels += channel_record(c);
  for (const std::string& c : chunk_indexes_) chunks += c;
  for (const std::string& m : metadata_indexes_) metadata += m;
  RecordBuilder st;
  st.u64(message_count_);
  st.u16(static_cast<uint16_t>(schemas_.size()));
  st.u32(static_cast<uint32_t>(channels_.size()));
  st.u32(0);  // attachments
  st.u32(static_cast<uint32_t>(metadata_indexes_.size()));
  st.u32(static_cast<uint32_t>(chunk_indexes_.size()));
  st.u64(start_time_);
  st.u64(end_time_);
  RecordBuilder counts;
  for (const auto& [id, n] : channel_counts_) {
    counts.u16(id);
    counts.u64(n);
  }
  st.u32(static_cast<uint32_t>(counts.body().size()));
  st.bytes(counts.body().data(), counts.body().size());
  group(kSchema, schemas);
  group(kChannel, channels);
  group(kStatistics, st.record(kStatistics));
  group(kChunkIndex, chunks);
  group(kMetadataIndex, metadata);
  return out;
}

void McapWriter::close() {
  if (!file_) return;
  try {
    write_tail();
  } catch (...) {
    // A write that failed part-way through the tail: close the file as it is (its finished
    // chunks still read back) rather than let a second close() append another tail.
    std::fclose(file_.release());
    throw;
  }
  std::FILE* f = file_.release();
  if (std::fclose(f) != 0)
    throw McapError("cannot close log '" + path_ + "': " + std::strerror(errno));
}

void McapWriter::write_tail() {
  finish_chunk();
  RecordBuilder end;
  end.u32(data_crc_);
  write_raw(end.record(kDataEnd), false);

  const uint64_t summary_start = offset_;
  std::string offsets;
  std::string summary = summary_records(summary_start, &offsets);
  const uint64_t summary_offset_start = summary_start + summary.size();
  summary += offsets;

  // The summary CRC covers the summary, the offsets and the footer up to the CRC itself.
  RecordBuilder footer;
  footer.u8(kFooter);
  footer.u64(8 + 8 + 4);
  footer.u64(summary_start);
  footer.u64(summary_offset_start);
  uint32_t crc = crc32_update(0, summary.data(), summary.size());
  crc = crc32_update(crc, footer.body().data(), footer.body().size());
  footer.u32(crc);
  footer.bytes(kMagic, kMagicSize);
  write_raw(summary + footer.body(), false);
  flush_file();
}

}  // namespace tether::record

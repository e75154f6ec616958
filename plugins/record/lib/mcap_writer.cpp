#include "mcap_writer.hpp"

#include <cerrno>
#include <cstring>
#include <limits>

#include "mcap_format.hpp"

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

}  // namespace

McapWriter::McapWriter(const std::string& path, McapWriterOptions options)
    : path_(path), options_(std::move(options)) {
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
  flush();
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

void McapWriter::flush() {
  if (file_ && std::fflush(file_.get()) != 0)
    throw McapError("cannot flush log '" + path_ + "': " + std::strerror(errno));
}

uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding,
                                const std::string& data) {
  for (const McapSchema& s : schemas_)
    if (s.name == name && s.encoding == encoding && s.data == data) return s.id;
  if (schemas_.size() >= std::numeric_limits<uint16_t>::max() - 1)
    throw McapError("log '" + path_ + "': too many schemas");
  McapSchema s{static_cast<uint16_t>(schemas_.size() + 1), name, encoding, data};
  write_raw(schema_record(s), true);
  flush();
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
  McapChannel c{static_cast<uint16_t>(channels_.size()), schema_id, topic, message_encoding,
                metadata};
  write_raw(channel_record(c), true);
  flush();
  channel_counts_[c.id] = 0;
  channels_.push_back(std::move(c));
  return channels_.back().id;
}

void McapWriter::write_message(uint16_t channel_id, uint32_t sequence, uint64_t log_time,
                               uint64_t publish_time, const std::string& data) {
  if (channel_id >= channels_.size())
    throw McapError("log '" + path_ + "': message on unknown channel " +
                    std::to_string(channel_id));
  RecordBuilder r;
  r.u16(channel_id);
  r.u32(sequence);
  r.u64(log_time);
  r.u64(publish_time);
  r.bytes(data.data(), data.size());
  write_raw(r.record(kMessage), true);
  if (options_.flush_each_message) flush();
  if (message_count_ == 0 || log_time < start_time_) start_time_ = log_time;
  if (message_count_ == 0 || log_time > end_time_) end_time_ = log_time;
  ++message_count_;
  ++channel_counts_[channel_id];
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
  std::string schemas, channels;
  for (const McapSchema& s : schemas_) schemas += schema_record(s);
  for (const McapChannel& c : channels_) channels += channel_record(c);
  RecordBuilder st;
  st.u64(message_count_);
  st.u16(static_cast<uint16_t>(schemas_.size()));
  st.u32(static_cast<uint32_t>(channels_.size()));
  st.u32(0);  // attachments
  st.u32(0);  // metadata
  st.u32(0);  // chunks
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
  return out;
}

void McapWriter::close() {
  if (!file_) return;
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
  flush();
  std::FILE* f = file_.release();
  if (std::fclose(f) != 0)
    throw McapError("cannot close log '" + path_ + "': " + std::strerror(errno));
}

}  // namespace tether::record

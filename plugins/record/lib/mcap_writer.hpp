// Writing MCAP logs, unchunked: every record goes to the OS as soon as it is written (flush),
// so a process killed mid-recording leaves a file whose every completed record is readable.
// close() adds DataEnd, the summary (schemas, channels, statistics, summary offsets) and the
// footer; a file without them is still read by McapReader and by the reference readers'
// streaming mode.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "mcap_reader.hpp"

namespace tether::record {

struct McapWriterOptions {
  std::string profile;                   ///< MCAP profile; "" (no ROS profile)
  std::string library = "tether-record";  ///< written to the Header
  bool flush_each_message = true;        ///< false: buffered, faster, loses the tail on a kill
};

class McapWriter {
 public:
  /// Creates (truncates) `path`; throws McapError naming the path and the OS error.
  explicit McapWriter(const std::string& path, McapWriterOptions options = {});
  ~McapWriter();  ///< closes if still open
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Returns the id of an identical schema already written, or writes a new one (ids from 1).
  uint16_t add_schema(const std::string& name, const std::string& encoding,
                      const std::string& data);
  /// Writes a Channel record (ids from 0); topics must be unique.
  uint16_t add_channel(uint16_t schema_id, const std::string& topic,
                       const std::string& message_encoding,
                       const std::map<std::string, std::string>& metadata = {});
  void write_message(uint16_t channel_id, uint32_t sequence, uint64_t log_time,
                     uint64_t publish_time, const std::string& data);
  void flush();
  /// DataEnd, summary, footer, closing magic. Idempotent; throws McapError on a write error.
  void close();

  bool is_open() const { return file_ != nullptr; }
  const std::string& path() const { return path_; }
  uint64_t message_count() const { return message_count_; }
  uint64_t bytes_written() const { return offset_; }

 private:
  void write_raw(const std::string& bytes, bool data_section);
  std::string summary_records(uint64_t summary_start, std::string* offsets);

  struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::string path_;
  McapWriterOptions options_;
  std::unique_ptr<std::FILE, FileCloser> file_;
  uint64_t offset_ = 0;
  uint32_t data_crc_ = 0;
  std::vector<McapSchema> schemas_;
  std::vector<McapChannel> channels_;
  std::map<uint16_t, uint64_t> channel_counts_;
  uint64_t message_count_ = 0;
  uint64_t start_time_ = 0, end_time_ = 0;
};

}  // namespace tether::record

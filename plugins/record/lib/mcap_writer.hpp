// Writing MCAP logs (https://mcap.dev/spec).
//
// Chunked (the default): schemas, channels and messages go into chunks of about
// `chunk_size` uncompressed bytes, each compressed (zstd, lz4 or none) and followed by one
// MessageIndex per channel; close() adds DataEnd (with the data section's CRC), the summary
// (schemas, channels, statistics, chunk indexes, metadata indexes, attachment-free), summary
// offsets and the footer, so indexed readers (@mcap/core, Foxglove, `ros2 bag`) seek. Every
// finished chunk is handed to the OS at once, so a process killed mid-recording leaves a file
// whose finished chunks all read back (McapReader, streaming readers); the open chunk is lost.
// A chunk also finishes when its messages span `chunk_duration_ns` of log time, which bounds
// that loss for slow streams.
//
// Unchunked (`flush_each_message`): every record goes to the OS as soon as it is written, so
// a kill loses nothing written before it; for small logs (no chunk indexes: indexed readers
// fall back to reading the file through).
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
  std::string profile;                    ///< MCAP profile: "" (tether's own) or "ros2"
  std::string library = "tether-record";  ///< written to the Header
  /// true: unchunked records, each flushed to the OS (survives kill -9 with nothing lost);
  /// false: chunked, compressed and indexed.
  bool flush_each_message = false;
  /// "zstd", "lz4" or "none" (chunked only). A compression this build has no library for is a
  /// McapError at construction.
  std::string compression = "zstd";
  uint64_t chunk_size = 768 * 1024;            ///< uncompressed bytes that finish a chunk
  uint64_t chunk_duration_ns = 1'000'000'000;  ///< log time that finishes a chunk (0: none)
};

/// Compressions McapWriter can write in this build ("none" always; "lz4", "zstd" when built
/// with liblz4 / libzstd).
std::vector<std::string> writable_compressions();

class McapWriter {
 public:
  /// Creates (truncates) `path`; throws McapError naming the path and the OS error, or an
  /// unknown or unavailable compression.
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
  /// A Metadata record (outside chunks; indexed in the summary), e.g. rosbag2's "rosbag2".
  void add_metadata(const std::string& name, const std::map<std::string, std::string>& entries);
  /// Finishes the open chunk (if any) and hands everything to the OS.
  void flush();
  /// The open chunk, DataEnd, summary, footer, closing magic. Idempotent; throws McapError on
  /// a write error.
  void close();

  bool is_open() const { return file_ != nullptr; }
  const std::string& path() const { return path_; }
  const McapWriterOptions& options() const { return options_; }
  uint64_t message_count() const { return message_count_; }
  uint64_t chunk_count() const { return chunk_indexes_.size(); }
  /// Messages handed to the OS (in finished chunks, or every one unchunked): what a kill of
  /// this process leaves readable.
  uint64_t messages_on_disk() const { return on_disk_; }
  uint64_t bytes_written() const { return offset_; }
  /// Log time of the first and last message (0 when none).
  uint64_t start_time() const { return start_time_; }
  uint64_t end_time() const { return end_time_; }
  /// Messages written per channel id.
  const std::map<uint16_t, uint64_t>& channel_counts() const { return channel_counts_; }
  const std::vector<McapChannel>& channels() const { return channels_; }
  const std::vector<McapSchema>& schemas() const { return schemas_; }

 private:
  bool chunked() const { return !options_.flush_each_message; }
  void write_raw(const std::string& bytes, bool data_section);
  void write_data_record(const std::string& record);  // into the open chunk, or the file
  void finish_chunk();
  void flush_file();
  void write_tail();  // the last chunk, DataEnd, summary and footer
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
  uint64_t message_count_ = 0, on_disk_ = 0;
  uint64_t start_time_ = 0, end_time_ = 0;

  // The open chunk: its uncompressed records, and for each channel (log_time, offset) pairs.
  std::string chunk_;
  uint32_t chunk_crc_ = 0;
  uint64_t chunk_start_ = 0, chunk_end_ = 0;
  bool chunk_has_messages_ = false;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_index_;
  std::vector<std::string> chunk_indexes_;     // ChunkIndex records for the summary
  std::vector<std::string> metadata_indexes_;  // MetadataIndex records for the summary
};

}  // namespace tether::record

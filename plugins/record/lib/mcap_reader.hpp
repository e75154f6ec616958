// Reading MCAP logs: a tolerant scan of every record (a log cut short by a crash still gives
// its readable part) and a one-call API for one channel's decoded messages.
#pragma once

#include <cstdint>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace tether::record {

/// A file that is not MCAP at all, a topic that is not in it, or a message that cannot be
/// decoded. The message names the file and, where known, the byte offset.
class McapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct McapSchema {
  uint16_t id = 0;
  std::string name;      ///< e.g. "foxglove.CompressedImage", "tether.Target"
  std::string encoding;  ///< "jsonschema"
  std::string data;      ///< the schema text
};

struct McapChannel {
  uint16_t id = 0;
  uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  ///< "json"
  std::map<std::string, std::string> metadata;  ///< tether writes "tether_type" (Target, Image...)
};

/// A Metadata record: rosbag2 writes "rosbag2" {serialized_metadata, ros_distro}.
struct McapMetadata {
  std::string name;
  std::map<std::string, std::string> entries;
};

/// Where one message lies in the file; its bytes are read on demand.
struct McapMessageRef {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0;  ///< ns; tether writes the packet stamp
  uint64_t publish_time = 0;
  uint64_t data_offset = 0;  ///< file offset of the payload
  uint64_t data_size = 0;
  int32_t chunk_buffer = -1;  ///< >= 0: the payload is in a decompressed chunk, not the file
};

/// What the reader accepts before it allocates anything a record declares. Every length of
/// every record is checked against the bytes that are there (the file, the record, the chunk)
/// first, then against these limits; a record beyond them stops the scan as a corrupt record
/// (kind and byte offset named) instead of allocating what a damaged length field asks for.
struct McapLimits {
  /// Largest record body read into memory (Header, Schema, Channel, Chunk, DataEnd, Footer;
  /// Metadata up to 16 MiB, a longer one is skipped) and largest message payload `read_data`
  /// returns. Message, index, attachment and unknown
  /// records are streamed through the CRC and never held whole.
  static constexpr uint64_t kMaxRecordBytes = uint64_t{1} << 30;  // 1 GiB
  /// Largest uncompressed size of one chunk.
  static constexpr uint64_t kMaxChunkBytes = uint64_t{1} << 30;  // 1 GiB
  /// A chunk's uncompressed size is at most this many times its compressed size, plus 64
  /// bytes: the most each format can expand (lz4: a byte of match length per 255 bytes out;
  /// zstd: an RLE block of 4 bytes gives a 128 KiB block). Uncompressed chunks: exactly 1.
  static constexpr uint64_t kMaxLz4Ratio = 256;
  static constexpr uint64_t kMaxZstdRatio = 32768;
  /// Decompressed chunks kept for read_data (the scan holds one at a time).
  static constexpr uint64_t kChunkCacheBytes = uint64_t{256} << 20;
};

/// How much of a file could be read. A complete file has its footer and a valid summary.
struct McapStatus {
  bool complete = false;       ///< magic at both ends, DataEnd, summary and footer all valid
  std::string problem;         ///< empty when complete: what was wrong and where
  uint64_t file_size = 0;
  uint64_t readable_bytes = 0;  ///< end of the last record read intact
  bool data_crc_checked = false;
  bool summary_crc_checked = false;
  /// A record is not what it says or a CRC does not match: the file was changed, not only cut
  /// short (a cut end leaves `damaged` false). Then the messages read may hold the damage.
  bool damaged = false;
  /// messages()[0, intact_messages) are known to be as written: every message read when the
  /// log is not damaged or its data section CRC matched; otherwise those in chunks whose CRC
  /// matched, up to the first message no CRC vouches for (0 for an unchunked log).
  size_t intact_messages = 0;

  /// "truncated log: read N messages up to byte X of Y (...)" or "complete".
  std::string describe(size_t messages) const;
};

/// Everything in a log except message payloads: schemas, channels, an index of every message
/// in file order, and the status of the scan. Never throws for a damaged data section; throws
/// McapError only when the file cannot be opened or does not start with the MCAP magic.
class McapReader {
 public:
  explicit McapReader(const std::string& path);

  const std::string& path() const { return path_; }
  const std::string& profile() const { return profile_; }
  const std::string& library() const { return library_; }
  const std::map<uint16_t, McapSchema>& schemas() const { return schemas_; }
  const std::map<uint16_t, McapChannel>& channels() const { return channels_; }
  const std::vector<McapMessageRef>& messages() const { return messages_; }
  /// Metadata records of the data section, in file order.
  const std::vector<McapMetadata>& metadata() const { return metadata_; }
  /// Chunks read, by compression ("none", "zstd", "lz4"); empty for an unchunked log.
  const std::map<std::string, uint64_t>& chunk_compressions() const { return chunk_counts_; }
  /// The messages of one channel in log-time order (file order for equal stamps).
  std::vector<McapMessageRef> messages_of(const McapChannel& channel) const;
  /// Same, among the first status().intact_messages messages of the file only.
  std::vector<McapMessageRef> intact_messages_of(const McapChannel& channel) const;
  const McapStatus& status() const { return status_; }

  /// The channel with this topic, or null.
  const McapChannel* find_topic(const std::string& topic) const;
  /// The schema of a channel, or null (schema id 0: no schema).
  const McapSchema* schema_of(const McapChannel& channel) const;
  /// The payload bytes of one message. Throws McapError (file and byte named) when they cannot
  /// be read or are over McapLimits::kMaxRecordBytes.
  std::string read_data(const McapMessageRef& ref) const;

  /// Where a compressed chunk's records lie in the file (McapMessageRef::chunk_buffer indexes
  /// these); they are decompressed again on demand, a few kept (McapLimits::kChunkCacheBytes).
  struct CompressedChunk {
    std::string compression;
    uint64_t record_offset = 0;  ///< of the Chunk record, for messages
    uint64_t data_offset = 0, data_size = 0;  ///< the compressed records in the file
    uint64_t uncompressed_size = 0;
  };

 private:
  void scan();
  void scan_records();
  bool parse_chunk(const std::string& body, uint64_t record_offset);
  const std::string& chunk_records(size_t chunk) const;

  std::string path_, profile_, library_;
  std::map<uint16_t, McapSchema> schemas_;
  std::map<uint16_t, McapChannel> channels_;
  std::vector<McapMessageRef> messages_;
  std::vector<McapMetadata> metadata_;
  std::map<std::string, uint64_t> chunk_counts_;
  McapStatus status_;
  size_t verified_messages_ = 0;  // leading messages inside chunks whose CRC matched
  bool prefix_verified_ = true;   // no message without a matching chunk CRC seen yet
  mutable std::ifstream file_;
  std::vector<CompressedChunk> chunks_;  // compressed chunks
  mutable std::vector<std::pair<size_t, std::string>> chunk_cache_;  // most recent last
};

/// One message of a JSON channel, decoded.
struct DecodedMessage {
  int64_t stamp_ns = 0;  ///< the log time: the packet stamp when tether recorded it
  uint32_t sequence = 0;
  std::string topic;
  std::string schema;       ///< schema name, e.g. "tether.Target"
  std::string tether_type;  ///< channel metadata "tether_type" ("" when another tool wrote it)
  nlohmann::json json;      ///< the message as written (see docs/recording.md for fields)
};

/// True when the file starts with the MCAP magic (false when it cannot be read): for tools that
/// take logs and other formats alike.
bool is_mcap_file(const std::string& path);

/// How a file starts: with the whole MCAP magic, with only a part of it (a log cut inside its
/// first 8 bytes: 1 to 7 bytes, all of them the magic's), or otherwise.
enum class McapMagic { Whole, Partial, None };
McapMagic mcap_magic(const std::string& path);

/// Every message of `topic` in `path`, in log-time order (stable for equal stamps). Throws
/// McapError when the file is not MCAP, the topic is missing (the error lists the topics) or a
/// message is not valid JSON. A damaged or truncated log gives its readable part; `status`
/// (when given) tells whether the log was complete.
std::vector<DecodedMessage> read_channel(const std::string& path, const std::string& topic,
                                         McapStatus* status = nullptr);

}  // namespace tether::record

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

/// How much of a file could be read. A complete file has its footer and a valid summary.
struct McapStatus {
  bool complete = false;       ///< magic at both ends, DataEnd, summary and footer all valid
  std::string problem;         ///< empty when complete: what was wrong and where
  uint64_t file_size = 0;
  uint64_t readable_bytes = 0;  ///< end of the last record read intact
  bool data_crc_checked = false;
  bool summary_crc_checked = false;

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
  /// The messages of one channel in log-time order (file order for equal stamps).
  std::vector<McapMessageRef> messages_of(const McapChannel& channel) const;
  const McapStatus& status() const { return status_; }

  /// The channel with this topic, or null.
  const McapChannel* find_topic(const std::string& topic) const;
  /// The schema of a channel, or null (schema id 0: no schema).
  const McapSchema* schema_of(const McapChannel& channel) const;
  /// The payload bytes of one message.
  std::string read_data(const McapMessageRef& ref) const;

 private:
  void scan();
  void parse_chunk(const std::string& body, uint64_t body_offset);

  std::string path_, profile_, library_;
  std::map<uint16_t, McapSchema> schemas_;
  std::map<uint16_t, McapChannel> channels_;
  std::vector<McapMessageRef> messages_;
  McapStatus status_;
  mutable std::ifstream file_;
  std::vector<std::string> chunk_buffers_;  // decompressed chunk records (none for tether logs)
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

/// Every message of `topic` in `path`, in log-time order (stable for equal stamps). Throws
/// McapError when the file is not MCAP, the topic is missing (the error lists the topics) or a
/// message is not valid JSON. A damaged or truncated log gives its readable part; `status`
/// (when given) tells whether the log was complete.
std::vector<DecodedMessage> read_channel(const std::string& path, const std::string& topic,
                                         McapStatus* status = nullptr);

}  // namespace tether::record

// rosbag2 logs: what `ros2 bag record -s mcap` writes beside and inside its MCAP file, and how
// tether finds and reads a bag someone else wrote.
//
// A bag is a folder DIR holding metadata.yaml and DIR_0.mcap (DIR_1.mcap ... when split). The
// MCAP file has profile "ros2", schemas "ros2msg" (the .msg text with its dependencies),
// messages "cdr", channel metadata "offered_qos_profiles" (a YAML text) and a Metadata record
// "rosbag2" holding the metadata.yaml text ("serialized_metadata") and the ROS distribution.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <tether/message_registry.hpp>

#include "mcap_reader.hpp"
#include "mcap_writer.hpp"

namespace tether::record::rosbag2 {

/// The metadata.yaml format version written: 8 (Jazzy's; Humble and later read it). Its QoS
/// text gives policies as numbers, which every rosbag2 since Foxy reads.
inline constexpr int kMetadataVersion = 8;

/// A publisher's QoS as rosbag2 records it.
struct Qos {
  bool reliable = true;        ///< false: best effort
  bool transient_local = false;  ///< false: volatile
  int depth = 10;              ///< keep-last depth
};
/// The offered_qos_profiles text: a YAML list with one profile (history keep-last, the depth,
/// reliability, durability, infinite deadline, lifespan and lease, automatic liveliness).
std::string offered_qos_profiles(const Qos& qos);

struct TopicInfo {
  std::string name, type;
  std::string serialization_format = "cdr";
  std::string offered_qos_profiles;
  std::string type_description_hash;  ///< RIHS01_...; "" when not known
  uint64_t message_count = 0;
};

struct FileInfo {
  std::string path;  ///< relative to the bag folder
  uint64_t starting_time_ns = 0, duration_ns = 0, message_count = 0;
};

/// rosbag2_bagfile_information.
struct BagInfo {
  int version = kMetadataVersion;
  std::string storage_identifier = "mcap";
  uint64_t starting_time_ns = 0, duration_ns = 0, message_count = 0;
  std::vector<TopicInfo> topics;
  std::string compression_format, compression_mode;  ///< "" (MCAP chunks compress instead)
  std::vector<std::string> relative_file_paths;
  std::vector<FileInfo> files;
  std::map<std::string, std::string> custom_data;
  std::string ros_distro = "jazzy";
};

/// metadata.yaml as rosbag2 writes it (`rosbag2_bagfile_information:` and every key
/// `ros2 bag info` reads); `wrapped` false: the mapping alone, as the MCAP "rosbag2" Metadata
/// record's serialized_metadata holds it.
std::string metadata_yaml(const BagInfo& info, bool wrapped = true);
/// Reads metadata.yaml text (wrapped or not); throws McapError naming `where` and the key
/// that is missing or wrong.
BagInfo parse_metadata_yaml(const std::string& text, const std::string& where);

/// A recorder `path` without the .mcap extension is a bag folder.
bool is_bag_folder_path(const std::string& path);
/// DIR/DIR_0.mcap for bag folder DIR.
std::string bag_file_path(const std::string& folder);
std::string metadata_path(const std::string& folder);

/// The MCAP files a player or `tether log info` reads for `path`: a file is itself; a folder
/// gives the files its metadata.yaml lists (`info` filled, `has_metadata` true) or, without
/// one, its *.mcap files in name order. Throws McapError for a folder with neither, or a
/// metadata.yaml that does not read.
std::vector<std::string> bag_files(const std::string& path, BagInfo* info = nullptr,
                                   bool* has_metadata = nullptr);

/// The ROS 2 forms that decode a channel: cdr messages with a schema the registry knows
/// (tether types in registration order, each with its codec). Empty for other channels.
std::vector<std::pair<std::string, const Ros2Codec*>> ros2_readers(const McapChannel& channel,
                                                                   const McapSchema* schema);

/// Compares a definition read from a file with the registry's for ROS type `root`: "" when
/// every message both describe has the same fields (comments, blank lines, spacing and package
/// prefixes of field types aside), else the first difference ("sensor_msgs/msg/Image: field
/// 'uint32 step' is not in the file's definition").
std::string compare_definitions(const std::string& in_file, const std::string& ours,
                                const std::string& root);

/// Writes a rosbag2 MCAP bag: a folder (DIR/metadata.yaml + DIR/DIR_0.mcap) or one .mcap file
/// (no metadata.yaml; `ros2 bag info FILE.mcap` reads the file's own summary and Metadata).
/// metadata.yaml is written by close(); after a crash, `ros2 bag reindex DIR` rebuilds it and
/// tether reads the folder's .mcap without it.
class BagWriter {
 public:
  /// `options.profile` becomes "ros2". Throws McapError when the folder or file cannot be made.
  BagWriter(const std::string& path, McapWriterOptions options, std::string ros_distro = "jazzy");
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  /// A channel for `topic` (schema `ros_type`, encoding ros2msg, text `definition`).
  uint16_t add_topic(const std::string& topic, const std::string& ros_type,
                     const std::string& definition, const Qos& qos = {});
  /// One serialized message (the whole CDR sample).
  void write(uint16_t channel, uint32_t sequence, uint64_t log_time, const std::string& cdr);
  /// The rosbag2 Metadata record, the MCAP summary, then metadata.yaml. Idempotent.
  void close();

  bool is_folder() const { return folder_; }
  const std::string& path() const { return path_; }  ///< the folder, or the .mcap file
  const std::string& mcap_path() const { return mcap_path_; }
  McapWriter& mcap() { return *writer_; }
  /// The bag's metadata as it stands (what close() writes).
  BagInfo info() const;

 private:
  std::string path_, mcap_path_, ros_distro_;
  bool folder_ = false;
  std::unique_ptr<McapWriter> writer_;
  std::vector<TopicInfo> topics_;  // by channel id
  bool closed_ = false;
};

}  // namespace tether::record::rosbag2

// One Cyclone DDS participant per ROS domain in a process, shared by every ros2 node of every
// graph in it, as one rmw_cyclonedds context is shared by a process's ROS nodes. It carries
// the participant user data ROS 2 expects ("enclave=/;"), publishes ros_discovery_info (the
// graph's ROS nodes and their readers and writers, so they show in `ros2 node list`), and
// watches discovery for endpoints on our topics that cannot match (another type, QoS that is
// not compatible), reporting each pair once, naming both sides.
#pragma once

#include <dds/dds.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "ros_names.hpp"

struct ddsi_sertype;

namespace tether::ros2 {

using Gid = std::array<uint8_t, 16>;

/// The ROS domain of a node's `domain` parameter: the parameter when >= 0, else
/// $ROS_DOMAIN_ID, else 0.
int resolve_domain(int param);

/// The ROS node name a graph's endpoints are listed under when the node gives none: the one
/// set by `tether run` (tether_<graph file stem>), else "tether_<pid>".
std::string default_ros_node_name();
void set_default_ros_node_name(const std::string& name);
/// A valid ROS node name made of `text` (other characters become '_', a leading digit gets
/// a '_' before it).
std::string sanitize_node_name(const std::string& text);

/// Who an endpoint belongs to, for reports: the tether node and its ROS node.
struct Owner {
  std::string tether_node;  ///< "cam_pub"
  std::string ros_node;     ///< "tether_follow"
};

class Domain;

class Writer {
 public:
  ~Writer();
  /// Sends one whole serialized sample; false when DDS refused it (the reason in error()).
  bool write(std::string_view sample);
  /// The same, taking over the bytes (no copy).
  bool write(std::string&& sample);
  const Gid& gid() const { return gid_; }
  dds_entity_t handle() const { return writer_; }
  /// Readers matched now.
  uint32_t matched() const;
  /// Waits up to `timeout_ns` until every matched reliable reader has acknowledged all that
  /// was written (a reader with no room acknowledges only once it has taken some); true when
  /// they have.
  bool wait_for_acks(int64_t timeout_ns);
  std::string error() const { return error_; }

 private:
  friend class Domain;
  Writer() = default;
  std::shared_ptr<Domain> domain_;
  dds_entity_t topic_ = 0, writer_ = 0;
  const ddsi_sertype* sertype_ = nullptr;
  Gid gid_{};
  std::string error_;
};

/// A received sample: its bytes (held in Cyclone's sample, not copied) and DDS source
/// timestamp (wall clock, ns).
struct Sample {
  std::string_view bytes;
  int64_t source_timestamp_ns = 0;
  std::shared_ptr<const void> hold;  ///< keeps `bytes` alive
  /// The source timestamp on tether's clock (steady, as tether::now_ns()): the wall-clock
  /// time converted by the wall-steady offset of now, so that it compares with capture
  /// stamps taken here; the steady time now when the sample has no source timestamp.
  int64_t steady_stamp_ns() const;
};

/// The packet stamp of a received message: its header.stamp where its form has a header
/// (Ros2Header::has_stamp; a non-zero stamp from a decoder that does not set it counts too),
/// else the sample's source timestamp on tether's clock (Twist has no header).
inline int64_t message_stamp(const Sample& s, bool has_stamp, int64_t header_stamp_ns) {
  return has_stamp || header_stamp_ns != 0 ? header_stamp_ns : s.steady_stamp_ns();
}

class Reader {
 public:
  ~Reader();
  /// Waits up to `timeout_ns` for samples and appends what arrived (at most `max`).
  size_t take(std::vector<Sample>& out, int64_t timeout_ns, size_t max = 64);
  /// Samples DDS knows were lost on the way (best effort gaps), in total so far.
  uint64_t lost() const;
  const Gid& gid() const { return gid_; }
  dds_entity_t handle() const { return reader_; }
  /// Writers matched now.
  uint32_t matched() const;

 private:
  friend class Domain;
  Reader() = default;
  std::shared_ptr<Domain> domain_;
  dds_entity_t topic_ = 0, reader_ = 0, readcond_ = 0, waitset_ = 0;
  Gid gid_{};
};

class Domain : public std::enable_shared_from_this<Domain> {
 public:
  /// This process's participant on domain `id`, made on first use; kept while any node holds
  /// it. Throws std::runtime_error when Cyclone cannot create it (bad CYCLONEDDS_URI, ...).
  static std::shared_ptr<Domain> get(int id);
  ~Domain();

  int id() const { return id_; }
  dds_entity_t participant() const { return participant_; }

  /// A writer (reader) of ROS topic `ros_topic` ("/camera/image_raw") and type `ros_type`
  /// ("sensor_msgs/msg/Image"), listed in ros_discovery_info under `owner.ros_node`. Throws
  /// std::runtime_error naming the topic when DDS refuses it.
  std::unique_ptr<Writer> create_writer(const std::string& ros_topic, const std::string& ros_type,
                                        const Qos& qos, const Owner& owner);
  std::unique_ptr<Reader> create_reader(const std::string& ros_topic, const std::string& ros_type,
                                        const Qos& qos, const Owner& owner);

  /// The tether node an endpoint belongs to, once known (nodes learn their name in process()).
  void set_tether_node(const Gid& endpoint, const std::string& tether_node);

  /// Mismatches reported so far (each also logged once as a warning).
  std::vector<std::string> reports() const;

  /// The ROS nodes other participants list in ros_discovery_info ("/ns/name"), as
  /// `ros2 node list` shows them.
  std::vector<std::string> remote_ros_nodes() const;

  /// The ros_discovery_info sample this participant publishes now (whole CDR sample).
  std::string discovery_sample() const;

 private:
  struct Local {
    std::string dds_topic, ros_topic, ros_type;
    bool is_writer = false;
    Qos qos;
    Owner owner;
    dds_entity_t entity = 0;
  };
  struct Remote {
    std::string dds_topic, dds_type;
    bool is_writer = false;
    Qos qos;
    Gid participant{};
  };

  explicit Domain(int id);
  dds_entity_t topic_for(const std::string& dds_topic, const std::string& dds_type,
                         const ddsi_sertype** sertype);
  dds_entity_t create_endpoint(bool writer, const std::string& ros_topic,
                               const std::string& ros_type, const Qos& qos, const Owner& owner,
                               dds_entity_t* topic, const ddsi_sertype** sertype, Gid* gid);
  void add_local(const Gid& gid, Local l);
  void remove_local(const Gid& gid);
  void publish_discovery();
  void monitor();
  void take_builtin(dds_entity_t reader, bool writers);
  void take_discovery_info();
  void check_statuses();
  void compare(const Gid& local_gid, const Local& l, const Gid& remote_gid, const Remote& r);
  void report(const std::string& key, const std::string& text);
  std::string describe_remote(const Gid& gid, const Remote& r) const;

  friend class Writer;
  friend class Reader;

  int id_;
  dds_entity_t participant_ = 0, discovery_writer_ = 0, discovery_reader_ = 0;
  dds_entity_t builtin_pub_ = 0, builtin_sub_ = 0, waitset_ = 0, guard_ = 0;
  const ddsi_sertype* discovery_type_ = nullptr;
  Gid participant_gid_{};

  mutable std::mutex mutex_;
  std::map<Gid, Local> locals_;
  std::map<Gid, Remote> remotes_;
  std::map<Gid, std::string> remote_ros_nodes_;  ///< endpoint gid -> "/ns/name" (discovery info)
  std::map<Gid, std::vector<std::string>> participant_nodes_;  ///< participant -> its ROS nodes
  std::map<std::string, std::pair<dds_entity_t, const ddsi_sertype*>> topics_;
  std::map<std::string, bool> reported_;
  std::vector<std::string> reports_;
  std::map<dds_entity_t, uint32_t> status_counts_;
  std::atomic<bool> stop_{false};
  std::thread monitor_;
};

/// ParticipantEntitiesInfo (rmw_dds_common, Jazzy: 16-byte gids) as CDR and back.
struct NodeEntities {
  std::string ns = "/", name;
  std::vector<Gid> readers, writers;
};
struct ParticipantEntities {
  Gid gid{};
  std::vector<NodeEntities> nodes;
};
std::string encode_participant_entities(const ParticipantEntities& info);
/// Throws tether::CodecError (a std::runtime_error) naming the field for a sample that is not
/// one: a truncated sample, a count or string past its end, another encapsulation.
ParticipantEntities decode_participant_entities(std::string_view sample);
/// "0110c4e3...".
std::string gid_hex(const Gid& g);

}  // namespace tether::ros2

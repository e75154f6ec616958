#include "dds_domain.hpp"

#include <dds/ddsi/ddsi_serdata.h>
#include <dds/ddsi/ddsi_sertype.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <cstring>
#include <set>
#include <stdexcept>

#include "raw_cdr_type.hpp"
#include "tether/cdr.hpp"

namespace tether::ros2 {
namespace {

const char* kDiscoveryTopic = "ros_discovery_info";
const char* kDiscoveryType = "rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_";
const char* kDiscoveryRosType = "rmw_dds_common/msg/ParticipantEntitiesInfo";

std::mutex& node_name_mutex() {
  static std::mutex m;
  return m;
}
std::string& node_name_storage() {
  static std::string s;
  return s;
}

Gid gid_of(dds_entity_t e) {
  dds_guid_t g;
  Gid out{};
  if (dds_get_guid(e, &g) == DDS_RETCODE_OK) std::memcpy(out.data(), g.v, 16);
  return out;
}
Gid gid_of(const dds_guid_t& g) {
  Gid out{};
  std::memcpy(out.data(), g.v, 16);
  return out;
}

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

// Reader and writer QoS as rmw_cyclonedds makes them for a ROS profile.
QosPtr make_qos(const Qos& q) {
  QosPtr qos(dds_create_qos());
  dds_qset_writer_data_lifecycle(qos.get(), false);
  if (q.keep_all) {
    // Reliable KEEP_ALL with at most `depth` samples held: a reader with `depth` unread
    // samples accepts no more (they are not acknowledged and come again), so the writer's
    // unacknowledged samples pile up and its write waits: the push-back of a block edge.
    const int32_t limit = q.depth > 0 ? q.depth : DDS_LENGTH_UNLIMITED;
    dds_qset_history(qos.get(), DDS_HISTORY_KEEP_ALL, 0);
    dds_qset_resource_limits(qos.get(), limit, DDS_LENGTH_UNLIMITED, limit);
  } else {
    dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, q.depth);
  }
  dds_qset_reliability(qos.get(), q.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       q.reliable ? DDS_INFINITY : 0);
  if (q.transient_local) {
    dds_qset_durability(qos.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_durability_service(qos.get(), 0, q.keep_all ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST,
                                q.keep_all ? 0 : q.depth, DDS_LENGTH_UNLIMITED,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  } else {
    dds_qset_durability(qos.get(), DDS_DURABILITY_VOLATILE);
  }
  dds_qset_liveliness(qos.get(), DDS_LIVELINESS_AUTOMATIC, DDS_INFINITY);
  dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos.get(), 1, &xcdr1);
  return qos;
}

Qos qos_of(const dds_qos_t* qos) {
  Qos q;
  dds_reliability_kind_t rk;
  dds_duration_t block;
  if (dds_qget_reliability(qos, &rk, &block)) q.reliable = rk == DDS_RELIABILITY_RELIABLE;
  dds_durability_kind_t dk;
  if (dds_qget_durability(qos, &dk)) q.transient_local = dk != DDS_DURABILITY_VOLATILE;
  dds_history_kind_t hk;
  int32_t depth;
  if (dds_qget_history(qos, &hk, &depth)) {
    q.keep_all = hk == DDS_HISTORY_KEEP_ALL;
    q.depth = depth;
    // A KEEP_ALL endpoint's bound is its resource limit (0: none).
    int32_t max_samples = 0, max_instances = 0, per_instance = 0;
    if (q.keep_all)
      q.depth = dds_qget_resource_limits(qos, &max_samples, &max_instances, &per_instance) &&
                        max_samples > 0
                    ? max_samples
                    : 0;
  }
  return q;
}

const char* policy_name(uint32_t id) {
  switch (id) {
    case DDS_DURABILITY_QOS_POLICY_ID: return "DURABILITY";
    case DDS_DEADLINE_QOS_POLICY_ID: return "DEADLINE";
    case DDS_LIVELINESS_QOS_POLICY_ID: return "LIVELINESS";
    case DDS_RELIABILITY_QOS_POLICY_ID: return "RELIABILITY";
    case DDS_HISTORY_QOS_POLICY_ID: return "HISTORY";
    case DDS_OWNERSHIP_QOS_POLICY_ID: return "OWNERSHIP";
    case DDS_DATA_REPRESENTATION_QOS_POLICY_ID: return "DATA_REPRESENTATION";
    case DDS_TYPE_CONSISTENCY_ENFORCEMENT_QOS_POLICY_ID: return "TYPE_CONSISTENCY";
    default: return "another policy";
  }
}

}  // namespace

// ParticipantEntitiesInfo in the framework's XCDR1 writer and reader (tether/cdr.hpp), which
// check every length against the bytes left.
namespace {
void write_gid(cdr::Writer& w, const Gid& g) { w.array(g.data(), g.size()); }
Gid read_gid(cdr::Reader& r, const char* field) {
  Gid g{};
  r.array(field, g.data(), g.size());
  return g;
}
}  // namespace

std::string encode_participant_entities(const ParticipantEntities& info) {
  cdr::Writer w;
  write_gid(w, info.gid);
  w.sequence_length(info.nodes.size());
  for (const auto& n : info.nodes) {
    w.string(n.ns);
    w.string(n.name);
    w.sequence_length(n.readers.size());
    for (const auto& g : n.readers) write_gid(w, g);
    w.sequence_length(n.writers.size());
    for (const auto& g : n.writers) write_gid(w, g);
  }
  return w.take();
}

ParticipantEntities decode_participant_entities(std::string_view sample) {
  cdr::Reader r(sample, kDiscoveryRosType);
  ParticipantEntities info;
  info.gid = read_gid(r, "gid.data");
  // A node is at least two empty strings (4 + 1 bytes each) and two counts.
  const size_t nodes = r.sequence_length("node_entities_info_seq", 4 * 4);
  for (size_t k = 0; k < nodes; ++k) {
    NodeEntities n;
    n.ns = r.string("node_entities_info_seq.node_namespace");
    n.name = r.string("node_entities_info_seq.node_name");
    const size_t readers = r.sequence_length("node_entities_info_seq.reader_gid_seq", 16);
    for (size_t i = 0; i < readers; ++i) n.readers.push_back(read_gid(r, "reader_gid_seq.data"));
    const size_t writers = r.sequence_length("node_entities_info_seq.writer_gid_seq", 16);
    for (size_t i = 0; i < writers; ++i) n.writers.push_back(read_gid(r, "writer_gid_seq.data"));
    info.nodes.push_back(std::move(n));
  }
  return info;
}

std::string gid_hex(const Gid& g) {
  static const char* hex = "0123456789abcdef";
  std::string s;
  for (size_t i = 0; i < g.size(); ++i) {
    if (i && i % 4 == 0) s += '.';
    s += hex[g[i] >> 4];
    s += hex[g[i] & 15];
  }
  return s;
}

int resolve_domain(int param) {
  if (param >= 0) return param;
  if (const char* env = std::getenv("ROS_DOMAIN_ID")) {
    char* end = nullptr;
    long v = std::strtol(env, &end, 10);
    if (end != env && *end == '\0' && v >= 0 && v <= 232) return static_cast<int>(v);
    spdlog::warn("ROS_DOMAIN_ID='{}' is not a domain id (0..232); using domain 0", env);
  }
  return 0;
}

std::string sanitize_node_name(const std::string& text) {
  std::string s;
  for (char c : text) s += std::isalnum(static_cast<unsigned char>(c)) || c == '_' ? c : '_';
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) s = "_" + s;
  return s;
}

std::string default_ros_node_name() {
  std::lock_guard<std::mutex> lock(node_name_mutex());
  if (!node_name_storage().empty()) return node_name_storage();
  return "tether_" + std::to_string(::getpid());
}

void set_default_ros_node_name(const std::string& name) {
  std::lock_guard<std::mutex> lock(node_name_mutex());
  node_name_storage() = sanitize_node_name(name);
}

// --- Domain ---

std::shared_ptr<Domain> Domain::get(int id) {
  static std::mutex m;
  static std::map<int, std::weak_ptr<Domain>> domains;
  std::lock_guard<std::mutex> lock(m);
  if (auto d = domains[id].lock()) return d;
  std::shared_ptr<Domain> d(new Domain(id));
  domains[id] = d;
  d->monitor_ = std::thread([raw = d.get()] { raw->monitor(); });
  return d;
}

Domain::Domain(int id) : id_(id) {
  QosPtr pq(dds_create_qos());
  const std::string user_data = "enclave=/;";
  dds_qset_userdata(pq.get(), user_data.data(), user_data.size());
  participant_ = dds_create_participant(static_cast<dds_domainid_t>(id), pq.get(), nullptr);
  if (participant_ < 0)
    throw std::runtime_error("Cyclone DDS could not create a participant on domain " +
                             std::to_string(id) + ": " + dds_strretcode(participant_) +
                             " (check CYCLONEDDS_URI and ROS_DOMAIN_ID)");
  participant_gid_ = gid_of(participant_);

  // ros_discovery_info as rmw_cyclonedds publishes it: reliable, transient-local, keep-last 1.
  Qos dq;
  dq.reliable = true;
  dq.transient_local = true;
  dq.depth = 1;
  const dds_entity_t dtopic = topic_for(kDiscoveryTopic, kDiscoveryType, &discovery_type_);
  QosPtr wq = make_qos(dq);
  discovery_writer_ = dds_create_writer(participant_, dtopic, wq.get(), nullptr);
  QosPtr rq = make_qos(dq);
  dds_qset_history(rq.get(), DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  dds_qset_ignorelocal(rq.get(), DDS_IGNORELOCAL_PARTICIPANT);
  discovery_reader_ = dds_create_reader(participant_, dtopic, rq.get(), nullptr);
  builtin_pub_ = dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  builtin_sub_ = dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr);
  if (discovery_writer_ < 0 || discovery_reader_ < 0 || builtin_pub_ < 0 || builtin_sub_ < 0) {
    dds_delete(participant_);
    throw std::runtime_error("Cyclone DDS: could not create the discovery endpoints on domain " +
                             std::to_string(id));
  }
  waitset_ = dds_create_waitset(participant_);
  guard_ = dds_create_guardcondition(participant_);
  for (dds_entity_t r : {builtin_pub_, builtin_sub_, discovery_reader_}) {
    dds_set_status_mask(r, DDS_DATA_AVAILABLE_STATUS);
    dds_waitset_attach(waitset_, r, r);
  }
  dds_waitset_attach(waitset_, guard_, guard_);
  publish_discovery();
}

Domain::~Domain() {
  stop_ = true;
  if (guard_ > 0) dds_set_guardcondition(guard_, true);
  if (monitor_.joinable()) monitor_.join();
  if (participant_ > 0) dds_delete(participant_);
}

dds_entity_t Domain::topic_for(const std::string& dds_topic, const std::string& dds_type,
                               const ddsi_sertype** sertype) {
  auto it = topics_.find(dds_topic);
  if (it != topics_.end()) {
    if (it->second.second->type_name != dds_type)
      throw std::runtime_error("DDS topic " + dds_topic + " is already used in this process with type " +
                               ros_type_name(it->second.second->type_name) + ", not " +
                               ros_type_name(dds_type) + "; one topic carries one type");
    *sertype = it->second.second;
    return it->second.first;
  }
  ddsi_sertype* st = make_raw_cdr_sertype(dds_type);
  const dds_entity_t t = dds_create_topic_sertype(participant_, dds_topic.c_str(), &st, nullptr,
                                                  nullptr, nullptr);
  if (t < 0) {
    ddsi_sertype_free(st);
    throw std::runtime_error("Cyclone DDS refused topic " + dds_topic + " of type " + dds_type +
                             ": " + dds_strretcode(t));
  }
  topics_[dds_topic] = {t, st};
  *sertype = st;
  return t;
}

// What a writer and a reader of a ROS topic share: the names checked, the topic (one per DDS
// topic name in this process) and the DDS entity made with the profile's QoS.
dds_entity_t Domain::create_endpoint(bool writer, const std::string& ros_topic,
                                     const std::string& ros_type, const Qos& qos,
                                     const Owner& owner, dds_entity_t* topic,
                                     const ddsi_sertype** sertype, Gid* gid) {
  const std::string dtype = dds_type_name(ros_type);
  if (dtype.empty()) throw std::runtime_error("'" + ros_type + "' is not a ROS type name (pkg/msg/Name)");
  const std::string dtopic = dds_topic_name(ros_topic);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    *topic = topic_for(dtopic, dtype, sertype);
  }
  QosPtr q = make_qos(qos);
  const dds_entity_t e = writer ? dds_create_writer(participant_, *topic, q.get(), nullptr)
                                : dds_create_reader(participant_, *topic, q.get(), nullptr);
  if (e < 0)
    throw std::runtime_error("Cyclone DDS refused a " + std::string(writer ? "writer" : "reader") +
                             " on " + ros_topic + " (" + qos.describe() + "): " + dds_strretcode(e));
  *gid = gid_of(e);
  add_local(*gid, Local{dtopic, ros_topic, ros_type, writer, qos, owner, e});
  return e;
}

std::unique_ptr<Writer> Domain::create_writer(const std::string& ros_topic,
                                              const std::string& ros_type, const Qos& qos,
                                              const Owner& owner) {
  std::unique_ptr<Writer> w(new Writer());
  w->writer_ = create_endpoint(true, ros_topic, ros_type, qos, owner, &w->topic_, &w->sertype_, &w->gid_);
  w->domain_ = shared_from_this();  // set last: a Writer that failed is not listed to remove
  return w;
}

std::unique_ptr<Reader> Domain::create_reader(const std::string& ros_topic,
                                              const std::string& ros_type, const Qos& qos,
                                              const Owner& owner) {
  std::unique_ptr<Reader> r(new Reader());
  const ddsi_sertype* st = nullptr;
  r->reader_ = create_endpoint(false, ros_topic, ros_type, qos, owner, &r->topic_, &st, &r->gid_);
  r->domain_ = shared_from_this();
  r->readcond_ = dds_create_readcondition(r->reader_, DDS_ANY_STATE);
  r->waitset_ = dds_create_waitset(participant_);
  dds_waitset_attach(r->waitset_, r->readcond_, r->reader_);
  return r;
}

void Domain::add_local(const Gid& gid, Local l) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    locals_[gid] = std::move(l);
  }
  publish_discovery();
}

void Domain::remove_local(const Gid& gid) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    locals_.erase(gid);
  }
  publish_discovery();
}

void Domain::set_tether_node(const Gid& endpoint, const std::string& tether_node) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = locals_.find(endpoint);
  if (it != locals_.end()) it->second.owner.tether_node = tether_node;
}

std::string Domain::discovery_sample() const {
  ParticipantEntities info;
  info.gid = participant_gid_;
  std::map<std::string, NodeEntities> nodes;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [gid, l] : locals_) {
      NodeEntities& n = nodes[l.owner.ros_node];
      n.name = l.owner.ros_node;
      (l.is_writer ? n.writers : n.readers).push_back(gid);
    }
  }
  for (auto& [name, n] : nodes) info.nodes.push_back(std::move(n));
  return encode_participant_entities(info);
}

void Domain::publish_discovery() {
  const std::string sample = discovery_sample();
  ddsi_serdata* d = make_raw_cdr_serdata(discovery_type_, sample);
  if (!d) return;
  const dds_return_t rc = dds_writecdr(discovery_writer_, d);
  if (rc < 0) spdlog::warn("ros2: could not publish ros_discovery_info: {}", dds_strretcode(rc));
}

std::vector<std::string> Domain::reports() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return reports_;
}

void Domain::report(const std::string& key, const std::string& text) {
  // Under mutex_.
  if (reported_[key]) return;
  reported_[key] = true;
  reports_.push_back(text);
  spdlog::warn("ros2: {}", text);
}

void Domain::monitor() {
  std::vector<dds_attach_t> triggered(8);
  while (!stop_) {
    dds_waitset_wait(waitset_, triggered.data(), triggered.size(), DDS_MSECS(200));
    if (stop_) break;
    take_builtin(builtin_pub_, true);
    take_builtin(builtin_sub_, false);
    take_discovery_info();
    check_statuses();
  }
}

void Domain::take_builtin(dds_entity_t reader, bool writers) {
  constexpr int N = 32;
  void* samples[N] = {nullptr};
  dds_sample_info_t infos[N];
  for (;;) {
    const dds_return_t n = dds_take(reader, samples, infos, N, N);
    if (n <= 0) break;
    std::lock_guard<std::mutex> lock(mutex_);
    for (int i = 0; i < n; ++i) {
      const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
      const Gid gid = gid_of(e->key);
      if (!infos[i].valid_data || infos[i].instance_state != DDS_IST_ALIVE) {
        remotes_.erase(gid);
        continue;
      }
      Remote r{e->topic_name ? e->topic_name : "", e->type_name ? e->type_name : "", writers,
               e->qos ? qos_of(e->qos) : Qos{}, gid_of(e->participant_key)};
      remotes_[gid] = r;
      for (const auto& [lgid, l] : locals_) compare(lgid, l, gid, r);
    }
    dds_return_loan(reader, samples, n);
  }
  // Locals made after a remote was seen are compared here too (cheap: few endpoints).
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [lgid, l] : locals_)
    for (const auto& [rgid, r] : remotes_) compare(lgid, l, rgid, r);
}

void Domain::take_discovery_info() {
  ddsi_serdata* bufs[16];
  dds_sample_info_t infos[16];
  for (;;) {
    const dds_return_t n = dds_takecdr(discovery_reader_, bufs, 16, infos, DDS_ANY_STATE);
    if (n <= 0) break;
    for (int i = 0; i < n; ++i) {
      if (infos[i].valid_data) {
        try {
          const ParticipantEntities p = decode_participant_entities(raw_cdr_bytes(bufs[i]));
          std::lock_guard<std::mutex> lock(mutex_);
          std::vector<std::string>& names = participant_nodes_[p.gid];
          names.clear();
          for (const auto& node : p.nodes) {
            const std::string full = (node.ns == "/" ? "" : node.ns) + "/" + node.name;
            names.push_back(full);
            for (const auto& g : node.readers) remote_ros_nodes_[g] = full;
            for (const auto& g : node.writers) remote_ros_nodes_[g] = full;
          }
        } catch (const std::exception& e) {
          spdlog::debug("ros2: unreadable ros_discovery_info sample: {}", e.what());
        }
      }
      ddsi_serdata_unref(bufs[i]);
    }
  }
}

std::vector<std::string> Domain::remote_ros_nodes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::set<std::string> all;
  for (const auto& [gid, names] : participant_nodes_) all.insert(names.begin(), names.end());
  return std::vector<std::string>(all.begin(), all.end());
}

std::string Domain::describe_remote(const Gid& gid, const Remote& r) const {
  std::string who = std::string(r.is_writer ? "writer " : "reader ") + gid_hex(gid);
  auto it = remote_ros_nodes_.find(gid);
  if (it != remote_ros_nodes_.end()) who += " of ROS node " + it->second;
  else who += " of participant " + gid_hex(r.participant);
  if (r.participant == participant_gid_) who += " (this process)";
  return who;
}

void Domain::compare(const Gid& lgid, const Local& l, const Gid& rgid, const Remote& r) {
  if (lgid == rgid || l.is_writer == r.is_writer || r.dds_topic != l.dds_topic) return;
  const std::string local = std::string(l.is_writer ? "writer" : "reader") + " of tether node '" +
                            l.owner.tether_node + "' (ROS node /" + l.owner.ros_node + ")";
  const std::string remote = describe_remote(rgid, r);
  const std::string ltype = l.ros_type, rtype = ros_type_name(r.dds_type);
  if (dds_type_name(ltype) != r.dds_type) {
    report("type|" + gid_hex(lgid) + "|" + gid_hex(rgid),
           "type mismatch on " + l.ros_topic + ": " + local + (l.is_writer ? " writes " : " reads ") +
               ltype + ", " + remote + (r.is_writer ? " writes " : " reads ") + rtype +
               "; they do not connect (give both the same type)");
    return;
  }
  const Qos& wq = l.is_writer ? l.qos : r.qos;
  const Qos& rq = l.is_writer ? r.qos : l.qos;
  const std::string why = qos_mismatch(wq, rq);
  if (why.empty()) return;
  report("qos|" + gid_hex(lgid) + "|" + gid_hex(rgid),
         "QoS mismatch on " + l.ros_topic + ": " + local + (l.is_writer ? " offers " : " asks for ") +
             l.qos.describe() + ", " + remote + (r.is_writer ? " offers " : " asks for ") +
             r.qos.describe() + " (" + why + "); they do not connect (e.g. qos: best_effort or "
             "sensor_data on the reader, or a reliable writer)");
}

void Domain::check_statuses() {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [gid, l] : locals_) {
    uint32_t total = 0, policy = 0;
    const char* what = nullptr;
    if (l.is_writer) {
      dds_offered_incompatible_qos_status_t s;
      if (dds_get_offered_incompatible_qos_status(l.entity, &s) != DDS_RETCODE_OK) continue;
      total = s.total_count;
      policy = s.last_policy_id;
      what = "offered-incompatible-QoS";
    } else {
      dds_requested_incompatible_qos_status_t s;
      if (dds_get_requested_incompatible_qos_status(l.entity, &s) != DDS_RETCODE_OK) continue;
      total = s.total_count;
      policy = s.last_policy_id;
      what = "requested-incompatible-QoS";
    }
    uint32_t& seen = status_counts_[l.entity];
    if (total > seen) {
      seen = total;
      report("status|" + gid_hex(gid) + "|" + std::to_string(total),
             "Cyclone DDS reports " + std::string(what) + " on " + l.ros_topic + " for the " +
                 (l.is_writer ? "writer" : "reader") + " of tether node '" + l.owner.tether_node +
                 "' (" + l.qos.describe() + "): policy " + policy_name(policy) + ", " +
                 std::to_string(total) + " endpoint(s) so far");
    }
  }
  for (const auto& [name, t] : topics_) {
    dds_inconsistent_topic_status_t s;
    if (dds_get_inconsistent_topic_status(t.first, &s) != DDS_RETCODE_OK) continue;
    uint32_t& seen = status_counts_[t.first];
    if (s.total_count > seen) {
      seen = s.total_count;
      report("inconsistent|" + name + "|" + std::to_string(s.total_count),
             "Cyclone DDS reports an inconsistent topic " + name + " (type " +
                 ros_type_name(t.second->type_name) + " here): another participant uses the "
                 "name with another type");
    }
  }
}

// --- Writer / Reader ---

int64_t Sample::steady_stamp_ns() const {
  const int64_t steady = std::chrono::duration_cast<std::chrono::nanoseconds>(
                             std::chrono::steady_clock::now().time_since_epoch())
                             .count();
  if (source_timestamp_ns <= 0 || source_timestamp_ns == DDS_TIME_INVALID) return steady;
  return source_timestamp_ns - (dds_time() - steady);
}

Writer::~Writer() {
  if (writer_ > 0) dds_delete(writer_);
  if (domain_) domain_->remove_local(gid_);
}

bool Writer::write(std::string_view sample) { return write(std::string(sample)); }

bool Writer::write(std::string&& sample) {
  ddsi_serdata* d = make_raw_cdr_serdata(sertype_, std::move(sample));
  if (!d) {
    error_ = "out of memory";
    return false;
  }
  const dds_return_t rc = dds_writecdr(writer_, d);
  if (rc < 0) {
    error_ = dds_strretcode(rc);
    return false;
  }
  return true;
}

bool Writer::wait_for_acks(int64_t timeout_ns) {
  return dds_wait_for_acks(writer_, timeout_ns) == DDS_RETCODE_OK;
}

uint32_t Writer::matched() const {
  dds_publication_matched_status_t s;
  return dds_get_publication_matched_status(writer_, &s) == DDS_RETCODE_OK ? s.current_count : 0;
}

Reader::~Reader() {
  if (waitset_ > 0) dds_delete(waitset_);
  if (reader_ > 0) dds_delete(reader_);
  if (domain_) domain_->remove_local(gid_);
}

size_t Reader::take(std::vector<Sample>& out, int64_t timeout_ns, size_t max) {
  dds_attach_t hit;
  if (dds_waitset_wait(waitset_, &hit, 1, timeout_ns) <= 0) return 0;
  size_t got = 0;
  ddsi_serdata* bufs[64];
  dds_sample_info_t infos[64];
  while (got < max) {
    const uint32_t want = static_cast<uint32_t>(std::min<size_t>(64, max - got));
    const dds_return_t n = dds_takecdr(reader_, bufs, want, infos, DDS_ANY_STATE);
    if (n <= 0) break;
    for (int i = 0; i < n; ++i) {
      if (infos[i].valid_data) {
        std::shared_ptr<const void> hold(bufs[i], [](const void* d) {
          ddsi_serdata_unref(static_cast<ddsi_serdata*>(const_cast<void*>(d)));
        });
        out.push_back(Sample{raw_cdr_bytes(bufs[i]), infos[i].source_timestamp, std::move(hold)});
        ++got;
      } else {
        ddsi_serdata_unref(bufs[i]);
      }
    }
  }
  return got;
}

uint64_t Reader::lost() const {
  dds_sample_lost_status_t s;
  return dds_get_sample_lost_status(reader_, &s) == DDS_RETCODE_OK ? s.total_count : 0;
}

uint32_t Reader::matched() const {
  dds_subscription_matched_status_t s;
  return dds_get_subscription_matched_status(reader_, &s) == DDS_RETCODE_OK ? s.current_count : 0;
}

}  // namespace tether::ros2

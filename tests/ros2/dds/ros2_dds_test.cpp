// ROS 2 over Cyclone DDS (plugins/ros2), on loopback only: CYCLONEDDS_URI is set by CTest
// to cyclonedds_loopback.xml. Each test process takes a domain of its own (from its pid), so
// tests running side by side never see each other.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include <tether/framework_messages.hpp>
#include <tether/graph.hpp>
#include <tether/message_registry.hpp>
#include <tether/registry.hpp>
#include <tether/runtime.hpp>
#include <tether/types.hpp>

#include "../ros2_cases.hpp"
#include "dds_domain.hpp"
#include "raw_cdr_type.hpp"
#include "scratch.hpp"

namespace {

using namespace tether::ros2;
using tether_test::scratch_path;
using tether_test::slurp;

int test_domain() { return 100 + static_cast<int>(::getpid() % 100); }

void load_plugins() {
  static bool done = [] {
    auto& reg = tether::PluginRegistry::global();
    EXPECT_TRUE(reg.load_file(std::string(TETHER_PLUGIN_DIR) + "/libtether_ros2_nodes.so"));
    EXPECT_TRUE(reg.load_file(std::string(TETHER_ROS2_TEST_PLUGIN_DIR) + "/libros2_test_nodes.so"));
    return true;
  }();
  (void)done;
  tether::register_framework_messages();
}

template <class F>
bool wait_until(F f, double seconds = 10) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    if (f()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return f();
}

std::string hex(const std::string& b) {
  static const char* d = "0123456789abcdef";
  std::string out;
  for (unsigned char c : b) {
    out += d[c >> 4];
    out += d[c & 15];
  }
  return out;
}

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> v;
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) v.push_back(l);
  return v;
}

// A raw Cyclone participant and endpoints of the C API beside tether's, as another program
// on the domain would be.
struct RawPeer {
  dds_entity_t pp = 0;
  explicit RawPeer(int domain) { pp = dds_create_participant(domain, nullptr, nullptr); }
  ~RawPeer() {
    if (pp > 0) dds_delete(pp);
  }
  std::map<dds_entity_t, const ddsi_sertype*> types;  // writer -> its topic's sertype
  const ddsi_sertype* last_type = nullptr;
  dds_entity_t topic(const std::string& name, const std::string& type) {
    ddsi_sertype* st = make_raw_cdr_sertype(type);
    const dds_entity_t t = dds_create_topic_sertype(pp, name.c_str(), &st, nullptr, nullptr, nullptr);
    last_type = st;
    return t;
  }
  static dds_qos_t* qos(bool reliable, bool transient_local, int depth) {
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                         DDS_SECS(1));
    dds_qset_durability(q, transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
    return q;
  }
  dds_entity_t writer(dds_entity_t t, bool reliable, bool tl = false, int depth = 10) {
    dds_qos_t* q = qos(reliable, tl, depth);
    const dds_entity_t w = dds_create_writer(pp, t, q, nullptr);
    dds_delete_qos(q);
    types[w] = last_type;
    return w;
  }
  dds_entity_t reader(dds_entity_t t, bool reliable, bool tl = false, int depth = 10) {
    dds_qos_t* q = qos(reliable, tl, depth);
    const dds_entity_t r = dds_create_reader(pp, t, q, nullptr);
    dds_delete_qos(q);
    return r;
  }
  bool write(dds_entity_t w, const std::string& bytes) {
    return dds_writecdr(w, make_raw_cdr_serdata(types.at(w), bytes)) >= 0;
  }
  static bool matched(dds_entity_t w) {
    dds_publication_matched_status_t s;
    return dds_get_publication_matched_status(w, &s) == DDS_RETCODE_OK && s.current_count > 0;
  }
};

// --- names and QoS ---

TEST(Ros2Names, TopicAndTypeNamesAsRmwCyclonedds) {
  EXPECT_EQ(dds_topic_name("/camera/image_raw"), "rt/camera/image_raw");
  EXPECT_EQ(dds_topic_name("cmd_vel"), "rt/cmd_vel");
  EXPECT_EQ(ros_topic_name("rt/camera/image_raw"), "/camera/image_raw");
  EXPECT_EQ(ros_topic_name("ros_discovery_info"), "");
  EXPECT_EQ(dds_type_name("sensor_msgs/msg/Image"), "sensor_msgs::msg::dds_::Image_");
  EXPECT_EQ(ros_type_name("sensor_msgs::msg::dds_::Image_"), "sensor_msgs/msg/Image");
  EXPECT_EQ(ros_type_name("rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_"),
            "rmw_dds_common/msg/ParticipantEntitiesInfo");
  EXPECT_EQ(dds_type_name("Image"), "");
  EXPECT_EQ(check_topic_name("/camera/image_raw"), "");
  EXPECT_EQ(check_topic_name("cmd_vel"), "");
  for (const char* bad : {"", "/", "/a//b", "/a/", "/1cam", "/cam era", "/a-b", "~/x", "/a__b"})
    EXPECT_NE(check_topic_name(bad), "") << bad;
}

TEST(Ros2Names, QosProfiles) {
  EXPECT_EQ(qos_profile("default", 0).describe(), "reliable, volatile, keep-last 10");
  EXPECT_EQ(qos_profile("sensor_data", 0).describe(), "best effort, volatile, keep-last 5");
  EXPECT_EQ(qos_profile("best_effort", 3).describe(), "best effort, volatile, keep-last 3");
  EXPECT_EQ(qos_profile("reliable", 0, true).describe(), "reliable, transient-local, keep-last 10");
  EXPECT_THROW(qos_profile("fast", 0), std::invalid_argument);
  EXPECT_EQ(qos_mismatch(qos_profile("best_effort", 0), qos_profile("reliable", 0)),
            "reliability: the reader asks for reliable, the writer offers best effort");
  EXPECT_EQ(qos_mismatch(qos_profile("reliable", 0), qos_profile("best_effort", 0)), "");
}

TEST(Ros2Discovery, ParticipantEntitiesInfoRoundTrip) {
  ParticipantEntities p;
  for (int i = 0; i < 16; ++i) p.gid[i] = static_cast<uint8_t>(i);
  NodeEntities n;
  n.name = "tether_g";
  n.writers.push_back(p.gid);
  n.readers.push_back(Gid{});
  p.nodes.push_back(n);
  const std::string b = encode_participant_entities(p);
  // header, gid, node count, "/", "tether_g", 1 reader gid, 1 writer gid
  EXPECT_EQ(b.substr(0, 4), std::string("\0\1\0\0", 4));
  EXPECT_EQ(b.size(), 4u + 16 + 4 + (4 + 2 + 2) + (4 + 9 + 3) + 4 + 16 + 4 + 16);
  const ParticipantEntities q = decode_participant_entities(b);
  EXPECT_EQ(q.gid, p.gid);
  ASSERT_EQ(q.nodes.size(), 1u);
  EXPECT_EQ(q.nodes[0].ns, "/");
  EXPECT_EQ(q.nodes[0].name, "tether_g");
  EXPECT_EQ(q.nodes[0].writers, n.writers);
  EXPECT_THROW(decode_participant_entities(b.substr(0, 30)), std::runtime_error);
  std::string lie = b;
  lie[20] = '\x7f';  // node count past the end
  EXPECT_THROW(decode_participant_entities(lie), std::runtime_error);
}

// --- on the wire ---

TEST(Ros2Dds, DiscoveryInfoPublishedAndDecodes) {
  tether::register_framework_messages();
  const int dom = test_domain();
  auto d = Domain::get(dom);
  auto w = d->create_writer("/tether_test/chatter", "geometry_msgs/msg/Twist",
                            qos_profile("default", 0), Owner{"pub", "tether_test_graph"});
  RawPeer peer(dom);
  ASSERT_GT(peer.pp, 0);
  const dds_entity_t t = peer.topic("ros_discovery_info", "rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_");
  ASSERT_GT(t, 0);
  const dds_entity_t r = peer.reader(t, true, true, 1);
  ASSERT_GT(r, 0);
  dds_guid_t pg;
  ASSERT_EQ(dds_get_guid(d->participant(), &pg), DDS_RETCODE_OK);
  bool found = false;
  ParticipantEntities info;
  ASSERT_TRUE(wait_until([&] {
    ddsi_serdata* buf[8];
    dds_sample_info_t si[8];
    const int n = dds_takecdr(r, buf, 8, si, DDS_ANY_STATE);
    for (int i = 0; i < n; ++i) {
      if (si[i].valid_data) {
        const ParticipantEntities p = decode_participant_entities(raw_cdr_bytes(buf[i]));
        if (std::memcmp(p.gid.data(), pg.v, 16) == 0 && !p.nodes.empty()) {
          info = p;
          found = true;
        }
      }
      ddsi_serdata_unref(buf[i]);
    }
    return found;
  }));
  ASSERT_EQ(info.nodes.size(), 1u);
  EXPECT_EQ(info.nodes[0].ns, "/");
  EXPECT_EQ(info.nodes[0].name, "tether_test_graph");
  ASSERT_EQ(info.nodes[0].writers.size(), 1u);
  EXPECT_EQ(info.nodes[0].writers[0], w->gid());
  EXPECT_TRUE(info.nodes[0].readers.empty());

  // The participant's user data is what rmw_cyclonedds sets.
  const dds_entity_t pr = dds_create_reader(peer.pp, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr);
  std::string user_data;
  ASSERT_TRUE(wait_until([&] {
    void* s[16] = {nullptr};
    dds_sample_info_t si[16];
    const int n = dds_read(pr, s, si, 16, 16);
    for (int i = 0; i < n; ++i) {
      const auto* p = static_cast<const dds_builtintopic_participant_t*>(s[i]);
      void* ud = nullptr;
      size_t sz = 0;
      if (si[i].valid_data && std::memcmp(p->key.v, pg.v, 16) == 0 && dds_qget_userdata(p->qos, &ud, &sz)) {
        user_data.assign(static_cast<char*>(ud), sz);
        dds_free(ud);
      }
    }
    if (n > 0) dds_return_loan(pr, s, n);
    return !user_data.empty();
  }));
  EXPECT_EQ(user_data, "enclave=/;");
}

TEST(Ros2Dds, QosAndTypeMismatchReportedNamingBothSides) {
  const int dom = test_domain();
  auto d = Domain::get(dom);
  auto r = d->create_reader("/tether_test/qos", "geometry_msgs/msg/Twist", qos_profile("reliable", 0),
                            Owner{"sub", "tether_test_graph"});
  RawPeer peer(dom);
  const dds_entity_t w = peer.writer(peer.topic("rt/tether_test/qos", "geometry_msgs::msg::dds_::Twist_"), false);
  ASSERT_GT(w, 0);
  auto has = [&](const std::vector<std::string>& parts) {
    for (const auto& rep : d->reports()) {
      bool all = true;
      for (const auto& p : parts) all &= rep.find(p) != std::string::npos;
      if (all) return true;
    }
    return false;
  };
  EXPECT_TRUE(wait_until([&] {
    return has({"QoS mismatch on /tether_test/qos", "reader of tether node 'sub'",
                "asks for reliable", "writer ", "offers best effort",
                "reliability: the reader asks for reliable, the writer offers best effort"});
  })) << ::testing::PrintToString(d->reports());
  // Cyclone's own status says the same, with the policy.
  EXPECT_TRUE(wait_until([&] { return has({"requested-incompatible-QoS", "RELIABILITY", "'sub'"}); }))
      << ::testing::PrintToString(d->reports());

  // Another type on the same topic name.
  RawPeer other(dom);
  const dds_entity_t w2 = other.writer(other.topic("rt/tether_test/qos", "std_msgs::msg::dds_::String_"), true);
  ASSERT_GT(w2, 0);
  EXPECT_TRUE(wait_until([&] {
    return has({"type mismatch on /tether_test/qos", "reads geometry_msgs/msg/Twist",
                "writes std_msgs/msg/String"});
  })) << ::testing::PrintToString(d->reports());
}

// A remote endpoint with KEEP_ALL history is described as keep-all (it read "keep-last 0").
TEST(Ros2Dds, AKeepAllRemoteIsDescribedAsKeepAll) {
  EXPECT_EQ(qos_profile("reliable", 4, false, true).describe(),
            "reliable, volatile, keep-all (at most 4 held)");
  const int dom = test_domain();
  auto d = Domain::get(dom);
  auto r = d->create_reader("/tether_test/qos_all", "geometry_msgs/msg/Twist",
                            qos_profile("reliable", 0), Owner{"sub_all", "tether_test_graph"});
  RawPeer peer(dom);
  dds_qos_t* q = RawPeer::qos(false, false, 1);
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  const dds_entity_t w = dds_create_writer(
      peer.pp, peer.topic("rt/tether_test/qos_all", "geometry_msgs::msg::dds_::Twist_"), q, nullptr);
  dds_delete_qos(q);
  ASSERT_GT(w, 0);
  EXPECT_TRUE(wait_until([&] {
    for (const auto& rep : d->reports())
      if (rep.find("QoS mismatch on /tether_test/qos_all") != std::string::npos &&
          rep.find("offers best effort, volatile, keep-all (reliability:") != std::string::npos)
        return true;
    return false;
  })) << ::testing::PrintToString(d->reports());
  for (const auto& rep : d->reports()) EXPECT_EQ(rep.find("keep-last 0"), std::string::npos) << rep;
}

// A graph: ros2_subscriber -> ros2_test_sink, fed by a raw Cyclone writer.
TEST(Ros2Dds, BadSamplesAreDroppedCountedAndTheGraphGoesOn) {
  load_plugins();
  const int dom = test_domain();
  const std::string out = scratch_path("bad_samples.hex");
  const std::string yaml =
      "nodes:\n"
      "  sub: {plugin: ros2_subscriber, params: {topic: /tether_test/bad, type: geometry_msgs/msg/Twist, domain: " +
      std::to_string(dom) + "}}\n"
      "  sink: {plugin: ros2_test_sink, params: {path: " + out + ", ros_type: geometry_msgs/msg/Twist}}\n"
      "edges:\n  - sub.out -> sink.in\n";
  tether::Diagnostics diags;
  auto desc = tether::load_graph_string(yaml, "bad_samples", diags);
  auto g = tether::build_graph(desc, tether::PluginRegistry::global(), diags);
  ASSERT_TRUE(g) << diags.format();
  tether::Runtime rt(*g);
  tether::RunResult result;
  std::thread run([&] { result = rt.run(tether::RunOptions{}); });

  RawPeer peer(dom);
  const dds_entity_t w = peer.writer(peer.topic("rt/tether_test/bad", "geometry_msgs::msg::dds_::Twist_"), true);
  ASSERT_TRUE(wait_until([&] { return RawPeer::matched(w); }));
  const tether::Ros2Codec* twist = ros2_test::form("VelocityCommand", "geometry_msgs/msg/Twist");
  ASSERT_TRUE(twist);
  tether::VelocityCommand v;
  v.linear = 0.5;
  v.angular = -0.25;
  const std::string good = twist->encode(ros2_test::packet(v), {}, {});
  ASSERT_TRUE(peer.write(w, good.substr(0, 20)));                       // truncated
  ASSERT_TRUE(peer.write(w, std::string("\x00\x07\x00\x00", 4) + good.substr(4)));  // encapsulation
  ASSERT_TRUE(peer.write(w, good));
  const bool arrived = wait_until([&] { return lines_of(out).size() >= 1; });
  rt.request_stop();
  run.join();
  ASSERT_TRUE(arrived);
  EXPECT_TRUE(result.ok) << result.error;
  EXPECT_EQ(lines_of(out), std::vector<std::string>{hex(good)});
  uint64_t dropped = 0;
  for (const auto& n : result.nodes)
    if (n.name == "sub" && n.counters.count("dropped_samples")) dropped = n.counters.at("dropped_samples");
  EXPECT_EQ(dropped, 2u);
  EXPECT_NE(result.stats_table().find("dropped_samples"), std::string::npos) << result.stats_table();
}

// A form without a header (Twist) is stamped with the sample's DDS source timestamp, moved
// onto tether's steady clock, not 0: latency and the Kalman filter need a real stamp.
TEST(Ros2Dds, HeaderlessFormsAreStampedWithTheSourceTimestamp) {
  load_plugins();
  const int dom = test_domain();
  const std::string out = scratch_path("headerless.hex"), stamps = scratch_path("headerless.stamps");
  const std::string yaml =
      "nodes:\n"
      "  sub: {plugin: ros2_subscriber, params: {topic: /tether_test/headerless, type: geometry_msgs/msg/Twist, domain: " +
      std::to_string(dom) + "}}\n"
      "  sink: {plugin: ros2_test_sink, params: {path: " + out + ", stamps_path: " + stamps +
      ", ros_type: geometry_msgs/msg/Twist}}\n"
      "edges:\n  - sub.out -> sink.in\n";
  tether::Diagnostics diags;
  auto desc = tether::load_graph_string(yaml, "headerless", diags);
  auto g = tether::build_graph(desc, tether::PluginRegistry::global(), diags);
  ASSERT_TRUE(g) << diags.format();
  tether::Runtime rt(*g);
  tether::RunResult result;
  std::thread run([&] { result = rt.run(tether::RunOptions{}); });

  RawPeer peer(dom);
  const dds_entity_t w = peer.writer(peer.topic("rt/tether_test/headerless", "geometry_msgs::msg::dds_::Twist_"), true);
  ASSERT_TRUE(wait_until([&] { return RawPeer::matched(w); }));
  const tether::Ros2Codec* twist = ros2_test::form("VelocityCommand", "geometry_msgs/msg/Twist");
  ASSERT_TRUE(twist);
  tether::VelocityCommand v;
  v.linear = 0.5;
  const std::string sample = twist->encode(ros2_test::packet(v), {}, {});
  // First a sample whose source timestamp is 5 s ago (as a writer's clock may say), then one
  // written now.
  ddsi_serdata* old = make_raw_cdr_serdata(peer.types.at(w), sample);
  old->timestamp.v = dds_time() - DDS_SECS(5);
  ASSERT_GE(dds_forwardcdr(w, old), 0);
  ASSERT_TRUE(peer.write(w, sample));
  const bool arrived = wait_until([&] { return lines_of(stamps).size() >= 2; });
  rt.request_stop();
  run.join();
  ASSERT_TRUE(arrived);
  EXPECT_TRUE(result.ok) << result.error;
  const auto lines = lines_of(stamps);
  ASSERT_EQ(lines.size(), 2u);
  std::vector<double> age_s;  // arrival - stamp, both on tether's clock
  for (const auto& l : lines) {
    std::istringstream in(l);
    int64_t stamp = 0, arrival = 0;
    in >> stamp >> arrival;
    EXPECT_NE(stamp, 0) << l;
    age_s.push_back((arrival - stamp) / 1e9);
  }
  // Wide bounds (a loaded machine): what matters is the clock and the 5 s, not the latency.
  EXPECT_GT(age_s[0], 4.0) << lines[0];
  EXPECT_LT(age_s[0], 9.0) << lines[0];
  EXPECT_GE(age_s[1], -0.5) << lines[1];
  EXPECT_LT(age_s[1], 4.0) << lines[1];
}

TEST(Ros2Nodes, CheckTimeErrorsNameTheNodeParameterAndWhatIsAllowed) {
  load_plugins();
  auto check = [](const std::string& yaml) {
    tether::Diagnostics diags;
    auto desc = tether::load_graph_string(yaml, "check", diags);
    auto g = tether::build_graph(desc, tether::PluginRegistry::global(), diags);
    return diags.format();
  };
  std::string e = check(
      "nodes:\n  sub: {plugin: ros2_subscriber, params: {topic: /a b, type: geometry_msgs/msg/Twist}}\n");
  EXPECT_NE(e.find("node 'sub'"), std::string::npos) << e;
  EXPECT_NE(e.find("parameter 'topic'"), std::string::npos) << e;
  EXPECT_NE(e.find("letters, digits, '_' and '/'"), std::string::npos) << e;
  e = check("nodes:\n  sub: {plugin: ros2_subscriber, params: {topic: /a, type: std_msgs/msg/String}}\n");
  EXPECT_NE(e.find("node 'sub'"), std::string::npos) << e;
  EXPECT_NE(e.find("parameter 'type'"), std::string::npos) << e;
  EXPECT_NE(e.find("geometry_msgs/msg/Twist"), std::string::npos) << e;  // the list of what is allowed
  e = check("nodes:\n  sub: {plugin: ros2_subscriber, params: {topic: /a, type: sensor_msgs/msg/Image, as: Target}}\n");
  EXPECT_NE(e.find("parameter 'as'"), std::string::npos) << e;
  EXPECT_NE(e.find("DepthImage"), std::string::npos) << e;
  e = check("nodes:\n  sub: {plugin: ros2_subscriber, params: {topic: /a, type: geometry_msgs/msg/Twist, qos: fast}}\n");
  EXPECT_NE(e.find("parameter 'qos'"), std::string::npos) << e;
  EXPECT_NE(e.find("sensor_data"), std::string::npos) << e;
  e = check(
      "nodes:\n  t: {plugin: ros2_test_tick}\n  pub: {plugin: ros2_publisher, params: {topic: /a}}\n"
      "edges:\n  - t.out -> pub.in\n");
  EXPECT_NE(e.find("node 'pub'"), std::string::npos) << e;
  EXPECT_NE(e.find("Empty, which has no ROS 2 form"), std::string::npos) << e;
  EXPECT_NE(e.find("VelocityCommand"), std::string::npos) << e;
  // The subscriber's output is typed by `type`: an Image output into a Twist consumer fails.
  e = check(
      "nodes:\n  sub: {plugin: ros2_subscriber, params: {topic: /a, type: sensor_msgs/msg/Image, as: DepthImage}}\n"
      "  pub: {plugin: ros2_publisher, params: {topic: /b, type: geometry_msgs/msg/Twist}}\n"
      "edges:\n  - sub.out -> pub.in\n");
  EXPECT_NE(e.find("DepthImage, which is not sent as geometry_msgs/msg/Twist"), std::string::npos) << e;
}

// ros2_publisher hands its codec parameters to the codecs: image_format for a
// CompressedImage, child_frame_id for an Odometry, and absent: skip sends no Detection2D for
// a Target that is not present (counted), where an empty sample would have gone out before.
TEST(Ros2Nodes, PublisherPassesCodecOptionsAndSkipsWhatSendsNothing) {
  load_plugins();
  const int dom = test_domain();
  auto make = [](const std::string& name) {
    for (const auto& c : ros2_test::cases())
      if (c.name == name) return c;
    ADD_FAILURE() << "no case " << name;
    return ros2_test::Case{};
  };
  struct Stream {
    std::string case_name, tether_type, ros_type, topic, params;
    dds_entity_t reader = 0;
    std::vector<std::string> got;
  };
  std::vector<Stream> streams{
      {"image_bgr8", "Image", "sensor_msgs/msg/CompressedImage", "/tether_test/opt_img",
       "image_format: png"},
      {"detection_absent", "Target", "vision_msgs/msg/Detection2D", "/tether_test/opt_det",
       "absent: skip"},
      {"odometry", "OdometryPose", "nav_msgs/msg/Odometry", "/tether_test/opt_odo",
       "child_frame_id: base_footprint"}};
  RawPeer peer(dom);
  std::string yaml = "nodes:\n", edges;
  for (size_t i = 0; i < streams.size(); ++i) {
    Stream& st = streams[i];
    const ros2_test::Case c = make(st.case_name);
    ASSERT_TRUE(c.make);
    // The source's sample: the type's plain form (its decoder gives the source's packet).
    const tether::MessageType* mt = tether::MessageRegistry::global().find(st.tether_type);
    ASSERT_TRUE(mt);
    const tether::Ros2Codec* plain = mt->default_ros2_out();
    const std::string sample = plain->encode(c.make(), {ros2_test::kStamp, c.frame}, {});
    const std::string k = std::to_string(i);
    yaml += "  src" + k + ": {plugin: ros2_test_source, params: {ros_type: " + plain->ros_type +
            ", as: " + st.tether_type + ", cdr_hex: " + hex(sample) + ", count: 3, period_s: 0.01}}\n";
    yaml += "  pub" + k + ": {plugin: ros2_publisher, params: {topic: " + st.topic + ", type: " +
            st.ros_type + ", domain: " + std::to_string(dom) + ", wait_for_subscriber: 10, " +
            st.params + "}}\n";
    edges += "  - src" + k + ".out -> pub" + k + ".in\n";
    st.reader = peer.reader(peer.topic(dds_topic_name(st.topic), dds_type_name(st.ros_type)), true);
    ASSERT_GT(st.reader, 0);
  }
  yaml += "edges:\n" + edges;
  tether::Diagnostics diags;
  auto desc = tether::load_graph_string(yaml, "options", diags);
  auto g = tether::build_graph(desc, tether::PluginRegistry::global(), diags);
  ASSERT_TRUE(g) << diags.format();
  tether::Runtime rt(*g);
  const tether::RunResult result = rt.run(tether::RunOptions{});
  EXPECT_TRUE(result.ok) << result.error;
  auto take_all = [&] {
    for (auto& st : streams) {
      ddsi_serdata* buf[8];
      dds_sample_info_t si[8];
      const int n = dds_takecdr(st.reader, buf, 8, si, DDS_ANY_STATE);
      for (int i = 0; i < n; ++i) {
        if (si[i].valid_data) st.got.emplace_back(raw_cdr_bytes(buf[i]));
        ddsi_serdata_unref(buf[i]);
      }
    }
    return streams[0].got.size() >= 3 && streams[2].got.size() >= 3;
  };
  EXPECT_TRUE(wait_until(take_all));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  take_all();
  // CompressedImage as PNG (compressed_image_transport's format string), each a whole image.
  ASSERT_EQ(streams[0].got.size(), 3u);
  for (const auto& b : streams[0].got) {
    EXPECT_NE(b.find("bgr8; png compressed bgr8"), std::string::npos);
    EXPECT_NE(b.find("\x89PNG"), std::string::npos);
  }
  // No Detection2D at all, and each skipped one counted.
  EXPECT_TRUE(streams[1].got.empty()) << streams[1].got.size() << " sent";
  uint64_t skipped = 0, sent_det = 0;
  for (const auto& n : result.nodes)
    if (n.name == "pub1") {
      if (n.counters.count("skipped_messages")) skipped = n.counters.at("skipped_messages");
      if (n.counters.count("sent")) sent_det = n.counters.at("sent");
    }
  EXPECT_EQ(skipped, 3u);
  EXPECT_EQ(sent_det, 0u);
  ASSERT_EQ(streams[2].got.size(), 3u);
  for (const auto& b : streams[2].got) {
    EXPECT_NE(b.find("base_footprint"), std::string::npos);
    EXPECT_EQ(b.find("base_link"), std::string::npos);
  }
}

// --- two tether processes, every mapping ---

pid_t spawn(const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    FILE* f = std::fopen(log.c_str(), "w");
    if (f) {
      dup2(fileno(f), STDOUT_FILENO);
      dup2(fileno(f), STDERR_FILENO);
    }
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid, double seconds) {
  int status = 0;
  if (!wait_until([&] { return waitpid(pid, &status, WNOHANG) == pid; }, seconds)) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

TEST(Ros2Processes, TwoTetherProcessesExchangeEveryMappedType) {
  load_plugins();
  const int dom = test_domain();
  struct Pair {
    std::string tether_type, ros_type, frame, sent_hex, expect_hex, file;
  };
  std::vector<Pair> pairs;
  std::vector<std::string> uncovered;
  auto& reg = tether::MessageRegistry::global();
  const auto cases = ros2_test::cases();
  for (const auto& name : reg.ros2_types()) {
    const tether::MessageType* mt = reg.find(name);
    for (const auto& f : mt->ros2) {
      if (!f.encode || !f.decode) continue;
      bool covered = false;
      for (const auto& c : cases) {
        if (c.tether_type != name) continue;
        try {
          const std::string b0 = f.encode(c.make(), {ros2_test::kStamp, c.frame}, c.options);
          tether::Ros2Header h;
          const tether::Packet p1 = f.decode(b0, &h);
          const std::string b1 = f.encode(p1, {p1.stamp_ns, c.frame}, {});  // the publisher
          const tether::Packet p2 = f.decode(b1, &h);                        // the subscriber
          const std::string b2 = f.encode(p2, {p2.stamp_ns, c.frame}, {});   // the sink
          pairs.push_back({name, f.ros_type, c.frame, hex(b0), hex(b2),
                           scratch_path("x" + std::to_string(pairs.size()) + ".hex")});
          covered = true;
          break;
        } catch (const std::exception&) {
          // this case is not of this form (a CompressedImage case for the raw Image form)
        }
      }
      if (!covered) uncovered.push_back(name + " as " + f.ros_type);
    }
  }
  EXPECT_TRUE(uncovered.empty()) << "no test message for: " << ::testing::PrintToString(uncovered);
  ASSERT_FALSE(pairs.empty());
  std::string list;
  for (const auto& p : pairs) list += " " + p.tether_type + "=" + p.ros_type;
  std::cout << "[ ros2 ] " << pairs.size() << " mappings:" << list << "\n";

  std::ostringstream send, recv;
  send << "nodes:\n";
  recv << "nodes:\n";
  std::string send_edges, recv_edges;
  for (size_t i = 0; i < pairs.size(); ++i) {
    const Pair& p = pairs[i];
    const std::string topic = "/tether_test/x" + std::to_string(i), k = std::to_string(i);
    send << "  src" << k << ": {plugin: ros2_test_source, params: {ros_type: " << p.ros_type
         << ", as: " << p.tether_type << ", cdr_hex: " << p.sent_hex << ", count: 3}}\n";
    send << "  pub" << k << ": {plugin: ros2_publisher, params: {topic: " << topic << ", type: "
         << p.ros_type << ", frame_id: '" << p.frame << "', domain: " << dom
         << ", wait_for_subscriber: 20}}\n";
    send_edges += "  - src" + k + ".out -> pub" + k + ".in\n";
    recv << "  sub" << k << ": {plugin: ros2_subscriber, params: {topic: " << topic << ", type: "
         << p.ros_type << ", as: " << p.tether_type << ", domain: " << dom << "}}\n";
    recv << "  sink" << k << ": {plugin: ros2_test_sink, params: {path: " << p.file
         << ", ros_type: " << p.ros_type << ", frame_id: '" << p.frame << "'}}\n";
    recv_edges += "  - sub" + k + ".out -> sink" + k + ".in\n";
  }
  send << "edges:\n" << send_edges;
  recv << "edges:\n" << recv_edges;
  const std::string send_file = scratch_path("ros2_send.yaml"), recv_file = scratch_path("ros2_recv.yaml");
  tether_test::spit(send_file, send.str());
  tether_test::spit(recv_file, recv.str());

  const std::string tether = std::string(TETHER_BINARY_DIR) + "/bin/tether";
  const std::string recv_log = scratch_path("recv.log"), send_log = scratch_path("send.log");
  const pid_t receiver = spawn({tether, "run", recv_file, "--stats"}, recv_log);
  const pid_t sender = spawn({tether, "run", send_file, "--stats"}, send_log);
  EXPECT_EQ(wait_exit(sender, 120), 0) << slurp(send_log);
  const bool all = wait_until([&] {
    for (const auto& p : pairs)
      if (lines_of(p.file).size() < 3) return false;
    return true;
  }, 20);
  kill(receiver, SIGINT);
  const int rc = wait_exit(receiver, 30);
  EXPECT_TRUE(all) << slurp(recv_log);
  EXPECT_EQ(rc, 130) << slurp(recv_log);  // stopped by the signal, not failed
  for (const auto& p : pairs) {
    const auto got = lines_of(p.file);
    EXPECT_EQ(got.size(), 3u) << p.tether_type << " as " << p.ros_type;
    for (const auto& l : got) EXPECT_EQ(l, p.expect_hex) << p.tether_type << " as " << p.ros_type;
  }
  // The topics are there as ROS 2 tools would list them, while a graph publishes.
  EXPECT_EQ(slurp(recv_log).find("dropped_samples"), std::string::npos) << slurp(recv_log);
}

// A block edge between machines loses nothing: a fast source on one process, a slow sink on
// the other. Over reliable keep-last the reader's history overwrote what the slow side had not
// taken yet; over reliable KEEP_ALL holding at most `depth` the publisher's write waits.
TEST(Ros2Processes, BlockEdgeAcrossMachinesLosesNothing) {
  load_plugins();
  const int dom = test_domain();
  const tether::Ros2Codec* stamped = ros2_test::form("VelocityCommand", "geometry_msgs/msg/TwistStamped");
  ASSERT_TRUE(stamped);
  tether::VelocityCommand v;
  v.linear = 0.25;
  const std::string sample = stamped->encode(ros2_test::packet(v), {ros2_test::kStamp, "base"}, {});
  const int kCount = 300;
  const std::string out = scratch_path("block.hex"), graph = scratch_path("block.yaml");
  std::remove(out.c_str());
  tether_test::spit(graph,
                    "machines: [robot, laptop]\n"
                    "nodes:\n"
                    "  src: {plugin: ros2_test_source, machine: robot, params: {ros_type: "
                    "geometry_msgs/msg/TwistStamped, as: VelocityCommand, cdr_hex: " + hex(sample) +
                        ", count: " + std::to_string(kCount) + ", period_s: 0}}\n"
                    "  sink: {plugin: ros2_test_sink, machine: laptop, params: {path: " + out +
                        ", ros_type: geometry_msgs/msg/Twist, delay_s: 0.005}}\n"
                    "edges:\n"
                    "  - {from: src.out, to: sink.in, policy: block, depth: 2}\n");
  // The bridge nodes take the domain from ROS_DOMAIN_ID, which the processes inherit.
  setenv("ROS_DOMAIN_ID", std::to_string(dom).c_str(), 1);
  const std::string tether = std::string(TETHER_BINARY_DIR) + "/bin/tether";
  const std::string laptop_log = scratch_path("block_laptop.log"), robot_log = scratch_path("block_robot.log");
  const pid_t laptop = spawn({tether, "run", graph, "--machine", "laptop", "--stats"}, laptop_log);
  const pid_t robot = spawn({tether, "run", graph, "--machine", "robot", "--stats"}, robot_log);
  EXPECT_EQ(wait_exit(robot, 120), 0) << slurp(robot_log);
  EXPECT_EQ(wait_exit(laptop, 60), 0) << slurp(laptop_log);  // ends with the robot's writer
  unsetenv("ROS_DOMAIN_ID");
  EXPECT_EQ(lines_of(out).size(), static_cast<size_t>(kCount)) << slurp(laptop_log);
  EXPECT_EQ(slurp(laptop_log).find("lost_samples"), std::string::npos) << slurp(laptop_log);
}

TEST(Ros2Cli, ListShowsTopicsAndTypesLikeRos2TopicList) {
  tether::register_framework_messages();
  const int dom = test_domain();
  auto d = Domain::get(dom);
  auto w = d->create_writer("/tether_test/listed", "geometry_msgs/msg/Twist", qos_profile("default", 0),
                            Owner{"pub", "tether_test_graph"});
  const std::string out = scratch_path("list.out");
  const std::string cmd = std::string(TETHER_BINARY_DIR) + "/bin/tether ros2 list --wait 2 --domain " +
                          std::to_string(dom) + " >" + out + " 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string text = slurp(out);
  EXPECT_NE(text.find("/tether_test/listed [geometry_msgs/msg/Twist]\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("ros_discovery_info"), std::string::npos) << text;  // not a ROS topic

  // --nodes: the graph's ROS node, from its ros_discovery_info (as `ros2 node list`).
  const std::string nodes_out = scratch_path("nodes.out");
  const std::string nodes_cmd = std::string(TETHER_BINARY_DIR) + "/bin/tether ros2 list --nodes --wait 2 --domain " +
                                std::to_string(dom) + " >" + nodes_out + " 2>/dev/null";
  ASSERT_EQ(std::system(nodes_cmd.c_str()), 0);
  EXPECT_NE(slurp(nodes_out).find("/tether_test_graph\n"), std::string::npos) << slurp(nodes_out);

  // tether ros2 echo: the topic's messages as JSON lines, the type found by discovery.
  const tether::Ros2Codec* twist = ros2_test::form("VelocityCommand", "geometry_msgs/msg/Twist");
  ASSERT_TRUE(twist);
  tether::VelocityCommand v;
  v.linear = 0.75;
  v.angular = -0.5;
  const std::string sample = twist->encode(ros2_test::packet(v), {}, {});
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    while (!stop) {
      w->write(std::string_view(sample));
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  });
  const std::string echo_out = scratch_path("echo.out");
  const std::string echo = std::string(TETHER_BINARY_DIR) + "/bin/tether ros2 echo /tether_test/listed --count 2 --domain " +
                           std::to_string(dom) + " >" + echo_out + " 2>/dev/null";
  const int rc = std::system(echo.c_str());
  stop = true;
  writer.join();
  EXPECT_EQ(rc, 0);
  const auto lines = lines_of(echo_out);
  ASSERT_EQ(lines.size(), 2u) << slurp(echo_out);
  EXPECT_NE(lines[0].find("0.75"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("-0.5"), std::string::npos) << lines[0];
  // Twist has no header: echo stamps it as ros2_subscriber does (source timestamp), not 0.
  const auto j = nlohmann::json::parse(lines[0]);
  EXPECT_GT(j.at("timestamp").at("sec").get<int64_t>() * 1000000000 +
                j.at("timestamp").at("nsec").get<int64_t>(),
            0)
      << lines[0];
}

// More endpoints than one read of the built-in topics returns (64): the list still ends and
// counts every one (read instead of take handed the same 64 back for ever).
TEST(Ros2Cli, ListEndsOnADomainWithManyEndpoints) {
  const int dom = test_domain();
  RawPeer peer(dom);
  ASSERT_GT(peer.pp, 0);
  const dds_entity_t t = peer.topic("rt/tether_test/many", "geometry_msgs::msg::dds_::Twist_");
  for (int i = 0; i < 70; ++i) ASSERT_GT(peer.writer(t, true), 0) << i;
  const std::string out = scratch_path("list_many.out");
  const std::string cmd = "timeout 60 " + std::string(TETHER_BINARY_DIR) +
                          "/bin/tether ros2 list --count --wait 3 --domain " + std::to_string(dom) +
                          " >" + out + " 2>/dev/null";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc)) << rc;
  EXPECT_EQ(WEXITSTATUS(rc), 0) << "124: did not end\n" << slurp(out);
  EXPECT_NE(slurp(out).find("/tether_test/many [geometry_msgs/msg/Twist] 70 writer(s), 0 reader(s)\n"),
            std::string::npos)
      << slurp(out);
}

}  // namespace

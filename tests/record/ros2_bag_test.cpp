// rosbag2 bags: mcap_recorder's profile ros2 writes a bag folder that libraries no one here
// wrote decode message by message (@foxglove/rosmsg2-serialization with the official Jazzy
// definitions of @foxglove/rosmsg-msgs-common), and that replays through mcap_player; a bag
// written by those libraries (@mcap/core, zstd chunks, metadata.yaml) plays through a graph;
// a type with no ROS 2 form is a graph error before the run. npm installs the packages into
// <build>/record-npm-ros2 on first use; the tests skip when node or the registry is missing.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include <tether/message_registry.hpp>
#include <tether/plugin.hpp>

#include "mcap_reader.hpp"
#include "record_test_nodes.hpp"
#include "rosbag2.hpp"
#include "shell.hpp"
#include "test_files.hpp"

using nlohmann::json;
namespace fs = std::filesystem;
using tether_test::Shell;
using tether_test::sh;

// A message type with a JSON form and no ROS 2 one, as an out-of-tree plugin might bring.
namespace bagtest {
struct Blob {
  int value = 0;
};
}  // namespace bagtest
TETHER_MESSAGE_TYPE(bagtest::Blob, "BagTestBlob")
TETHER_MESSAGE_CODECS(register_bagtest_blob) {
  tether::JsonCodec c;
  c.schema = [](const tether::CodecOptions&) {
    return tether::JsonSchema{"bagtest.Blob", "jsonschema", "{}"};
  };
  c.encode = [](const tether::Packet& p, const tether::CodecOptions&) {
    return "{\"value\":" + std::to_string(p.as<bagtest::Blob>()->value) + "}";
  };
  c.decode = [](std::string_view, int64_t stamp) {
    return tether::Packet::of(std::make_shared<const bagtest::Blob>(), stamp);
  };
  registry.add_json<bagtest::Blob>(std::move(c));
}

// A type whose ROS 2 form sends nothing for some messages (its encode gives no bytes, as
// Detection2D does for an absent Target under absent: skip): odd values are not sent.
namespace bagtest {
struct Sparse {
  int value = 0;
};
}  // namespace bagtest
TETHER_MESSAGE_TYPE(bagtest::Sparse, "BagTestSparse")
TETHER_MESSAGE_CODECS(register_bagtest_sparse) {
  tether::Ros2Codec c;
  c.ros_type = "std_msgs/msg/Int32";
  c.definition = "int32 data\n";
  c.encode = [](const tether::Packet& p, const tether::Ros2Header&, const tether::CodecOptions&) {
    const int v = p.as<bagtest::Sparse>()->value;
    if (v % 2) return std::string();
    std::string b("\0\1\0\0", 4);
    b.append(reinterpret_cast<const char*>(&v), 4);
    return b;
  };
  registry.add_ros2<bagtest::Sparse>(std::move(c));
}

namespace {

class SparseSource : public tether::Node {
 public:
  void declare(tether::Spec& s) override {
    s.doc("test: BagTestSparse 0..5");
    out_ = s.output<bagtest::Sparse>("out", "");
  }
  void process(tether::Context& ctx) override {
    ctx.set_stamp(1000 + sent_);
    ctx.send(out_, bagtest::Sparse{sent_});
    if (++sent_ == 6) ctx.finish();
  }

 private:
  int sent_ = 0;
  tether::Output<bagtest::Sparse> out_;
};

class BlobSource : public tether::Node {
 public:
  void declare(tether::Spec& s) override {
    s.doc("test: one BagTestBlob");
    out_ = s.output<bagtest::Blob>("out", "");
  }
  void process(tether::Context& ctx) override {
    ctx.set_stamp(1);
    ctx.send(out_, bagtest::Blob{});
    ctx.finish();
  }

 private:
  tether::Output<bagtest::Blob> out_;
};

const std::string kNpmDir = std::string(TETHER_BINARY_DIR) + "/record-npm-ros2";
const std::string kScripts = std::string(TETHER_SOURCE_DIR) + "/tests/record/";

std::string ensure_packages() {
  const std::vector<std::string> ready = {
      "node_modules/@mcap/core/package.json", "node_modules/lz4js/package.json",
      "node_modules/@foxglove/wasm-zstd/package.json", "node_modules/@foxglove/rosmsg/package.json",
      "node_modules/@foxglove/rosmsg-msgs-common/package.json",
      "node_modules/@foxglove/rosmsg2-serialization/package.json"};
  auto all_there = [&] {
    for (const std::string& r : ready)
      if (!fs::exists(kNpmDir + "/" + r)) return false;
    return true;
  };
  if (all_there()) return "";
  if (sh("node --version").status != 0) return "node is not installed";
  fs::create_directories(kNpmDir);
  std::string test;
  for (const std::string& r : ready) test += (test.empty() ? "" : " && ") + std::string("[ -e ") + r + " ]";
  const Shell s = sh("cd '" + kNpmDir + "' && flock install.lock sh -c '" + test +
                     " || timeout 300 npm install --no-audit --no-fund --no-save --loglevel=error "
                     "@mcap/core@2 lz4js@0.2.0 @foxglove/wasm-zstd@1.0.1 @foxglove/rosmsg@5.0.5 "
                     "@foxglove/rosmsg-msgs-common@3.2.3 @foxglove/rosmsg2-serialization@3.1.0'");
  if (s.status != 0 || !all_there())
    return "npm could not install the ROS 2 test packages (registry unreachable?): " + s.out;
  return "";
}

json node_json(const std::string& script, const std::string& arg) {
  const Shell s = sh("NODE_PATH='" + kNpmDir + "/node_modules' node '" + kScripts + script + "' '" +
                     arg + "'");
  std::string text = s.out;
  while (!text.empty() && text.back() == '\n') text.pop_back();
  const std::string last = text.substr(text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1);
  try {
    return json::parse(last);
  } catch (const json::exception&) {
    ADD_FAILURE() << script << " printed no JSON:\n" << s.out;
    return json{{"errors", {"no report"}}};
  }
}

const char* kTopics =
    "[/camera/image_raw, /camera/depth, /person, /window, /estimate, /cmd_vel, /pantilt, /odom, "
    "/truth]";

std::string record_yaml(const std::string& path, const std::string& more = "") {
  std::string y = "nodes:\n  src: {plugin: rt_script_source}\n  rec: {plugin: mcap_recorder, "
                  "params: {profile: ros2, path: '" + path + "', topics: " + kTopics + more +
                  "}}\nedges:\n";
  for (int p = 0; p < rtest::kPorts; ++p)
    y += std::string("  - src.") + rtest::port_name(p) + " -> rec.in" + std::to_string(p) + "\n";
  return y;
}

}  // namespace

TETHER_PLUGIN(BlobSource, "bagtest_blob_source")
TETHER_PLUGIN(SparseSource, "bagtest_sparse_source")

// A message whose ROS 2 form gives no bytes is not written (no empty record in the bag).
TEST(Ros2Bag, AMessageWhoseFormSendsNothingIsNotWritten) {
  const std::string file = rtest::temp_path("sparse.mcap");
  std::string err;
  ASSERT_TRUE(rtest::run_graph_yaml(
      "nodes:\n  src: {plugin: bagtest_sparse_source}\n"
      "  rec: {plugin: mcap_recorder, params: {profile: ros2, path: '" + file +
          "', topics: [/sparse]}}\nedges:\n  - src.out -> rec.in0\n",
      true, &err))
      << err;
  tether::record::McapReader r(file);
  const auto& msgs = r.messages();
  ASSERT_EQ(msgs.size(), 3u);  // 0, 2, 4
  for (const auto& m : msgs) EXPECT_EQ(r.read_data(m).size(), 8u);
}

TEST(Ros2Bag, ProfileRos2WritesABagFolderThatNpmDecodesAndThePlayerReplays) {
  const std::string why = ensure_packages();
  if (!why.empty()) GTEST_SKIP() << why;
  const std::string dir = (fs::path(rtest::temp_path("ros2bags")) / "follow").string();
  rtest::script() = rtest::make_script(6);
  rtest::fail_after() = -1;
  std::string err;
  ASSERT_TRUE(rtest::run_graph_yaml(record_yaml(dir, ", frame_id: camera_optical"), true, &err))
      << err;
  const std::vector<rtest::Scripted> script = rtest::script();

  // The folder as ros2 bag info reads it.
  ASSERT_TRUE(fs::exists(fs::path(dir) / "metadata.yaml"));
  const std::string file = (fs::path(dir) / "follow_0.mcap").string();
  ASSERT_TRUE(fs::exists(file));
  const YAML::Node m = YAML::LoadFile((fs::path(dir) / "metadata.yaml").string())["rosbag2_bagfile_information"];
  EXPECT_EQ(m["storage_identifier"].as<std::string>(), "mcap");
  EXPECT_EQ(m["message_count"].as<size_t>(), script.size());
  std::map<std::string, std::string> types;
  for (const YAML::Node& t : m["topics_with_message_count"])
    types[t["topic_metadata"]["name"].as<std::string>()] = t["topic_metadata"]["type"].as<std::string>();
  EXPECT_EQ(types["/camera/image_raw"], "sensor_msgs/msg/Image");
  EXPECT_EQ(types["/camera/depth"], "sensor_msgs/msg/Image");
  EXPECT_EQ(types["/person"], "vision_msgs/msg/Detection2D");
  EXPECT_EQ(types["/cmd_vel"], "geometry_msgs/msg/Twist");
  EXPECT_EQ(types["/odom"], "nav_msgs/msg/Odometry");
  EXPECT_EQ(types["/pantilt"], "sensor_msgs/msg/JointState");

  // Every message decodes with the official definitions (or the file's, for types the
  // official set lacks), and the file's ros2msg text has the official fields.
  const json out = node_json("ros2_bag_check.js", file);
  EXPECT_TRUE(out["errors"].empty()) << out["errors"].dump(2);
  EXPECT_EQ(out["profile"], "ros2");
  EXPECT_EQ(out["total"], script.size());
  EXPECT_EQ(out["metadata"]["rosbag2"]["ROS_DISTRO"], "jazzy");
  EXPECT_TRUE(out["metadata"]["rosbag2"].contains("serialized_metadata"));
  for (const auto& [topic, t] : out["topics"].items()) {
    EXPECT_EQ(t["decoded"], t["count"]) << topic;
    EXPECT_EQ(t["message_encoding"], "cdr") << topic;
    EXPECT_EQ(t["schema_encoding"], "ros2msg") << topic;
  }
  for (const char* official : {"/camera/image_raw", "/cmd_vel", "/odom", "/pantilt"})
    EXPECT_EQ(out["topics"][official]["source"], "official") << official;
  const json& img = out["topics"]["/camera/image_raw"]["first"];
  const tether::Image& first = *script[0].packet.as<tether::Image>();
  EXPECT_EQ(img["width"], first.pixels.cols);
  EXPECT_EQ(img["height"], first.pixels.rows);
  EXPECT_EQ(img["step"], first.pixels.cols * first.pixels.channels());
  EXPECT_EQ(img["header"]["frame_id"], "camera_optical");
  const uint64_t t0 = std::stoull(out["topics"]["/camera/image_raw"]["first_log_time"].get<std::string>());
  EXPECT_EQ(t0, static_cast<uint64_t>(script[0].stamp_ns));
  EXPECT_EQ(img["header"]["stamp"]["sec"].get<int64_t>() * 1'000'000'000 +
                img["header"]["stamp"]["nanosec"].get<int64_t>(),
            script[0].stamp_ns);

  // The bag replays: images bit-exact (bgr8 and mono8 are written as they are), commands
  // as sent, every topic's count.
  rtest::received().clear();
  std::string yaml = "nodes:\n  play: {plugin: mcap_player, params: {path: '" + dir +
                     "', rate: 0, image_topic: /camera/image_raw, depth_topic: /camera/depth, "
                     "target_topic: /person, velocity_topic: /cmd_vel, odometry_topic: /odom}}\n"
                     "  col: {plugin: rt_collect}\nedges:\n";
  for (int p : {rtest::kImage, rtest::kDepth, rtest::kTarget, rtest::kVelocity, rtest::kOdometry})
    yaml += std::string("  - play.") + rtest::port_name(p) + " -> col." + rtest::port_name(p) + "\n";
  ASSERT_TRUE(rtest::run_graph_yaml(yaml, true, &err)) << err;
  std::map<int, std::vector<const rtest::Received*>> got;
  for (const rtest::Received& r : rtest::received()["col"]) got[r.port].push_back(&r);
  std::map<int, std::vector<const rtest::Scripted*>> sent;
  for (const rtest::Scripted& s : script) sent[s.port].push_back(&s);
  for (int p : {rtest::kImage, rtest::kDepth, rtest::kTarget, rtest::kVelocity, rtest::kOdometry}) {
    ASSERT_EQ(got[p].size(), sent[p].size()) << rtest::port_name(p);
    for (size_t i = 0; i < got[p].size(); ++i) EXPECT_EQ(got[p][i]->stamp_ns, sent[p][i]->stamp_ns);
  }
  for (size_t i = 0; i < got[rtest::kImage].size(); ++i) {
    const tether::Image& a = *sent[rtest::kImage][i]->packet.as<tether::Image>();
    const tether::Image& b = *got[rtest::kImage][i]->packet.as<tether::Image>();
    if (a.encoding == "bgr8" || a.encoding == "mono8")
      EXPECT_TRUE(rtest::same(a.pixels, b.pixels)) << "image " << i << " " << a.encoding;
  }
  for (size_t i = 0; i < got[rtest::kVelocity].size(); ++i)
    EXPECT_TRUE(rtest::same(*sent[rtest::kVelocity][i]->packet.as<tether::VelocityCommand>(),
                            *got[rtest::kVelocity][i]->packet.as<tether::VelocityCommand>()));
}

TEST(Ros2Bag, ABagWrittenByTheNpmLibrariesPlaysThroughAGraph) {
  const std::string why = ensure_packages();
  if (!why.empty()) GTEST_SKIP() << why;
  const std::string dir = (fs::path(rtest::temp_path("npmbags")) / "robot").string();
  const json written = node_json("ros2_bag_write.js", dir);
  ASSERT_TRUE(written.contains("images")) << written.dump();
  ASSERT_TRUE(fs::exists(fs::path(dir) / "metadata.yaml"));

  for (const std::string& path : {dir, (fs::path(dir) / "robot_0.mcap").string()}) {
    rtest::received().clear();
    std::string err;
    ASSERT_TRUE(rtest::run_graph_yaml(
        "nodes:\n  play: {plugin: mcap_player, params: {path: '" + path +
            "', rate: 0, image_topic: /camera/image_raw, velocity_topic: /cmd_vel, "
            "odometry_topic: /odom}}\n  col: {plugin: rt_collect}\nedges:\n"
            "  - play.image -> col.image\n  - play.velocity -> col.velocity\n"
            "  - play.odometry -> col.odometry\n",
        true, &err))
        << path << ": " << err;
    std::map<int, std::vector<const rtest::Received*>> got;
    for (const rtest::Received& r : rtest::received()["col"]) got[r.port].push_back(&r);
    ASSERT_EQ(got[rtest::kImage].size(), 10u) << path;
    ASSERT_EQ(got[rtest::kVelocity].size(), 10u);
    ASSERT_EQ(got[rtest::kOdometry].size(), 10u);
    for (size_t i = 0; i < 10; ++i) {
      const json& wi = written["images"][i];
      // A message with a header carries header.stamp (sensor time), not the receive time the
      // bag logged; a Twist, which has none, its log time.
      EXPECT_EQ(got[rtest::kImage][i]->stamp_ns, std::stoll(wi["header_t"].get<std::string>()));
      const tether::Image& im = *got[rtest::kImage][i]->packet.as<tether::Image>();
      ASSERT_EQ(im.pixels.cols, 8);
      ASSERT_EQ(im.pixels.rows, 6);
      ASSERT_EQ(im.pixels.channels(), 3);
      EXPECT_EQ(im.encoding, "bgr8");
      for (int k = 0; k < 6; ++k) EXPECT_EQ(im.pixels.data[k], wi["first_bytes"][k].get<int>());
      const json& wt = written["twists"][i];
      const auto v = got[rtest::kVelocity][i]->packet.as<tether::VelocityCommand>();
      EXPECT_EQ(got[rtest::kVelocity][i]->stamp_ns, std::stoll(wt["t"].get<std::string>()));
      EXPECT_DOUBLE_EQ(v->linear, wt["linear"].get<double>());
      EXPECT_DOUBLE_EQ(v->angular, wt["angular"].get<double>());
      const json& wo = written["odoms"][i];
      const auto o = got[rtest::kOdometry][i]->packet.as<tether::OdometryPose>();
      EXPECT_DOUBLE_EQ(o->x, wo["x"].get<double>());
      EXPECT_DOUBLE_EQ(o->y, wo["y"].get<double>());
      EXPECT_NEAR(o->theta, wo["yaw"].get<double>(), 1e-12);
      EXPECT_EQ(got[rtest::kOdometry][i]->stamp_ns, std::stoll(wo["header_t"].get<std::string>()));
    }
  }
}

TEST(Ros2Bag, ADefinitionWithOtherFieldsIsRefusedNamingTheTopic) {
  // A bag whose sensor_msgs/msg/Image text is not the one tether reads (an older package).
  const std::string path = rtest::temp_path("other_def.mcap");
  {
    tether::record::rosbag2::BagWriter bag(path, {});
    const uint16_t c = bag.add_topic("/camera/image_raw", "sensor_msgs/msg/Image",
                                     "uint32 height\nuint32 width\nstring encoding\nuint8[] data\n");
    bag.write(c, 0, 1, std::string("\x00\x01\x00\x00", 4) + std::string(16, '\0'));
  }
  std::string err;
  EXPECT_FALSE(rtest::run_graph_yaml("nodes:\n  play: {plugin: mcap_player, params: {path: '" +
                                         path + "', rate: 0, image_topic: /camera/image_raw}}\n"
                                         "  col: {plugin: rt_collect}\nedges:\n"
                                         "  - play.image -> col.image\n",
                                     true, &err));
  EXPECT_NE(err.find("/camera/image_raw"), std::string::npos) << err;
  EXPECT_NE(err.find("sensor_msgs/msg/Image"), std::string::npos) << err;
  EXPECT_NE(err.find("check_definitions"), std::string::npos) << err;
}

TEST(Ros2Bag, ATypeWithoutARos2FormIsAGraphErrorBeforeTheRun) {
  const std::string dir = rtest::temp_path("never_written_bag");
  std::string err;
  EXPECT_FALSE(rtest::run_graph_yaml(
      "nodes:\n  src: {plugin: rt_script_source}\n  blob: {plugin: bagtest_blob_source}\n"
      "  rec: {plugin: mcap_recorder, params: {profile: ros2, path: '" + dir +
          "', topics: [/cmd_vel, /blob]}}\nedges:\n  - src.velocity -> rec.in0\n"
          "  - blob.out -> rec.in1\n",
      true, &err));
  EXPECT_NE(err.find("node 'rec'"), std::string::npos) << err;
  EXPECT_NE(err.find("input in1 (topic '/blob')"), std::string::npos) << err;
  EXPECT_NE(err.find("BagTestBlob has no ROS 2 mapping"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir)) << "the recorder started";

  // The same graph under profile tether records it (JSON).
  const std::string file = rtest::temp_path("blob.mcap");
  ASSERT_TRUE(rtest::run_graph_yaml(
      "nodes:\n  blob: {plugin: bagtest_blob_source}\n"
      "  rec: {plugin: mcap_recorder, params: {path: '" + file + "', topics: [/blob]}}\n"
      "edges:\n  - blob.out -> rec.in0\n",
      true, &err))
      << err;
  EXPECT_EQ(tether::record::McapReader(file).messages().size(), 1u);
}

namespace {
tether_test::Shell tether_log_info(const std::string& args) {
  return sh(std::string(TETHER_BINARY_DIR) + "/bin/tether log info " + args);
}
}  // namespace

TEST(Ros2Bag, LogInfoDescribesABagFolderAndItsFiles) {
  const std::string dir = (fs::path(rtest::temp_path("infobags")) / "walk").string();
  rtest::script() = rtest::make_script(4);
  rtest::fail_after() = -1;
  std::string err;
  ASSERT_TRUE(rtest::run_graph_yaml(record_yaml(dir), true, &err)) << err;
  const size_t n = rtest::script().size();

  const Shell j = tether_log_info("--check --json '" + dir + "'");
  ASSERT_EQ(j.status, 0) << j.out;
  const json out = json::parse(j.out.substr(j.out.rfind('{', j.out.find("\"bag\"")) ));
  EXPECT_EQ(out["bag"], dir);
  EXPECT_TRUE(out["metadata_yaml"].get<bool>());
  EXPECT_EQ(out["messages"], n);
  EXPECT_EQ(out["ros_distro"], "jazzy");
  std::map<std::string, std::string> types;
  for (const json& t : out["topics"]) types[t["topic"]] = t["type"];
  EXPECT_EQ(types["/camera/image_raw"], "sensor_msgs/msg/Image");
  EXPECT_EQ(types["/cmd_vel"], "geometry_msgs/msg/Twist");
  ASSERT_EQ(out["files"].size(), 1u);
  const json& f = out["files"][0];
  EXPECT_EQ(f["profile"], "ros2");
  EXPECT_TRUE(f["complete"].get<bool>());
  EXPECT_GT(f["chunks"]["zstd"].get<int>(), 0);
  EXPECT_EQ(f["ros_distro"], "jazzy");
  size_t decoded = 0;
  for (const json& c : f["channels"]) {
    EXPECT_EQ(c["decode_errors"], 0) << c.dump();
    EXPECT_EQ(c["decoded"], c["messages"]) << c.dump();
    decoded += c["decoded"].get<size_t>();
  }
  EXPECT_EQ(decoded, n);

  const Shell table = tether_log_info("'" + dir + "'");
  EXPECT_EQ(table.status, 0) << table.out;
  EXPECT_NE(table.out.find("vision_msgs/msg/Detection2D"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("ros_distro jazzy"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("Image|DepthImage"), std::string::npos) << table.out;

  // metadata.yaml that disagrees with the files is an error naming both counts.
  const std::string meta = (fs::path(dir) / "metadata.yaml").string();
  std::string text = rtest::slurp(meta);
  const std::string key = "message_count: " + std::to_string(n) + "\n";
  ASSERT_NE(text.find(key), std::string::npos);
  text.replace(text.find(key), key.size(), "message_count: 999\n");
  rtest::spit(meta, text);
  const Shell bad = tether_log_info("'" + dir + "'");
  EXPECT_EQ(bad.status >> 8, 2) << bad.out;
  EXPECT_NE(bad.out.find("metadata.yaml says 999 messages, its files hold " + std::to_string(n)),
            std::string::npos)
      << bad.out;
  // Not a bag at all.
  const std::string empty = rtest::temp_path("not_a_bag");
  fs::create_directories(empty);
  const Shell none = tether_log_info("'" + empty + "'");
  EXPECT_EQ(none.status >> 8, 2);
  EXPECT_NE(none.out.find("not a rosbag2 bag"), std::string::npos) << none.out;
}

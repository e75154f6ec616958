// mcap_recorder and mcap_player in graphs: every message back bit-exact, deterministic
// replays, pacing, and clear errors for bad parameters, types and logs.
#include <gtest/gtest.h>

#include <chrono>

#include "mcap_reader.hpp"
#include "record_test_nodes.hpp"
#include "test_files.hpp"

using namespace tether::record;

namespace {

const char* kTopics =
    "/camera,/depth,/target,/window,/estimate,/velocity,/pantilt,/odometry,/truth";

std::string recorder_graph(const std::string& path, const std::string& format) {
  std::string y = "nodes:\n  src: {plugin: rt_script_source}\n  rec: {plugin: mcap_recorder, params: {path: '" +
                  path + "', image_format: " + format + ", topics: '" + kTopics + "'}}\nedges:\n";
  for (int p = 0; p < rtest::kPorts; ++p)
    y += std::string("  - src.") + rtest::port_name(p) + " -> rec.in" + std::to_string(p) + "\n";
  return y;
}

std::string player_graph(const std::string& path, const std::string& extra_params = "rate: 0") {
  std::string y = "nodes:\n  play: {plugin: mcap_player, params: {path: '" + path + "', " +
                  extra_params + "}}\n  col: {plugin: rt_collect}\nedges:\n";
  for (int p = 0; p < rtest::kPorts; ++p)
    y += std::string("  - play.") + rtest::port_name(p) + " -> col." + rtest::port_name(p) + "\n";
  return y;
}

// Records the script to `path` in a deterministic run.
void record(const std::vector<rtest::Scripted>& script, const std::string& path,
            const std::string& format = "png") {
  rtest::script() = script;
  rtest::fail_after() = -1;
  std::string err;
  ASSERT_TRUE(rtest::run_graph_yaml(recorder_graph(path, format), true, &err)) << err;
}

std::vector<rtest::Received> replay(const std::string& path, const std::string& params = "rate: 0",
                                    bool deterministic = true) {
  rtest::received().clear();
  std::string err;
  EXPECT_TRUE(rtest::run_graph_yaml(player_graph(path, params), deterministic, &err)) << err;
  return rtest::received()["col"];
}

}  // namespace

TEST(RecorderPlayer, EveryMessageComesBackBitExactWithItsStamp) {
  const std::string path = rtest::temp_path("roundtrip.mcap");
  const auto script = rtest::make_script(12);
  record(script, path);

  McapReader log(path);
  ASSERT_TRUE(log.status().complete) << log.status().problem;
  EXPECT_EQ(log.messages().size(), script.size());
  EXPECT_EQ(log.channels().size(), static_cast<size_t>(rtest::kPorts));
  EXPECT_EQ(log.schema_of(*log.find_topic("/camera"))->name, "foxglove.CompressedImage");
  EXPECT_EQ(log.schema_of(*log.find_topic("/depth"))->name, "foxglove.RawImage");
  EXPECT_EQ(log.schema_of(*log.find_topic("/odometry"))->name, "foxglove.Odometry");
  EXPECT_EQ(log.schema_of(*log.find_topic("/target"))->name, "tether.Target");
  EXPECT_EQ(log.find_topic("/estimate")->metadata.at("tether_type"), "StateEstimate");

  const auto got = replay(path);
  ASSERT_EQ(got.size(), script.size());
  // Per port, the same messages in the same order, with the same stamps.
  for (int p = 0; p < rtest::kPorts; ++p) {
    std::vector<const rtest::Scripted*> want;
    std::vector<const rtest::Received*> have;
    for (const auto& s : script)
      if (s.port == p) want.push_back(&s);
    for (const auto& r : got)
      if (r.port == p) have.push_back(&r);
    ASSERT_EQ(have.size(), want.size()) << rtest::port_name(p);
    for (size_t i = 0; i < want.size(); ++i) {
      EXPECT_EQ(have[i]->stamp_ns, want[i]->stamp_ns) << rtest::port_name(p) << " #" << i;
      EXPECT_TRUE(rtest::same_packet(have[i]->packet, want[i]->packet))
          << rtest::port_name(p) << " #" << i;
    }
  }
}

TEST(RecorderPlayer, DeterministicReplaysAreIdentical) {
  const std::string path = rtest::temp_path("det.mcap");
  record(rtest::make_script(6), path, "jpeg");
  const auto a = replay(path);
  const auto b = replay(path, "rate: 1");  // pacing is off in deterministic runs
  ASSERT_EQ(a.size(), b.size());
  ASSERT_FALSE(a.empty());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].stamp_ns, b[i].stamp_ns);
    EXPECT_EQ(a[i].port, b[i].port);
    EXPECT_EQ(a[i].packet.seq, b[i].packet.seq);
    EXPECT_TRUE(rtest::same_packet(a[i].packet, b[i].packet)) << "#" << i;
  }
  // Stamps never go backwards on replay.
  for (size_t i = 1; i < a.size(); ++i) EXPECT_LE(a[i - 1].stamp_ns, a[i].stamp_ns);
}

TEST(RecorderPlayer, RealTimeReplayKeepsTheRecordedPaceScaledByRate) {
  // 6 frames 80 ms apart: 0.4 s of log.
  const std::string path = rtest::temp_path("pace.mcap");
  std::vector<rtest::Scripted> targets;
  for (const auto& s : rtest::make_script(6, 1'000'000'000, 80'000'000))
    if (s.port == rtest::kTarget) targets.push_back(s);
  record(targets, path);
  auto wall = [&](const std::string& params) {
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_EQ(replay(path, params, false).size(), 6u);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  EXPECT_GE(wall("rate: 1"), 0.38);
  EXPECT_GE(wall("rate: 2"), 0.19);
  EXPECT_LT(wall("rate: 0"), wall("rate: 1"));
}

TEST(RecorderPlayer, TopicParamsChooseChannelsAndBadChoicesAreClearErrors) {
  const std::string path = rtest::temp_path("choose.mcap");
  record(rtest::make_script(3), path);
  // One port chosen: only that topic is replayed.
  auto only = replay(path, "rate: 0, velocity_topic: /velocity");
  ASSERT_EQ(only.size(), 3u);
  for (const auto& r : only) EXPECT_EQ(r.port, rtest::kVelocity);

  rtest::received().clear();
  std::string err;
  EXPECT_FALSE(rtest::run_graph_yaml(player_graph(path, "target_topic: /targte"), true, &err));
  EXPECT_NE(err.find("no topic '/targte'"), std::string::npos) << err;
  EXPECT_NE(err.find("did you mean '/target'"), std::string::npos) << err;

  EXPECT_FALSE(rtest::run_graph_yaml(player_graph(path, "target_topic: /velocity"), true, &err));
  EXPECT_NE(err.find("holds VelocityCommand"), std::string::npos) << err;
  EXPECT_NE(err.find("sends Target"), std::string::npos) << err;

  EXPECT_FALSE(rtest::run_graph_yaml(player_graph("/nonexistent/log.mcap"), true, &err));
  EXPECT_NE(err.find("/nonexistent/log.mcap"), std::string::npos) << err;
}

TEST(RecorderPlayer, TwoTopicsOfOneTypeMustBeChosen) {
  const std::string path = rtest::temp_path("two.mcap");
  std::vector<rtest::Scripted> s;
  for (const auto& m : rtest::make_script(3))
    if (m.port == rtest::kTarget) s.push_back(m);  // each goes to both recorder inputs
  rtest::script() = s;
  std::string yaml =
      "nodes:\n  src: {plugin: rt_script_source}\n  rec: {plugin: mcap_recorder, params: {path: '" +
      path + "', topics: '/measurement,/filtered'}}\nedges:\n  - src.target -> rec.in0\n  - src.target -> rec.in1\n";
  std::string err;
  ASSERT_TRUE(rtest::run_graph_yaml(yaml, true, &err)) << err;
  EXPECT_FALSE(rtest::run_graph_yaml(player_graph(path), true, &err));
  EXPECT_NE(err.find("choose one with param 'target_topic'"), std::string::npos) << err;
  EXPECT_EQ(replay(path, "rate: 0, target_topic: /filtered").size(), 3u);
}

TEST(Recorder, UnrecordableTypesAndBadParamsAreClearErrors) {
  std::string err;
  const std::string path = rtest::temp_path("ticks.mcap");
  EXPECT_FALSE(rtest::run_graph_yaml(
      "nodes:\n  t: {plugin: tick_source, params: {count: 3, rate_hz: 1000}}\n"
      "  rec: {plugin: mcap_recorder, params: {path: '" + path + "'}}\n"
      "edges:\n  - t.tick -> rec.in0\n", true, &err));
  EXPECT_NE(err.find("'Empty' cannot be recorded"), std::string::npos) << err;
  EXPECT_NE(err.find("in0"), std::string::npos) << err;
  // What was recorded before the failure is a complete log (stop() closed it).
  EXPECT_TRUE(McapReader(path).status().complete);

  EXPECT_FALSE(rtest::run_graph_yaml(
      "nodes:\n  src: {plugin: rt_script_source}\n  rec: {plugin: mcap_recorder, params: {path: '" +
      path + "', topics: '/a,/a'}}\nedges:\n  - src.target -> rec.in0\n", true, &err));
  EXPECT_NE(err.find("named twice"), std::string::npos) << err;

  // Missing folders are created; a folder that cannot be (a file is in the way) is an error.
  rtest::script() = rtest::make_script(1);
  const std::string nested = rtest::temp_path("new/folder/x.mcap");
  EXPECT_TRUE(rtest::run_graph_yaml(
      "nodes:\n  src: {plugin: rt_script_source}\n  rec: {plugin: mcap_recorder, params: {path: '" +
      nested + "'}}\nedges:\n  - src.target -> rec.in0\n", true, &err)) << err;
  EXPECT_TRUE(McapReader(nested).status().complete);
  const std::string blocked = rtest::temp_path("a_file");
  rtest::spit(blocked, "x");
  EXPECT_FALSE(rtest::run_graph_yaml(
      "nodes:\n  src: {plugin: rt_script_source}\n  rec: {plugin: mcap_recorder, params: {path: '" +
      blocked + "/x.mcap'}}\nedges:\n  - src.target -> rec.in0\n", true, &err));
  EXPECT_NE(err.find("cannot create log '" + blocked + "/x.mcap'"), std::string::npos) << err;
}

TEST(Recorder, ANodeFailureLeavesACompleteLogOfWhatCameBefore) {
  const std::string path = rtest::temp_path("failure.mcap");
  const auto script = rtest::make_script(6);
  rtest::script() = script;
  rtest::fail_after() = 20;
  std::string err;
  EXPECT_FALSE(rtest::run_graph_yaml(recorder_graph(path, "png"), true, &err));
  rtest::fail_after() = -1;
  EXPECT_NE(err.find("scripted failure"), std::string::npos) << err;
  McapReader log(path);
  EXPECT_TRUE(log.status().complete) << log.status().problem;
  ASSERT_GT(log.messages().size(), 0u);
  EXPECT_LE(log.messages().size(), 20u);
}

TEST(Player, ATruncatedLogReplaysItsReadablePart) {
  const std::string path = rtest::temp_path("full.mcap");
  const auto script = rtest::make_script(8);
  record(script, path);
  const std::string bytes = rtest::slurp(path);
  const std::string cut = rtest::temp_path("half.mcap");
  rtest::spit(cut, bytes.substr(0, bytes.size() / 2));
  McapReader log(cut);
  ASSERT_FALSE(log.status().complete);
  const auto got = replay(cut);
  EXPECT_GT(got.size(), 0u);
  EXPECT_EQ(got.size(), log.messages().size());
  EXPECT_LT(got.size(), script.size());
}

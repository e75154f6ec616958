// The shipped graphs: record a real colour-tracking run (vtest.avi), then replay its
// measurements through the Kalman filter; the replayed filter gives the recorded outputs.
#include <gtest/gtest.h>

#include <filesystem>

#include <tether/graph.hpp>
#include <tether/registry.hpp>
#include <tether/runtime.hpp>

#include "mcap_reader.hpp"
#include "test_files.hpp"

using namespace tether::record;

namespace {

tether::GraphDesc load(const std::string& file, tether::Diagnostics& d) {
  return tether::load_graph_file(std::string(TETHER_SOURCE_DIR) + "/graphs/" + file, d);
}

tether::NodeDesc* find_node(tether::GraphDesc& g, const std::string& name) {
  for (auto& n : g.nodes)
    if (n.name == name) return &n;
  return nullptr;
}

// Runs a shipped graph; its node `kf` takes the parameters of `kf_from`'s (when given), so that
// the replay filters exactly as the recorded run did, whatever the tracking graph's tuning.
bool run_file(const std::string& file, const std::vector<std::string>& overrides, std::string* error,
              const std::string& kf_from = "") {
  auto& reg = tether::PluginRegistry::global();
  reg.load_default();
  tether::Diagnostics d;
  tether::GraphDesc g = load(file, d);
  if (!kf_from.empty()) {
    tether::GraphDesc source = load(kf_from, d);
    tether::NodeDesc* to = find_node(g, "kf");
    const tether::NodeDesc* from = find_node(source, "kf");
    if (!to || !from) {
      *error = "no node 'kf' in " + file + " or " + kf_from;
      return false;
    }
    to->params = from->params;
  }
  for (const std::string& o : overrides) tether::apply_override(g, o, d);
  auto graph = d.ok() ? tether::build_graph(g, reg, d) : nullptr;
  if (!graph) {
    *error = d.format();
    return false;
  }
  tether::Runtime rt(*graph);
  tether::RunOptions opt;
  opt.deterministic = true;
  const tether::RunResult r = rt.run(opt);
  *error = r.error;
  return r.ok;
}

}  // namespace

TEST(RecordGraphs, ARecordedRunReplaysThroughTheFilterToTheSameTargets) {
  const std::string log = rtest::temp_path("track.mcap");
  const std::string replayed = rtest::temp_path("replayed.mcap");
  std::string err;
  ASSERT_TRUE(run_file("record_track_video.yaml",
                       {"src.max_frames=40", "rec.path=" + log,
                        "overlay.path=" + rtest::temp_path("overlay.avi"),
                        "csv.path=" + rtest::temp_path("track.csv")},
                       &err))
      << err;
  McapReader rec(log);
  ASSERT_TRUE(rec.status().complete) << rec.status().problem;
  const auto measurements = read_channel(log, "/measurement");
  const auto targets = read_channel(log, "/target");
  EXPECT_EQ(read_channel(log, "/camera").size(), 40u);
  EXPECT_EQ(measurements.size(), 40u);
  EXPECT_EQ(targets.size(), 40u);
  const size_t estimates = read_channel(log, "/estimate").size();  // none before a track starts
  EXPECT_GT(estimates, 30u);
  EXPECT_LE(estimates, 40u);

  ASSERT_TRUE(run_file("replay_kalman.yaml",
                       {"play.path=" + log, "rec.path=" + replayed,
                        "csv.path=" + rtest::temp_path("replay.csv")},
                       &err, "record_track_video.yaml"))
      << err;
  const auto again = read_channel(replayed, "/target");
  ASSERT_EQ(again.size(), targets.size());
  for (size_t i = 0; i < targets.size(); ++i) {
    EXPECT_EQ(again[i].stamp_ns, targets[i].stamp_ns) << i;
    EXPECT_EQ(again[i].json, targets[i].json) << i;  // same filter, same input: same bits
  }
  const auto meas_again = read_channel(replayed, "/measurement");
  ASSERT_EQ(meas_again.size(), measurements.size());
  for (size_t i = 0; i < measurements.size(); ++i) EXPECT_EQ(meas_again[i].json, measurements[i].json);
}

// graphs/record_ros2_bag.yaml writes a bag folder of the same run; graphs/replay_kalman.yaml
// replays its /measurement (vision_msgs/msg/Detection2D) through the filter.
TEST(RecordGraphs, TheRos2BagGraphWritesABagThatReplays) {
  const std::string bag = rtest::temp_path("colour_bag");
  std::string err;
  ASSERT_TRUE(run_file("record_ros2_bag.yaml",
                       {"src.max_frames=20", "rec.path=" + bag,
                        "overlay.path=" + rtest::temp_path("overlay_bag.avi"),
                        "csv.path=" + rtest::temp_path("track_bag.csv")},
                       &err))
      << err;
  ASSERT_TRUE(std::filesystem::exists(bag + "/metadata.yaml"));
  McapReader r(bag + "/colour_bag_0.mcap");
  ASSERT_TRUE(r.status().complete) << r.status().problem;
  EXPECT_EQ(r.profile(), "ros2");
  ASSERT_NE(r.find_topic("/camera/image_raw"), nullptr);
  EXPECT_EQ(r.schema_of(*r.find_topic("/camera/image_raw"))->name, "sensor_msgs/msg/Image");
  EXPECT_EQ(r.schema_of(*r.find_topic("/measurement"))->name, "vision_msgs/msg/Detection2D");
  EXPECT_EQ(r.messages_of(*r.find_topic("/camera/image_raw")).size(), 20u);
  const size_t measured = r.messages_of(*r.find_topic("/measurement")).size();
  EXPECT_GT(measured, 0u);

  const std::string replayed = rtest::temp_path("replayed_bag.mcap");
  ASSERT_TRUE(run_file("replay_kalman.yaml",
                       {"play.path=" + bag, "rec.path=" + replayed,
                        "csv.path=" + rtest::temp_path("replay_bag.csv")},
                       &err, "record_track_video.yaml"))
      << err;
  EXPECT_EQ(read_channel(replayed, "/measurement").size(), measured);
  EXPECT_EQ(read_channel(replayed, "/target").size(), measured);
}

// The shipped graphs: record a real colour-tracking run (vtest.avi), then replay its
// measurements through the Kalman filter; the replayed filter gives the recorded outputs.
#include <gtest/gtest.h>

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

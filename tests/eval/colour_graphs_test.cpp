// The shipped colour graphs, end to end on real data: graphs/colour_track_video.yaml on the
// OTB Crossing sequence and on vtest.avi, graphs/colour_follow.yaml on vtest.avi.
#include <gtest/gtest.h>
#include <tether/graph.hpp>
#include <tether/runtime.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/videoio.hpp>

#include <tether/plugin.hpp>
#include <tether/types.hpp>

#include "graph_run.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;
using namespace tether;

namespace {

/// Keeps the true face centres of a GroundTruth stream, in frame order.
std::vector<cv::Point2d>& truth_centres() {
  static std::vector<cv::Point2d> c;
  return c;
}

class TruthCentres : public Node {
 public:
  void declare(Spec& s) override { in_ = s.input<GroundTruth>("truth", "ground truth"); }
  void process(Context& ctx) override { truth_centres().push_back(ctx.get(in_)->center); }

 private:
  Input<GroundTruth> in_;
};

}  // namespace

TETHER_PLUGIN(TruthCentres, "test_truth_centres")

namespace {

const std::string kData = TETHER_SHARED_DATA;
const std::string kGraphs = std::string(TETHER_SOURCE_DIR) + "/graphs/";

RunResult run_graph(const std::string& file, const std::vector<std::string>& sets) {
  return tether_test::run_graph_file(kGraphs + file, sets);
}

struct CsvRow {
  int present;
  double cx, cy, bx, by, bw, bh;
};

std::vector<CsvRow> read_targets(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  std::vector<CsvRow> rows;
  while (std::getline(in, line)) {
    CsvRow r{};
    double frame, stamp, area;
    std::sscanf(line.c_str(), "%lf,%lf,%d,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &frame, &stamp,
                &r.present, &r.cx, &r.cy, &area, &r.bx, &r.by, &r.bw, &r.bh);
    rows.push_back(r);
  }
  return rows;
}

int video_frames(const fs::path& p) {
  cv::VideoCapture cap(p.string());
  int n = 0;
  cv::Mat f;
  while (cap.read(f)) ++n;
  return n;
}

}  // namespace

TEST(ColourGraphs, TrackVideoGraphRunsOnCrossingAndSmoothsTheDetections) {
  // The graph file, plus a CSV of the raw detections beside the filtered ones.
  const fs::path out = tether_test::scratch_dir() / "colour_graph_crossing";
  Diagnostics d;
  GraphDesc g = load_graph_file(kGraphs + "colour_track_video.yaml", d);
  for (const std::string& s : {"src.path=" + kData + "/otb/Crossing/img/%04d.jpg",
                              std::string("det.init_box=[205, 151, 17, 50]"),
                              "overlay.path=" + (out / "overlay.avi").string(),
                              "csv.path=" + (out / "targets.csv").string()})
    apply_override(g, s, d);
  g.add_node("raw", "target_csv_writer").params["path"] = tether::ConfigValue((out / "raw.csv").string());
  g.add_edge("det.target", "raw.target");
  ASSERT_TRUE(d.ok()) << d.format();
  auto r = tether_test::run_deterministic(g);
  ASSERT_TRUE(r.ok) << r.error;

  const auto kf = read_targets(out / "targets.csv"), det = read_targets(out / "raw.csv");
  ASSERT_EQ(kf.size(), 120u);
  ASSERT_EQ(det.size(), 120u);
  EXPECT_EQ(video_frames(out / "overlay.avi"), 120);
  // Between consecutive detected frames the filtered centre steps less than the raw one.
  double raw_steps = 0, kf_steps = 0;
  int pairs = 0;
  for (size_t i = 1; i < det.size(); ++i) {
    if (!(det[i].present && det[i - 1].present)) continue;
    raw_steps += std::pow(det[i].cx - det[i - 1].cx, 2) + std::pow(det[i].cy - det[i - 1].cy, 2);
    kf_steps += std::pow(kf[i].cx - kf[i - 1].cx, 2) + std::pow(kf[i].cy - kf[i - 1].cy, 2);
    ++pairs;
  }
  ASSERT_GT(pairs, 5);
  EXPECT_LT(kf_steps, raw_steps);
  // Every detected frame gives a filtered target; misses are bridged for a few frames only.
  for (size_t i = 0; i < det.size(); ++i)
    if (det[i].present) {
      EXPECT_TRUE(kf[i].present) << "frame " << i + 1;
    }
}

TEST(ColourGraphs, DemoGraphKeepsThePersonAsItComesNearer) {
  // graphs/demo.yaml as `make demo` runs it: the generated person sways across the view and
  // comes up to 1.2 times its first size (its shirt then holds 3 to 4 times the torso part the
  // reference area was counted on); the track must hold throughout, on the face.
  const fs::path out = tether_test::scratch_dir() / "demo";
  Diagnostics d;
  GraphDesc g = load_graph_file(kGraphs + "demo.yaml", d);
  for (const std::string& s : {"overlay.path=" + (out / "overlay.avi").string(),
                               "targets.path=" + (out / "kf.csv").string(),
                               "head_commands.path=" + (out / "head.csv").string(),
                               "base_commands.path=" + (out / "base.csv").string()})
    apply_override(g, s, d);
  g.add_node("truth", "test_truth_centres");
  g.add_edge("frames.truth", "truth.truth");
  ASSERT_TRUE(d.ok()) << d.format();
  truth_centres().clear();
  const RunResult r = tether_test::run_deterministic(g);
  ASSERT_TRUE(r.ok) << r.error;
  const auto kf = read_targets(out / "kf.csv");
  const auto& truth = truth_centres();
  ASSERT_EQ(kf.size(), 300u);
  ASSERT_EQ(truth.size(), 300u);
  int tracked = 0;
  double error = 0;
  for (size_t i = 0; i < kf.size(); ++i) {
    if (!kf[i].present) continue;
    ++tracked;
    error += std::hypot(kf[i].cx - truth[i].x, kf[i].cy - truth[i].y);
  }
  EXPECT_GE(tracked, 295);
  ASSERT_GT(tracked, 0);
  EXPECT_LT(error / tracked, 4.0) << "mean distance to the true face centre, px";
  std::printf("demo graph: tracked %d of 300 frames, mean face-centre error %.2f px\n", tracked,
              error / tracked);
}

TEST(ColourGraphs, TrackVideoGraphRunsOnTheSampleVideo) {
  const fs::path out = tether_test::scratch_dir() / "colour_graph_vtest";
  auto r = run_graph("colour_track_video.yaml",
                     {"src.max_frames=40", "overlay.path=" + (out / "overlay.avi").string(),
                      "csv.path=" + (out / "targets.csv").string()});
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(read_targets(out / "targets.csv").size(), 40u);
  EXPECT_EQ(video_frames(out / "overlay.avi"), 40);
}

TEST(ColourGraphs, FollowGraphValidatesAndCommandsOnTheSampleVideo) {
  const fs::path out = tether_test::scratch_dir() / "colour_follow";
  fs::create_directories(out);
  auto r = run_graph("colour_follow.yaml",
                     {"cam.path=" + kData + "/video/vtest.avi", "cam.device=-1", "cam.width=0",
                      "cam.height=0", "cam.fps=0", "cam.realtime=false", "cam.max_frames=30",
                      "det.init_box=[253, 220, 30, 88]",
                      "head_driver.path=" + (out / "head.csv").string(),
                      "base_driver.path=" + (out / "base.csv").string()});
  ASSERT_TRUE(r.ok) << r.error;
  auto count = [](const fs::path& p, const char* type) {
    std::ifstream in(p);
    int n = 0;
    for (std::string l; std::getline(in, l);) n += l.find(type) != std::string::npos;
    return n;
  };
  EXPECT_EQ(count(out / "head.csv", ",pan_tilt,"), 30);
  EXPECT_EQ(count(out / "base.csv", ",velocity,"), 60);  // the mux fires on each input
}

TEST(ColourGraphs, MissingKalmanModelFileIsAClearError) {
  auto r = run_graph("colour_track_video.yaml",
                     {"src.max_frames=2", "kf.model_file=/nonexistent/kalman.yaml",
                      "overlay.path=" + tether_test::scratch_path("x.avi"),
                      "csv.path=" + tether_test::scratch_path("x.csv")});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("/nonexistent/kalman.yaml"), std::string::npos) << r.error;
  r = run_graph("colour_track_video.yaml", {"kf.window_scale=wide"});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("window_scale"), std::string::npos) << r.error;
}

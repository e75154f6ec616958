// overlay_video_writer and target_csv_writer on real frames (the OTB Crossing sequence).
#include <gtest/gtest.h>
#include <tether/graph.hpp>
#include <tether/plugin.hpp>
#include <tether/runtime.hpp>
#include <tether/testing.hpp>
#include <tether/types.hpp>

#include <filesystem>
#include <fstream>
#include <opencv2/videoio.hpp>

#include "graph_run.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;
using namespace tether;

namespace {

/// The ground truth as a perfect tracker's Target: the truth box, its centre, present.
class TruthAsTarget : public Node {
 public:
  void declare(Spec& s) override {
    in_ = s.input<GroundTruth>("truth", "ground truth");
    out_ = s.output<Target>("target", "the truth as a Target");
  }
  void process(Context& ctx) override {
    const GroundTruth& g = *ctx.get(in_);
    Target t;
    t.present = g.present;
    t.box = g.box;
    t.center = g.center;
    t.area = g.area;
    t.confidence = g.present ? 1 : 0;
    t.id = g.frame;
    ctx.send(out_, t);
  }

 private:
  Input<GroundTruth> in_;
  Output<Target> out_;
};

}  // namespace

TETHER_PLUGIN(TruthAsTarget, "test_truth_as_target")

namespace {

const std::string kCrossing = std::string(TETHER_SHARED_DATA) + "/otb/Crossing";

/// otb_source (its truth as the target) -> overlay + CSV, first `frames` frames; the truth
/// stream also goes to their `truth` inputs.
RunResult record(const std::string& video, const std::string& csv, int frames,
                 std::string* diags = nullptr) {
  GraphDesc g;
  auto& src = g.add_node("src", "otb_source");
  src.params["path"] = tether::ConfigValue(kCrossing);
  src.params["max_frames"] = tether::ConfigValue(frames);
  g.add_node("overlay", "overlay_video_writer").params["path"] = tether::ConfigValue(video);
  g.add_node("csv", "target_csv_writer").params["path"] = tether::ConfigValue(csv);
  g.add_node("perfect", "test_truth_as_target");
  g.add_edge("src.truth", "perfect.truth");
  g.add_edge("src.image", "overlay.image");
  g.add_edge("perfect.target", "overlay.target");
  g.add_edge("perfect.target", "csv.target");
  g.add_edge("src.truth", "overlay.truth");
  g.add_edge("src.truth", "csv.truth");
  RunResult r = tether_test::run_deterministic(g);
  if (!r.ok && diags) *diags = r.error;
  return r;
}

}  // namespace

TEST(Sinks, OverlayVideoAndCsvHoldEveryFrame) {
  const fs::path dir = tether_test::scratch_dir() / "sinks" / "nested";
  const std::string video = (dir / "overlay.avi").string(), csv = (dir / "targets.csv").string();
  auto r = record(video, csv, 12);
  ASSERT_TRUE(r.ok) << r.error;

  cv::VideoCapture cap(video);
  ASSERT_TRUE(cap.isOpened());
  int n = 0;
  cv::Mat f, first;
  while (cap.read(f)) {
    if (n == 0) first = f.clone();
    ++n;
  }
  EXPECT_EQ(n, 12);
  ASSERT_FALSE(first.empty());
  EXPECT_EQ(first.cols, 360);
  EXPECT_EQ(first.rows, 240);
  // The target box of frame 1 (204,150,17,50 in 0-based pixels: groundtruth_rect.txt's
  // 1-based 205,151) is drawn green on its left edge.
  const cv::Vec3b px = first.at<cv::Vec3b>(175, 204);
  EXPECT_GT(px[1], 150);
  EXPECT_LT(px[2], 100);

  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("frame,stamp_s,present,cx,cy,area,box_x", 0), 0u);
  std::vector<std::string> rows;
  while (std::getline(in, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 12u);
  EXPECT_EQ(rows[0].rfind("1,0.000000,1,212.500,175.000,", 0), 0u) << rows[0];
  // The truth columns come from the truth input: frame 1's box.
  const std::string truth = ",1,204.000,150.000,17.000,50.000";
  ASSERT_GE(rows[0].size(), truth.size());
  EXPECT_EQ(rows[0].substr(rows[0].size() - truth.size()), truth) << rows[0];
}

GroundTruth truth_box(cv::Rect2d box) {
  GroundTruth g;
  g.present = true;
  g.box = box;
  g.center = (box.tl() + box.br()) * 0.5;
  return g;
}

// The truth columns hold the GroundTruth of the row's stamp; without one (none connected, none
// yet, or another frame's) they are 0, as the CSV contract has it.
TEST(Sinks, CsvTruthColumnsComeFromTheTruthOfTheSameStamp) {
  const std::string csv = tether_test::scratch_path("truth_columns.csv");
  auto h = tether::testing::Harness::node("target_csv_writer", {{"path", csv}});
  Target t;
  t.present = true;
  t.center = {5, 6};
  t.confidence = 1;
  h.feed("target", t, 5);  // no truth yet
  ASSERT_TRUE(h.run()) << h.error();
  h.feed("truth", truth_box({10, 20, 30, 40}), 10);
  h.feed("target", t, 10);  // its truth
  ASSERT_TRUE(h.run()) << h.error();
  h.feed("truth", truth_box({1, 2, 3, 4}), 20);
  h.feed("target", t, 30);  // a truth of another frame
  ASSERT_TRUE(h.run()) << h.error();
  ASSERT_TRUE(h.finish().ok) << h.error();
  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  std::vector<std::string> rows;
  while (std::getline(in, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 3u);
  const auto tail = [](const std::string& row) { return row.substr(row.find(",1.0000,") + 8); };
  EXPECT_EQ(tail(rows[0]), "0,0.000,0.000,0.000,0.000") << rows[0];
  EXPECT_EQ(tail(rows[1]), "1,10.000,20.000,30.000,40.000") << rows[1];
  EXPECT_EQ(tail(rows[2]), "0,0.000,0.000,0.000,0.000") << rows[2];
}

TEST(Sinks, OverlayDrawsTheTruthOfTheSameStampWhite) {
  const std::string video = tether_test::scratch_path("truth_overlay.avi");
  auto h = tether::testing::Harness::node("overlay_video_writer", {{"path", video}});
  Image img;
  img.pixels = cv::Mat(96, 128, CV_8UC3, cv::Scalar::all(0));
  Target lost;  // not present: only the truth is drawn (and "lost")
  h.feed("truth", truth_box({40, 30, 40, 40}), 0);
  h.feed("image", img, 0);
  h.feed("target", lost, 0);
  ASSERT_TRUE(h.run()) << h.error();
  h.feed("truth", truth_box({40, 30, 40, 40}), 1);
  h.feed("image", img, 2);
  h.feed("target", lost, 2);  // the truth is of frame 1: not drawn
  ASSERT_TRUE(h.run()) << h.error();
  ASSERT_TRUE(h.finish().ok) << h.error();
  cv::VideoCapture cap(video);
  cv::Mat first, second;
  ASSERT_TRUE(cap.read(first));
  ASSERT_TRUE(cap.read(second));
  EXPECT_GT(first.at<cv::Vec3b>(50, 40)[0], 180);  // left edge of the truth box
  EXPECT_GT(first.at<cv::Vec3b>(50, 40)[1], 180);
  EXPECT_LT(second.at<cv::Vec3b>(50, 40)[1], 60);
}

TEST(Sinks, UnwritablePathsAreClearErrors) {
  auto r = record("/proc/tether/x.avi", tether_test::scratch_path("ok.csv"), 2);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("/proc/tether"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("cannot be created"), std::string::npos) << r.error;

  r = record(tether_test::scratch_path("ok.avi"), tether_test::scratch_dir().string(), 2);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("is a folder"), std::string::npos) << r.error;

  r = record(tether_test::scratch_path("ok.avi"), "", 2);
  EXPECT_FALSE(r.ok);  // required path
}

// overlay_video_writer and target_csv_writer on real frames (the OTB Crossing sequence).
#include <gtest/gtest.h>
#include <tether/graph.hpp>
#include <tether/runtime.hpp>

#include <filesystem>
#include <fstream>
#include <opencv2/videoio.hpp>

#include "graph_run.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;
using namespace tether;

namespace {

const std::string kCrossing = std::string(TETHER_SHARED_DATA) + "/otb/Crossing";

/// otb_source (its truth as the target) -> overlay + CSV, first `frames` frames.
RunResult record(const std::string& video, const std::string& csv, int frames,
                 std::string* diags = nullptr) {
  GraphDesc g;
  auto& src = g.add_node("src", "otb_source");
  src.params["path"] = tether::ConfigValue(kCrossing);
  src.params["max_frames"] = tether::ConfigValue(frames);
  g.add_node("overlay", "overlay_video_writer").params["path"] = tether::ConfigValue(video);
  g.add_node("csv", "target_csv_writer").params["path"] = tether::ConfigValue(csv);
  g.add_edge("src.image", "overlay.image");
  g.add_edge("src.truth", "overlay.target");
  g.add_edge("src.truth", "csv.target");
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
  // The target box of frame 1 (205,151,17,50) is drawn green on its left edge.
  const cv::Vec3b px = first.at<cv::Vec3b>(175, 205);
  EXPECT_GT(px[1], 150);
  EXPECT_LT(px[2], 100);

  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("frame,stamp_s,present,cx,cy,area,box_x", 0), 0u);
  std::vector<std::string> rows;
  while (std::getline(in, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 12u);
  EXPECT_EQ(rows[0].rfind("1,0.000000,1,213.500,176.000,", 0), 0u) << rows[0];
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

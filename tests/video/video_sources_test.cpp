// video_source and otb_source in graphs: frames, sizes, stamps, ground truth, looping and the
// errors bad input gives.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <tether/graph.hpp>
#include <tether/plugin.hpp>
#include <tether/runtime.hpp>
#include <tether/types.hpp>

#include "graph_run.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;
using namespace tether;

namespace {

struct Seen {
  std::vector<int64_t> stamps;
  std::vector<cv::Size> sizes;
  std::vector<GroundTruth> truths;
};
Seen& seen() {
  static Seen s;
  return s;
}

class RecordImage : public Node {
 public:
  void declare(Spec& s) override { in_ = s.input<Image>("in", "frames"); }
  void process(Context& ctx) override {
    seen().stamps.push_back(ctx.stamp_ns());
    seen().sizes.push_back(ctx.get(in_)->pixels.size());
  }
  Input<Image> in_;
};

class RecordTruth : public Node {
 public:
  void declare(Spec& s) override {
    img_ = s.input<Image>("image", "frames");
    truth_ = s.input<GroundTruth>("truth", "ground truth");
  }
  void process(Context& ctx) override {
    seen().sizes.push_back(ctx.get(img_)->pixels.size());
    seen().truths.push_back(*ctx.get(truth_));
  }
  Input<Image> img_;
  Input<GroundTruth> truth_;
};

}  // namespace

TETHER_PLUGIN(RecordImage, "test_record_image")
TETHER_PLUGIN(RecordTruth, "test_record_truth")

namespace {

RunResult run(GraphDesc& g) {
  seen() = {};
  return tether_test::run_deterministic(g);
}

GraphDesc video_graph(const std::map<std::string, std::string>& params) {
  GraphDesc g;
  auto& cam = g.add_node("cam", "video_source");
  for (const auto& [k, v] : params) cam.params[k] = tether::ConfigValue::parse_yaml(v);
  g.add_node("rec", "test_record_image");
  g.add_edge("cam.image", "rec.in");
  return g;
}

const std::string kVideo = TETHER_SHARED_DATA "/video/vtest.avi";

}  // namespace

TEST(VideoSource, ReadsFramesResizedWithFrameTimeStamps) {
  auto g = video_graph({{"path", kVideo}, {"max_frames", "5"}, {"width", "320"},
                        {"height", "240"}, {"realtime", "false"}});
  const RunResult r = run(g);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(seen().sizes.size(), 5u);
  EXPECT_EQ(seen().sizes[0], cv::Size(320, 240));
  // vtest.avi is 10 fps: frame k is stamped k * 100 ms when not paced to the wall clock.
  EXPECT_EQ(seen().stamps[3] - seen().stamps[2], 100'000'000);
}

TEST(VideoSource, NativeSizeAndFpsOverride) {
  auto g = video_graph({{"path", kVideo}, {"max_frames", "3"}, {"fps", "25"}});
  const RunResult r = run(g);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(seen().sizes.size(), 3u);
  EXPECT_EQ(seen().sizes[0], cv::Size(768, 576));
  EXPECT_EQ(seen().stamps[1] - seen().stamps[0], 40'000'000);
}

TEST(VideoSource, LoopsAShortFile) {
  // A 3-frame file written here, looped to 7 frames.
  const fs::path file = tether_test::scratch_dir() / "loop.avi";
  {
    cv::VideoWriter w(file.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, {64, 48});
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < 3; ++i) w.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(40 * i, 0, 0)));
  }
  auto g = video_graph({{"path", file.string()}, {"loop", "true"}, {"max_frames", "7"},
                        {"realtime", "false"}});
  const RunResult r = run(g);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(seen().sizes.size(), 7u);
  fs::remove(file);
}

TEST(VideoSource, MissingFileIsAClearError) {
  auto g = video_graph({{"path", "/nonexistent/clip.avi"}});
  const RunResult r = run(g);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("/nonexistent/clip.avi"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("cam"), std::string::npos) << r.error;
}

TEST(VideoSource, NeedsAPathOrADevice) {
  auto g = video_graph({});
  const RunResult r = run(g);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("device"), std::string::npos) << r.error;
}

namespace {

GraphDesc otb_graph(const std::string& path, const std::map<std::string, std::string>& params = {}) {
  GraphDesc g;
  auto& src = g.add_node("src", "otb_source");
  src.params["path"] = tether::ConfigValue(path);
  for (const auto& [k, v] : params) src.params[k] = tether::ConfigValue::parse_yaml(v);
  g.add_node("rec", "test_record_truth");
  g.add_edge("src.image", "rec.image");
  g.add_edge("src.truth", "rec.truth");
  return g;
}

}  // namespace

TEST(OtbSource, EmitsEveryFrameWithItsGroundTruth) {
  auto g = otb_graph(TETHER_SHARED_DATA "/otb/Crossing");
  const RunResult r = run(g);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(seen().truths.size(), 120u);
  EXPECT_EQ(seen().sizes[0], cv::Size(360, 240));
  const GroundTruth& t0 = seen().truths[0];
  EXPECT_TRUE(t0.present);
  // groundtruth_rect.txt says 205,151,17,50 in OTB's 1-based pixels: 204,150 from 0.
  EXPECT_EQ(t0.box, cv::Rect2d(204, 150, 17, 50));
  EXPECT_EQ(t0.frame, 1);
  EXPECT_DOUBLE_EQ(t0.center.x, 204 + 8.5);
  EXPECT_DOUBLE_EQ(t0.center.y, 150 + 25);
}

TEST(OtbSource, FirstFrameAndMaxFrames) {
  auto g = otb_graph(TETHER_SHARED_DATA "/otb/Crossing", {{"first_frame", "3"}, {"max_frames", "4"}});
  const RunResult r = run(g);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(seen().truths.size(), 4u);
  EXPECT_EQ(seen().truths[0].frame, 3);
  EXPECT_EQ(seen().truths[0].box, cv::Rect2d(200, 149, 18, 49));  // line 3: 201,150,18,49
}

TEST(OtbSource, UnreadableImageFailsNamingTheFile) {
  fs::path dir = tether_test::scratch_dir() / "otb_src";
  fs::create_directories(dir / "img");
  cv::imwrite((dir / "img" / "0001.jpg").string(), cv::Mat(8, 8, CV_8UC3, cv::Scalar::all(90)));
  std::ofstream(dir / "img" / "0002.jpg") << "garbage";
  std::ofstream(dir / "groundtruth_rect.txt") << "1,1,4,4\n1,1,4,4\n";
  auto g = otb_graph(dir.string());
  const RunResult r = run(g);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("0002.jpg"), std::string::npos) << r.error;
  EXPECT_EQ(seen().truths.size(), 1u);
  fs::remove_all(dir);
}

TEST(OtbSource, MalformedGroundTruthFailsAtStart) {
  fs::path dir = tether_test::scratch_dir() / "otb_gt";
  fs::create_directories(dir / "img");
  cv::imwrite((dir / "img" / "0001.jpg").string(), cv::Mat(8, 8, CV_8UC3, cv::Scalar::all(90)));
  std::ofstream(dir / "groundtruth_rect.txt") << "1;2;x;4\n";
  auto g = otb_graph(dir.string());
  const RunResult r = run(g);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("groundtruth_rect.txt:1"), std::string::npos) << r.error;
  EXPECT_TRUE(seen().truths.empty());
  fs::remove_all(dir);
}

TEST(OtbSource, MissingSequenceIsAClearError) {
  auto g = otb_graph("/nonexistent/Seq");
  const RunResult r = run(g);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("/nonexistent/Seq"), std::string::npos) << r.error;
}

// The colour pipeline's camera: a real V4L2 device node when this machine has one (robot
// laptops do; CI machines do not, and then the test is skipped, saying so).
TEST(VideoSource, ReadsARealV4l2DeviceWhenPresent) {
  std::string device;
  for (int i = 0; i < 10 && device.empty(); ++i) {
    const std::string p = "/dev/video" + std::to_string(i);
    if (std::filesystem::exists(p)) device = p;
  }
  if (device.empty()) GTEST_SKIP() << "no /dev/video0..9 on this machine";
  auto g = video_graph({{"path", device}, {"max_frames", "3"}, {"width", "640"},
                        {"height", "480"}});
  const RunResult r = run(g);
  // A node that is not a capture device (a metadata node of a UVC camera) is refused by name.
  if (!r.ok) {
    EXPECT_NE(r.error.find(device), std::string::npos) << r.error;
    return;
  }
  ASSERT_EQ(seen().sizes.size(), 3u) << device;
  EXPECT_GT(seen().sizes[0].area(), 0);
}

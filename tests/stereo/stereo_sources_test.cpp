// The stereo sources on files written here: numbered PNG pairs, a single pair, a
// side-by-side video, a calibration applied on the way; and the errors of bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <tether/testing.hpp>
#include <tether/types.hpp>

#include "graph_run.hpp"
#include "scratch.hpp"
#include "stereo_test_util.hpp"

using namespace tether;
using tether::testing::Harness;
using tether_test::scratch_path;

namespace {

// A file in this test's own folder: the test cases of this program may also run in one
// process, one after the other, and must not see each other's pairs.
std::string pair_path(const std::string& name) {
  const auto* t = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir =
      scratch_path(std::string(t->test_suite_name()) + "." + t->name());
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// Pair i: left and right textures that differ per frame, written as left_00i.png etc.
void write_pairs(int first, int n, cv::Size size) {
  for (int i = first; i < first + n; ++i) {
    const StereoPair p = stereo_test::shifted_pair(size, 8, 400, 0.1);
    cv::Mat l = p.left.pixels.clone(), r = p.right.pixels.clone();
    l.row(0).setTo(cv::Scalar::all(i));  // the frame's number, to check the order
    char ln[64], rn[64];
    std::snprintf(ln, sizeof ln, "left_%03d.png", i);
    std::snprintf(rn, sizeof rn, "right_%03d.png", i);
    cv::imwrite(pair_path(ln), l);
    cv::imwrite(pair_path(rn), r);
  }
}

std::string run_error(Harness& h) {
  h.run();
  return h.error();
}

}  // namespace

TEST(StereoImageSource, ReadsNumberedPairsInOrder) {
  write_pairs(3, 4, {96, 64});
  auto h = Harness::node("stereo_image_source", {{"left", pair_path("left_%03d.png")},
                                                 {"right", pair_path("right_%03d.png")},
                                                 {"first_index", 4},
                                                 {"fx", 400.0},
                                                 {"baseline_m", 0.1},
                                                 {"fps", 10.0}});
  ASSERT_TRUE(h.run()) << h.error();
  const auto pairs = h.outputs<StereoPair>("pair");
  ASSERT_EQ(pairs.size(), 3u);  // 4, 5, 6: until a file is missing
  for (size_t i = 0; i < pairs.size(); ++i) {
    EXPECT_EQ(pairs[i]->left.pixels.size(), cv::Size(96, 64));
    EXPECT_EQ(pairs[i]->left.pixels.at<cv::Vec3b>(0, 0)[0], 4 + i);
    EXPECT_EQ(pairs[i]->left.camera.fx, 400);
    EXPECT_EQ(pairs[i]->left.camera.cx, 47.5);
    EXPECT_EQ(pairs[i]->baseline_m, 0.1);
    EXPECT_EQ(pairs[i].stamp_ns, static_cast<int64_t>(i) * 100'000'000);
  }
  const auto lefts = h.outputs<Image>("left");  // the left image alone, same stamp
  ASSERT_EQ(lefts.size(), pairs.size());
  EXPECT_EQ(lefts[1]->pixels.data, pairs[1]->left.pixels.data);
  EXPECT_EQ(lefts[1].stamp_ns, pairs[1].stamp_ns);
}

TEST(StereoImageSource, CountStopsEarlyAndAMissingFileBeforeItIsAnError) {
  write_pairs(0, 3, {64, 48});
  tether::testing::ParamMap ps{{"left", pair_path("left_%03d.png")},
                               {"right", pair_path("right_%03d.png")},
                               {"fx", 400.0},
                               {"baseline_m", 0.1},
                               {"count", 2}};
  auto h = Harness::node("stereo_image_source", ps);
  ASSERT_TRUE(h.run()) << h.error();
  EXPECT_EQ(h.outputs<StereoPair>("pair").size(), 2u);
  ps["count"] = 5;
  auto h5 = Harness::node("stereo_image_source", ps);
  EXPECT_NE(run_error(h5).find("left_003.png"), std::string::npos) << h5.error();
}

TEST(StereoImageSource, OnePairFromPlainFileNames) {
  write_pairs(0, 1, {64, 48});
  auto h = Harness::node("stereo_image_source", {{"left", pair_path("left_000.png")},
                                                 {"right", pair_path("right_000.png")},
                                                 {"fx", 300.0},
                                                 {"baseline_m", 0.2}});
  ASSERT_TRUE(h.run()) << h.error();
  ASSERT_EQ(h.outputs<StereoPair>("pair").size(), 1u);
}

TEST(StereoImageSource, BadInputIsAClearError) {
  write_pairs(0, 1, {64, 48});
  {  // a stray %s must not reach printf
    auto h = Harness::node("stereo_image_source", {{"left", pair_path("left_%s.png")},
                                                   {"right", pair_path("right_%03d.png")},
                                                   {"fx", 300.0},
                                                   {"baseline_m", 0.2}});
    EXPECT_NE(run_error(h).find("left_%s.png"), std::string::npos) << h.error();
  }
  {
    auto h = Harness::node("stereo_image_source", {{"left", scratch_path("nope_%03d.png")},
                                                   {"right", pair_path("right_%03d.png")},
                                                   {"fx", 300.0},
                                                   {"baseline_m", 0.2}});
    EXPECT_NE(run_error(h).find("nope_000.png' does not exist"), std::string::npos) << h.error();
  }
  {  // no calibration and no focal length
    auto h = Harness::node("stereo_image_source", {{"left", pair_path("left_%03d.png")},
                                                   {"right", pair_path("right_%03d.png")}});
    EXPECT_NE(run_error(h).find("baseline_m"), std::string::npos) << h.error();
  }
  {  // left and right of different sizes
    cv::imwrite(scratch_path("small_r.png"), stereo_test::texture({60, 48}));
    auto h = Harness::node("stereo_image_source", {{"left", pair_path("left_000.png")},
                                                   {"right", scratch_path("small_r.png")},
                                                   {"fx", 300.0},
                                                   {"baseline_m", 0.2}});
    const std::string e = run_error(h);
    EXPECT_NE(e.find("64x48"), std::string::npos) << e;
    EXPECT_NE(e.find("60x48"), std::string::npos) << e;
  }
  {  // a file that is not an image
    std::ofstream(scratch_path("junk_r.png")) << "junk";
    auto h = Harness::node("stereo_image_source", {{"left", pair_path("left_000.png")},
                                                   {"right", scratch_path("junk_r.png")},
                                                   {"fx", 300.0},
                                                   {"baseline_m", 0.2}});
    EXPECT_NE(run_error(h).find("junk_r.png"), std::string::npos) << h.error();
  }
}

TEST(StereoVideoSource, SplitsSideBySideFramesIntoHalves) {
  const std::string path = scratch_path("sbs.avi");
  const cv::Size half(160, 120);
  {
    cv::VideoWriter w(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 15,
                      {2 * half.width, half.height});
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < 5; ++i) {
      cv::Mat f(half.height, 2 * half.width, CV_8UC3);
      f.colRange(0, half.width).setTo(cv::Scalar(200, 40, 40));               // left: blue
      f.colRange(half.width, 2 * half.width).setTo(cv::Scalar(40, 40, 200));  // right: red
      w.write(f);
    }
  }
  auto h =
      Harness::node("stereo_video_source", {{"path", path}, {"fx", 200.0}, {"baseline_m", 0.12}});
  ASSERT_TRUE(h.run()) << h.error();
  const auto pairs = h.outputs<StereoPair>("pair");
  ASSERT_EQ(pairs.size(), 5u);
  for (const auto& p : pairs) {
    ASSERT_EQ(p->left.pixels.size(), half);
    ASSERT_EQ(p->right.pixels.size(), half);
    const cv::Vec3b l = p->left.pixels.at<cv::Vec3b>(60, 80),
                    r = p->right.pixels.at<cv::Vec3b>(60, 80);
    EXPECT_GT(l[0], 150);
    EXPECT_LT(l[2], 90);
    EXPECT_GT(r[2], 150);
    EXPECT_LT(r[0], 90);
    EXPECT_EQ(p->baseline_m, 0.12);
  }
  EXPECT_EQ(pairs[1].stamp_ns - pairs[0].stamp_ns, 1'000'000'000 / 15);
}

TEST(StereoVideoSource, MissingFileIsAClearError) {
  auto h = Harness::node("stereo_video_source",
                         {{"path", scratch_path("none.avi")}, {"fx", 200.0}, {"baseline_m", 0.12}});
  EXPECT_NE(run_error(h).find("none.avi' does not exist"), std::string::npos) << h.error();
}

TEST(StereoCamera, AMissingDeviceIsNamed) {
  auto h = Harness::node("stereo_camera",
                         {{"device", "/dev/video97"}, {"fx", 350.0}, {"baseline_m", 0.12}});
  EXPECT_NE(run_error(h).find("'/dev/video97'"), std::string::npos) << h.error();
}

TEST(StereoSources, ImagesThroughDepthInAGraph) {
  write_pairs(0, 2, {160, 120});
  const std::string yaml =
      "nodes:\n"
      "  cam: {plugin: stereo_image_source, params: {left: '" +
      pair_path("left_%03d.png") + "', right: '" + pair_path("right_%03d.png") +
      "', fx: 400, baseline_m: 0.1}}\n"
      "  depth: {plugin: stereo_depth, params: {num_disparities: 16}}\n"
      "edges:\n"
      "  - cam.pair -> depth.pair\n";
  auto h = Harness::graph(yaml);
  ASSERT_TRUE(h.run()) << h.error();
  const auto depths = h.outputs<DepthImage>("depth.depth");
  ASSERT_EQ(depths.size(), 2u);
  // Shift 8 px, f 400, B 0.1: 5 m in the textured middle.
  EXPECT_NEAR(depths[0]->depth.at<float>(60, 80), 5.0, 0.2);
}

TEST(StereoGraphs, AloeDepthGraphRuns) {
  const auto r = tether_test::run_graph_file(std::string(TETHER_SOURCE_DIR) +
                                             "/graphs/stereo_depth_aloe.yaml");
  EXPECT_TRUE(r.ok) << r.error;
}

TEST(StereoImageSource, CalibrationGivesIntrinsicsAndBaseline) {
  write_pairs(0, 1, {96, 64});
  const std::string cal = scratch_path("rig.yaml");
  {
    cv::FileStorage fs(cal, cv::FileStorage::WRITE);
    const cv::Mat K = (cv::Mat_<double>(3, 3) << 300, 0, 47.5, 0, 300, 31.5, 0, 0, 1);
    fs << "M1" << K << "D1" << cv::Mat::zeros(1, 5, CV_64F) << "M2" << K << "D2"
       << cv::Mat::zeros(1, 5, CV_64F) << "R" << cv::Mat::eye(3, 3, CV_64F) << "T"
       << (cv::Mat_<double>(3, 1) << -0.12, 0, 0) << "image_size" << std::vector<int>{96, 64};
  }
  // fx and baseline_m of the parameters are not used when a calibration is given.
  auto h = Harness::node("stereo_image_source", {{"left", pair_path("left_000.png")},
                                                 {"right", pair_path("right_000.png")},
                                                 {"calibration", cal},
                                                 {"fx", 999.0},
                                                 {"baseline_m", 9.0}});
  ASSERT_TRUE(h.run()) << h.error();
  const auto pairs = h.outputs<StereoPair>("pair");
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_NEAR(pairs[0]->left.camera.fx, 300, 1e-6);
  EXPECT_NEAR(pairs[0]->right.camera.fx, 300, 1e-6);
  EXPECT_NEAR(pairs[0]->baseline_m, 0.12, 1e-9);
  // A calibration for another size is refused with both sizes.
  write_pairs(0, 1, {80, 64});
  auto h2 = Harness::node("stereo_image_source", {{"left", pair_path("left_000.png")},
                                                  {"right", pair_path("right_000.png")},
                                                  {"calibration", cal}});
  const std::string e = run_error(h2);
  EXPECT_NE(e.find("80x64"), std::string::npos) << e;
  EXPECT_NE(e.find("96x64"), std::string::npos) << e;
}

namespace {

// Stands in for a tracker: after each depth image, the window the next frame is searched in.
class FixedWindow : public Node {
 public:
  void declare(Spec& s) override {
    in_ = s.input<DepthImage>("depth", "depth");
    out_ = s.output<Window>("window", "search window");
  }
  void process(Context& ctx) override {
    Window w;
    w.box = cv::Rect2d(40, 30, 60, 50);
    ctx.send(out_, w);
  }
  Input<DepthImage> in_;
  Output<Window> out_;
};

}  // namespace

TETHER_PLUGIN(FixedWindow, "test_fixed_window")

TEST(StereoGraphs, WindowFedBackOnADelayedEdge) {
  write_pairs(0, 3, {160, 120});
  const std::string yaml =
      "nodes:\n"
      "  cam: {plugin: stereo_image_source, params: {left: '" +
      pair_path("left_%03d.png") + "', right: '" + pair_path("right_%03d.png") +
      "', fx: 400, baseline_m: 0.1}}\n"
      "  depth: {plugin: stereo_depth, params: {num_disparities: 16}}\n"
      "  track: {plugin: test_fixed_window}\n"
      "edges:\n"
      "  - cam.pair -> depth.pair\n"
      "  - depth.depth -> track.depth\n"
      "  - {from: track.window, to: depth.window, delayed: true}\n";
  auto h = Harness::graph(yaml);
  ASSERT_TRUE(h.run()) << h.error();
  const auto depths = h.outputs<DepthImage>("depth.depth");
  ASSERT_EQ(depths.size(), 3u);
  auto known = [](const cv::Mat& d) { return cv::countNonZero(d == d); };
  // The first frame has no window yet: all of it; then only the 60x50 window.
  EXPECT_GT(known(depths[0]->depth), 60 * 50 * 2);
  for (size_t i = 1; i < depths.size(); ++i) {
    EXPECT_LE(known(depths[i]->depth), 60 * 50) << i;
    EXPECT_GT(known(depths[i]->depth), 60 * 50 * 0.8) << i;
    EXPECT_NEAR(depths[i]->depth.at<float>(55, 70), 5.0, 0.2);
  }
}

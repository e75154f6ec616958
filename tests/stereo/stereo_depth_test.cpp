// stereo_depth and its library: depth from disparity by hand, the node on a synthetic plane,
// the bad-pixel rate on aloe against plain OpenCV SGBM, ROI depth against full-frame depth,
// reduced resolution, and bad input.
#include "stereo_depth.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <tether/testing.hpp>
#include <tether/types.hpp>

#include "disparity_truth.hpp"
#include "stereo_test_util.hpp"

using tether::testing::Harness;
using namespace tether;
using namespace stereo_test;

namespace {

cv::Mat run_node(Harness& h, const StereoPair& p, const Window* w, int64_t stamp,
                 DepthImage* depth_out = nullptr) {
  if (w) h.feed("window", *w, stamp);
  h.feed("pair", p, stamp);
  EXPECT_TRUE(h.run()) << h.error();
  auto d = h.outputs<Image>("disparity");
  auto z = h.outputs<DepthImage>("depth");
  EXPECT_EQ(d.size(), 1u);
  EXPECT_EQ(z.size(), 1u);
  if (depth_out && !z.empty()) *depth_out = *z.back();
  cv::Mat out = d.empty() ? cv::Mat() : d.back()->pixels;
  h.clear_outputs();
  return out;
}

// Pixels where a and b are the same float, or both NaN (cv::compare's CMP_NE is false for
// NaN != NaN, so NaN is found as "not equal to itself" with CMP_EQ).
double equal_fraction(const cv::Mat& a, const cv::Mat& b) {
  const int both_nan = cv::countNonZero(~(a == a) & ~(b == b));
  return (cv::countNonZero(a == b) + both_nan) / static_cast<double>(a.total());
}

// Pixels where a and b are both NaN, or both known and within 1 px.
double close_fraction(const cv::Mat& a, const cv::Mat& b) {
  int n = 0;
  for (int y = 0; y < a.rows; ++y)
    for (int x = 0; x < a.cols; ++x) {
      const float u = a.at<float>(y, x), v = b.at<float>(y, x);
      n += (std::isnan(u) && std::isnan(v)) || std::abs(u - v) <= 1.0f;
    }
  return n / static_cast<double>(a.total());
}

}  // namespace

TEST(StereoDepth, DepthIsFocalTimesBaselineOverDisparity) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cv::Mat d = (cv::Mat_<float>(1, 6) << 42, 7, 0, -3, nan, 84);
  // f = 700 px, B = 0.12 m: 84 / 42 = 2 m, 84 / 7 = 12 m, 84 / 84 = 1 m.
  cv::Mat z = stereo::disparity_to_depth(d, 700, 0.12);
  EXPECT_FLOAT_EQ(z.at<float>(0), 2.0f);
  EXPECT_FLOAT_EQ(z.at<float>(1), 12.0f);
  EXPECT_TRUE(std::isnan(z.at<float>(2)));  // d = 0: at infinity, unknown
  EXPECT_TRUE(std::isnan(z.at<float>(3)));  // d < 0
  EXPECT_TRUE(std::isnan(z.at<float>(4)));
  EXPECT_FLOAT_EQ(z.at<float>(5), 1.0f);
  // Limits: 12 m is beyond max_depth 10, 1 m nearer than min_depth 1.5.
  cv::Mat zl = stereo::disparity_to_depth(d, 700, 0.12, 1.5, 10);
  EXPECT_FLOAT_EQ(zl.at<float>(0), 2.0f);
  EXPECT_TRUE(std::isnan(zl.at<float>(1)));
  EXPECT_TRUE(std::isnan(zl.at<float>(5)));
}

TEST(StereoDepth, NodeGivesThePlanesDepthWithTheLeftCamera) {
  // d = 20 px, f = 500 px, B = 0.1 m: Z = 2.5 m.
  const StereoPair p = shifted_pair({320, 240}, 20, 500, 0.1);
  auto h = Harness::node("stereo_depth", {{"num_disparities", 32}});
  DepthImage depth;
  cv::Mat disp = run_node(h, p, nullptr, 1, &depth);
  ASSERT_EQ(depth.depth.size(), p.left.pixels.size());
  ASSERT_EQ(depth.depth.type(), CV_32F);
  EXPECT_EQ(depth.camera.fx, 500);
  EXPECT_EQ(depth.camera.width, 320);
  EXPECT_EQ(depth.camera.height, 240);
  const cv::Rect inner(40, 20, 240, 200);
  int good = 0;
  for (int y = inner.y; y < inner.br().y; ++y)
    for (int x = inner.x; x < inner.br().x; ++x) {
      good += std::abs(depth.depth.at<float>(y, x) - 2.5f) < 0.05f;
      if (disp.at<float>(y, x) > 0) {
        EXPECT_NEAR(500 * 0.1 / disp.at<float>(y, x), depth.depth.at<float>(y, x), 1e-4);
      }
    }
  EXPECT_GT(good, 0.98 * inner.area());
}

TEST(StereoDepth, BeatsDefaultSgbmOnAloe) {
  const StereoPair p = aloe_pair();
  ASSERT_FALSE(p.left.pixels.empty()) << "missing " << data("aloeL.jpg");
  const cv::Mat truth = stereo::load_disparity_truth(data("aloeGT.png"));
  ASSERT_EQ(truth.size(), p.left.pixels.size());  // the truth is at the pair's scale
  // 224 covers aloe's largest true disparity (211) for both matchers.
  cv::Mat d16, plain;
  cv::StereoSGBM::create(0, 224)->compute(p.left.pixels, p.right.pixels, d16);
  d16.convertTo(plain, CV_32F, 1.0 / 16);
  plain.setTo(std::numeric_limits<float>::quiet_NaN(), d16 < 0);
  auto h = Harness::node("stereo_depth", {{"num_disparities", 224}});
  const cv::Mat ours = run_node(h, p, nullptr, 1);
  const auto a = stereo::bad_pixels(ours, truth), b = stereo::bad_pixels(plain, truth);
  RecordProperty("bad_px_rate", std::to_string(a.rate()));
  RecordProperty("opencv_bad_px_rate", std::to_string(b.rate()));
  EXPECT_LT(a.rate(), b.rate());
  EXPECT_LT(a.rate(), 0.25);  // measured 0.196 (plain: 0.46)
}

class RoiDepth : public ::testing::TestWithParam<std::string> {};

TEST_P(RoiDepth, InsideTheRoiEqualsTheFullFrame) {
  const StereoPair p = aloe_pair(0.5);  // 641x555, disparities up to 106
  const std::string algorithm = GetParam();
  tether::testing::ParamMap params{{"num_disparities", 112}, {"algorithm", algorithm}};
  if (algorithm == "bm") params["block_size"] = 15;
  auto full_h = Harness::node("stereo_depth", params);
  const cv::Mat full = run_node(full_h, p, nullptr, 1);
  auto roi_h = Harness::node("stereo_depth", params);
  roi_h.connect("window");
  Window w;
  w.box = cv::Rect2d(240.5, 69.2, 160, 416);  // a person: 1/4 width, 3/4 height
  const cv::Mat roi = run_node(roi_h, p, &w, 1);
  const cv::Rect box(cv::Point(240, 69), cv::Point(401, 486));  // the box, rounded outwards
  // Outside the window nothing is computed.
  cv::Mat outside = roi.clone();
  outside(box).setTo(0);
  EXPECT_EQ(cv::countNonZero(outside == outside), box.area()) << "values outside the window";
  const double eq = equal_fraction(roi(box), full(box));
  RecordProperty("equal_fraction", std::to_string(eq));
  if (algorithm == "bm") {
    // Block matching is local: with num_disparities + margin columns it is exact.
    EXPECT_EQ(eq, 1.0);
  } else {
    // SGBM aggregates costs along paths that cross the whole image: paths starting at the
    // ROI's margin instead of the image border change a few pixels.
    EXPECT_GT(eq, 0.97);
    EXPECT_GT(close_fraction(roi(box), full(box)), 0.98);
  }
}

INSTANTIATE_TEST_SUITE_P(Algorithms, RoiDepth, ::testing::Values("sgbm", "bm"));

TEST(StereoDepth, FullFrameWindowAndNoWindowComputeEverything) {
  const StereoPair p = shifted_pair({160, 120}, 10, 500, 0.1);
  auto h = Harness::node("stereo_depth", {{"num_disparities", 16}});
  h.connect("window");
  const cv::Mat none = run_node(h, p, nullptr, 1);
  Window all;
  all.full_frame = true;
  const cv::Mat full = run_node(h, p, &all, 2);
  EXPECT_EQ(equal_fraction(none, full), 1.0);
  EXPECT_GT(cv::countNonZero(none == none), 0.8 * none.total());
  // Windows the node cannot use: outside the image, empty, NaN.
  int64_t stamp = 3;
  for (const cv::Rect2d box : {cv::Rect2d(500, 500, 40, 40), cv::Rect2d(10, 10, 0, 0),
                               cv::Rect2d(std::nan(""), 10, 20, 20)}) {
    Window w;
    w.box = box;
    EXPECT_EQ(equal_fraction(run_node(h, p, &w, stamp++), none), 1.0) << box;
  }
}

TEST(StereoDepth, HalfResolutionGivesFullSizeDepthInFullResolutionPixels) {
  const StereoPair p = aloe_pair(0.5);
  const cv::Mat truth = [] {
    cv::Mat t = stereo::load_disparity_truth(data("aloeGT.png"));
    cv::Mat s;
    cv::resize(t * 0.5, s, cv::Size(641, 555), 0, 0, cv::INTER_NEAREST);
    return s;
  }();
  auto h = Harness::node("stereo_depth", {{"num_disparities", 112}, {"scale", 0.5}});
  DepthImage depth;
  const cv::Mat disp = run_node(h, p, nullptr, 1, &depth);
  ASSERT_EQ(disp.size(), p.left.pixels.size());
  ASSERT_EQ(depth.depth.size(), p.left.pixels.size());
  // Rescaled: disparities near the truth's (aloe's 47..106 at this size), not half of them.
  const auto b = stereo::bad_pixels(disp, truth, 2.0);
  EXPECT_LT(b.rate(), 0.35);
}

TEST(StereoDepth, HalfResolutionInsideAWindow) {
  const StereoPair p = aloe_pair(0.5);
  tether::testing::ParamMap params{{"num_disparities", 112}, {"scale", 0.5}};
  auto full_h = Harness::node("stereo_depth", params);
  const cv::Mat full = run_node(full_h, p, nullptr, 1);
  auto roi_h = Harness::node("stereo_depth", params);
  roi_h.connect("window");
  Window w;
  w.box = cv::Rect2d(240, 70, 160, 416);
  const cv::Mat roi = run_node(roi_h, p, &w, 1);
  ASSERT_EQ(roi.size(), p.left.pixels.size());
  const cv::Rect box(240, 70, 160, 416);
  cv::Mat outside = roi.clone();
  outside(box).setTo(0);
  EXPECT_EQ(cv::countNonZero(outside == outside), box.area()) << "values outside the window";
  EXPECT_GT(close_fraction(roi(box), full(box)), 0.95);
}

TEST(StereoDepth, ImagesNarrowerThanTheSearchRangeGiveNoDepthNotACrash) {
  // OpenCV 4.6's SGBM aborts the process on such images; the node must not call it.
  const StereoPair p = shifted_pair({64, 48}, 4, 500, 0.1);
  for (const char* mode : {"sgbm_3way", "sgbm", "hh", "hh4"}) {
    auto h = Harness::node("stereo_depth",
                           {{"num_disparities", 128}, {"pad_left", false}, {"mode", mode}});
    const cv::Mat d = run_node(h, p, nullptr, 1);
    EXPECT_EQ(cv::countNonZero(d == d), 0) << mode;
  }
  auto h = Harness::node("stereo_depth",
                         {{"num_disparities", 128}, {"algorithm", "bm"}, {"pad_left", false}});
  EXPECT_EQ(cv::countNonZero(run_node(h, p, nullptr, 1) == run_node(h, p, nullptr, 2)), 0);
}

TEST(StereoDepth, RandomSettingsSizesAndWindowsNeverCrash) {
  // Seeded: sizes down to 1 px, negative disparities, windows across the border, both
  // matchers and every SGBM mode, padding and half resolution. Each gives a full-size map.
  cv::RNG rng(20261217);
  const char* modes[] = {"sgbm_3way", "sgbm", "hh", "hh4"};
  for (int i = 0; i < 600; ++i) {
    const int w = rng.uniform(1, 200), h = rng.uniform(1, 50);
    cv::Mat l(h, w, CV_8UC3), r(h, w, CV_8UC3);
    rng.fill(l, cv::RNG::UNIFORM, 0, 255);
    rng.fill(r, cv::RNG::UNIFORM, 0, 255);
    stereo::DisparitySettings s;
    const bool bm = rng.uniform(0, 4) == 0;
    s.algorithm = bm ? "bm" : "sgbm";
    s.mode = modes[rng.uniform(0, 4)];
    s.block_size = bm ? 5 + 2 * rng.uniform(0, 8) : 1 + 2 * rng.uniform(0, 6);
    s.num_disparities = 16 * rng.uniform(1, 6);
    s.min_disparity = rng.uniform(-20, 20);
    s.pad_left = rng.uniform(0, 2) == 1;
    s.roi_margin = rng.uniform(0, 20);
    s.scale = rng.uniform(0, 3) == 0 ? 0.5 : 1.0;
    cv::Rect roi;
    if (rng.uniform(0, 2))
      roi = cv::Rect(rng.uniform(-10, w + 10), rng.uniform(-10, h + 10), rng.uniform(0, 50),
                     rng.uniform(0, 30));
    const stereo::DisparityEstimator e(s);
    cv::Mat d;
    ASSERT_NO_THROW(d = e.compute(l, r, roi)) << i << ": " << w << "x" << h << " " << s.algorithm
                                              << " " << s.mode << " nd " << s.num_disparities;
    ASSERT_EQ(d.size(), l.size());
  }
}

TEST(StereoDepth, BadInputIsAClearError) {
  // Unknown algorithm: refused like a graph file, with the name.
  try {
    Harness::node("stereo_depth", {{"algorithm", "census"}});
    FAIL() << "accepted algorithm census";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("census"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("algorithm"), std::string::npos) << e.what();
  }
  {
    auto h = Harness::node("stereo_depth", {{"num_disparities", 40}});
    EXPECT_FALSE(h.run());
    EXPECT_NE(h.error().find("num_disparities"), std::string::npos) << h.error();
    EXPECT_NE(h.error().find("40"), std::string::npos) << h.error();
  }
  {
    auto h = Harness::node("stereo_depth", {{"block_size", 4}});
    EXPECT_FALSE(h.run());
    EXPECT_NE(h.error().find("block_size"), std::string::npos) << h.error();
  }
  StereoPair p = shifted_pair({160, 120}, 10, 500, 0.1);
  {
    StereoPair q = p;
    cv::resize(q.right.pixels, q.right.pixels, {150, 120});
    auto h = Harness::node("stereo_depth", {{"num_disparities", 16}});
    h.feed("pair", q, 1);
    EXPECT_FALSE(h.run());
    EXPECT_NE(h.error().find("150x120"), std::string::npos) << h.error();
    EXPECT_NE(h.error().find("node"), std::string::npos) << h.error();
  }
  {
    StereoPair q = p;
    q.left.pixels = cv::Mat();
    auto h = Harness::node("stereo_depth", {{"num_disparities", 16}});
    h.feed("pair", q, 1);
    EXPECT_FALSE(h.run());
    EXPECT_NE(h.error().find("empty left"), std::string::npos) << h.error();
  }
  {
    StereoPair q = p;
    q.baseline_m = 0;
    auto h = Harness::node("stereo_depth", {{"num_disparities", 16}});
    h.feed("pair", q, 1);
    EXPECT_FALSE(h.run());
    EXPECT_NE(h.error().find("baseline"), std::string::npos) << h.error();
  }
}

// The CNN tracker on generated frames (a textured person-like blob walking over clutter), and
// the cnn_tracker node's answers to bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <tether/testing.hpp>
#include <tether/types.hpp>

#include "cnn_tracker.hpp"
#include "synthetic_frames.hpp"

using namespace tether::cnn;
using tether::testing::Harness;

static double centre_error(const cv::Rect2d& a, const cv::Rect2d& b) {
  return std::hypot(a.x + a.width / 2 - b.x - b.width / 2, a.y + a.height / 2 - b.y - b.height / 2);
}

TEST(CnnTracker, KeepsAMovingTargetAndRefindsItAfterAShortOcclusion) {
  SyntheticScene scene;
  TrackerConfig c;
  CnnTracker t(c);
  t.init(scene.frame(0), cv::Mat(), scene.box(0), 0);
  const double dt = 1.0 / 30;
  // Frames 40-48 (0.3 s) hidden behind a grey bar; the person keeps walking.
  int lost_while_hidden = 0, unsure = 0;
  for (int i = 1; i < 80; ++i) {
    const bool hidden = i >= 40 && i < 49;
    const TrackResult r = t.track(scene.frame(i, hidden), cv::Mat(), i * dt);
    if (hidden) {
      lost_while_hidden += !r.present;
      continue;
    }
    if (i >= 49 && i < 52) continue;  // a few frames to come back
    // Right where it is, and sure of it on nearly every frame (the response dips below 0.5
    // on a few frames before the first rounds of training are in).
    unsure += !r.present;
    EXPECT_LT(centre_error(r.box, scene.box(i)), 8) << "frame " << i;
  }
  EXPECT_LE(unsure, 4);
  EXPECT_GE(lost_while_hidden, 5);  // it says when it does not see the person
  EXPECT_GT(t.updates(), 50);
}

TEST(CnnTracker, MissingModeScansTheWholeFrameAndRefinds) {
  SyntheticScene scene;
  TrackerConfig c;
  CnnTracker t(c);
  t.init(scene.frame(0), cv::Mat(), scene.box(0), 0);
  const double dt = 1.0 / 30;
  for (int i = 1; i < 20; ++i) t.track(scene.frame(i), cv::Mat(), i * dt);
  // Hidden for 1 s (30 frames, 90 px of walking): past 0.5 s the search is the whole frame.
  TrackResult r;
  for (int i = 20; i < 50; ++i) r = t.track(scene.frame(i, true), cv::Mat(), i * dt);
  EXPECT_TRUE(r.missing_mode);
  EXPECT_FALSE(r.present);
  EXPECT_GE(r.next_search.width, scene.size.width);
  bool found = false;
  for (int i = 50; i < 56 && !found; ++i) {
    r = t.track(scene.frame(i), cv::Mat(), i * dt);
    found = r.present && centre_error(r.box, scene.box(i)) < 8;
  }
  EXPECT_TRUE(found);
  EXPECT_FALSE(r.missing_mode);
}

TEST(CnnTracker, DepthGateKeepsItOnThePersonAtItsDepth) {
  // A look-alike at 4 m crosses the person at 2 m; the rgbd tracker must stay on the near one.
  SyntheticScene scene;
  TrackerConfig c;
  c.net.kind = ModelKind::Rgbd;
  CnnTracker t(c);
  auto frame = [&](int i, cv::Mat& depth) {
    cv::Mat f = scene.frame(i);
    depth = scene.depth(i, 2.0);
    // The twin: the same blob mirrored in x, at 4 m.
    SyntheticScene twin = scene;
    const cv::Rect2d b = scene.box(i);
    const cv::Rect2d tb(scene.size.width - b.x - b.width, b.y, b.width, b.height);
    const cv::Rect rb = cv::Rect(tb) & cv::Rect(0, 0, f.cols, f.rows);
    const cv::Rect sb = cv::Rect(b) & cv::Rect(0, 0, f.cols, f.rows);
    if (rb.area() > 0 && rb.size() == sb.size()) {
      f(sb).clone().copyTo(f(rb));
      depth(rb).setTo(4.0f);
    }
    return f;
  };
  cv::Mat d;
  cv::Mat f0 = frame(0, d);
  t.init(f0, d, scene.box(0), 0);
  int gated = 0;
  for (int i = 1; i < 100; ++i) {
    cv::Mat f = frame(i, d);
    const TrackResult r = t.track(f, d, i / 30.0);
    gated += r.gated;
    EXPECT_LT(centre_error(r.box, scene.box(i)), 10) << "frame " << i;
    if (r.present) {
      EXPECT_NEAR(r.depth_m, 2.0, 1e-6);
    }
  }
  EXPECT_GT(gated, 0);
}

TEST(CnnTracker, BadInputIsAClearError) {
  TrackerConfig c;
  CnnTracker t(c);
  SyntheticScene scene;
  EXPECT_THROW(t.init(cv::Mat(), cv::Mat(), {0, 0, 10, 10}, 0), std::invalid_argument);
  try {
    t.init(scene.frame(0), cv::Mat(), {1000, 900, 20, 40}, 0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("[1000, 900, 20, 40]"), std::string::npos) << e.what();
  }
  try {
    t.init(scene.frame(0), cv::Mat(120, 160, CV_32F, cv::Scalar(1)), scene.box(0), 0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("depth is 160x120 but the image is 320x240"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(parse_model("cnn9"), std::invalid_argument);
}

// --- the node ---

static tether::Image image_of(const cv::Mat& m) {
  tether::Image img;
  img.pixels = m;
  return img;
}

TEST(CnnTrackerNode, UnknownModelNamesNodeAndValue) {
  try {
    Harness::node("cnn_tracker", {{"model", "resnet"}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("node 'node'"), std::string::npos) << m;
    EXPECT_NE(m.find("model"), std::string::npos) << m;
    EXPECT_NE(m.find("resnet"), std::string::npos) << m;
  }
}

TEST(CnnTrackerNode, DepthOfAnotherSizeNamesNodeAndSizes) {
  SyntheticScene scene;
  auto h = Harness::node("cnn_tracker", {{"model", "rgbd"}});
  tether::DepthImage d;
  d.depth = cv::Mat(120, 160, CV_32F, cv::Scalar(2));
  h.feed("depth", d, 1);
  h.feed("image", image_of(scene.frame(0)), 1);
  EXPECT_FALSE(h.run());
  EXPECT_NE(h.error().find("node"), std::string::npos) << h.error();
  EXPECT_NE(h.error().find("depth is 160x120 but the image is 320x240"), std::string::npos) << h.error();
}

TEST(CnnTrackerNode, EmptyFrameAndBoxOutsideTheImage) {
  {
    auto h = Harness::node("cnn_tracker");
    h.feed("image", image_of(cv::Mat()), 1);
    EXPECT_FALSE(h.run());
    EXPECT_NE(h.error().find("empty"), std::string::npos) << h.error();
  }
  {
    auto h = Harness::node("cnn_tracker", {{"init_box", std::vector<double>{500, 400, 20, 40}}});
    h.feed("image", image_of(SyntheticScene{}.frame(0)), 1);
    EXPECT_FALSE(h.run());
    EXPECT_NE(h.error().find("[500, 400, 20, 40]"), std::string::npos) << h.error();
    EXPECT_NE(h.error().find("320x240"), std::string::npos) << h.error();
  }
}

TEST(CnnTrackerNode, TracksAndSendsTargetAndWindow) {
  SyntheticScene scene;
  const cv::Rect2d b = scene.box(0);
  auto h = Harness::node("cnn_tracker", {{"init_box", std::vector<double>{b.x, b.y, b.width, b.height}}});
  for (int i = 0; i < 20; ++i) h.feed("image", image_of(scene.frame(i)), i * 33'333'333LL);
  ASSERT_TRUE(h.run()) << h.error();
  auto targets = h.outputs<tether::Target>("target");
  auto windows = h.outputs<tether::Window>("window");
  ASSERT_EQ(targets.size(), 20u);
  ASSERT_EQ(windows.size(), 20u);
  EXPECT_TRUE(targets.back()->present);
  EXPECT_LT(centre_error(targets.back()->box, scene.box(19)), 8);
  EXPECT_FALSE(windows.back()->full_frame);
  EXPECT_TRUE(windows.back()->box.contains(targets.back()->center));
}

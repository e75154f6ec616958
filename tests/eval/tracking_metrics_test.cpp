// OTB precision / success scores against boxes worked out by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "opencv_baseline.hpp"
#include "tracking_metrics.hpp"

using namespace tether::eval;

TEST(TrackingMetrics, CentreErrorAndOverlap) {
  const cv::Rect2d a(0, 0, 10, 10);
  EXPECT_DOUBLE_EQ(center_error(a, {5, 0, 10, 10}), 5);
  EXPECT_DOUBLE_EQ(center_error(a, {30, 40, 10, 10}), 50);
  EXPECT_DOUBLE_EQ(iou(a, a), 1);
  EXPECT_DOUBLE_EQ(iou(a, {5, 0, 10, 10}), 50.0 / 150);
  EXPECT_DOUBLE_EQ(iou(a, {0, 0, 10, 20}), 0.5);
  EXPECT_DOUBLE_EQ(iou(a, {20, 20, 5, 5}), 0);
  EXPECT_DOUBLE_EQ(iou(a, {}), 0);
  EXPECT_TRUE(std::isinf(center_error(a, {})));
}

TEST(TrackingMetrics, ThresholdsAreOtbs) {
  ASSERT_EQ(precision_thresholds().size(), 51u);
  EXPECT_EQ(precision_thresholds().back(), 50);
  ASSERT_EQ(success_thresholds().size(), 21u);
  EXPECT_NEAR(success_thresholds()[1], 0.05, 1e-12);
  EXPECT_NEAR(success_thresholds().back(), 1.0, 1e-12);
}

TEST(TrackingMetrics, ScoresByHand) {
  const cv::Rect2d g(0, 0, 10, 10);
  std::vector<cv::Rect2d> truth{g, g, g, g, {}, g};
  std::vector<bool> has{true, true, true, true, false, true};
  std::vector<TrackedFrame> t{{true, g},                  // error 0,  IoU 1
                              {true, {5, 0, 10, 10}},     // error 5,  IoU 1/3
                              {false, g},                 // lost: error inf, IoU 0
                              {true, {0, 0, 10, 20}},     // error 5,  IoU 1/2
                              {false, {}},                // no truth: not scored, but lost
                              {true, {30, 40, 10, 10}}};  // error 50, IoU 0
  const Scores s = score(t, truth, has);
  EXPECT_EQ(s.frames_scored, 5);
  EXPECT_EQ(s.frames_lost, 2);
  EXPECT_DOUBLE_EQ(s.precision_20, 3.0 / 5);
  EXPECT_DOUBLE_EQ(s.precision_50, 4.0 / 5);  // the threshold is inclusive
  EXPECT_DOUBLE_EQ(s.precision[4], 1.0 / 5);  // only the exact box is within 4 px
  EXPECT_DOUBLE_EQ(s.precision[5], 3.0 / 5);
  // Success (IoU > t): t = 0..0.30: 3/5 (7 thresholds); 0.35..0.45: 2/5 (3); 0.5..0.95: 1/5
  // (10); 1.0: 0. AUC = (7*0.6 + 3*0.4 + 10*0.2) / 21.
  EXPECT_DOUBLE_EQ(s.success[0], 0.6);
  EXPECT_DOUBLE_EQ(s.success[7], 0.4);
  EXPECT_DOUBLE_EQ(s.success[10], 0.2);
  EXPECT_DOUBLE_EQ(s.success[20], 0.0);
  EXPECT_NEAR(s.success_auc, (7 * 0.6 + 3 * 0.4 + 10 * 0.2) / 21, 1e-12);
}

TEST(TrackingMetrics, SizeMismatchIsAnError) {
  EXPECT_THROW(score({{true, {}}}, {}, {}), std::invalid_argument);
}

TEST(BaselineTrackers, AllNamesConstructAndUnknownOnesAreRefused) {
  for (const auto& n : baseline_names()) EXPECT_TRUE(make_baseline(n)) << n;
  try {
    make_baseline("siamrpn");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("kcf, csrt"), std::string::npos);
  }
}

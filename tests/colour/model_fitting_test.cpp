// Fitting face and shirt models from outlined pixels and from a person box.
#include <gtest/gtest.h>

#include "model_fitting.hpp"
#include "synthetic_scene.hpp"

using namespace tether::colour;

namespace {
Eigen::Vector2d rg(const cv::Scalar& bgr) {
  const double s = bgr[0] + bgr[1] + bgr[2];
  return {bgr[2] / s, bgr[1] / s};
}
}  // namespace

TEST(ModelFitting, AccumulatesOnlyMaskedChromaticPixels) {
  cv::Mat img(10, 10, CV_8UC3, cv::Scalar(40, 80, 160));
  img(cv::Rect(0, 0, 5, 10)).setTo(cv::Scalar(100, 100, 100));  // grey: achromatic
  const RgLut lut;
  RgStatistics st;
  EXPECT_EQ(accumulate_rg(img, cv::Mat(), cv::Rect(6, 0, 4, 10), lut, st), 40);
  EXPECT_NEAR(st.model().mu(0), 160.0 / 280, 1e-9);
  RgStatistics grey;
  EXPECT_EQ(accumulate_rg(img, cv::Mat(), cv::Rect(0, 0, 4, 10), lut, grey), 0);
  cv::Mat mask(10, 10, CV_8UC1, cv::Scalar(0));
  mask.at<uint8_t>(3, 8) = 255;
  RgStatistics one;
  EXPECT_EQ(accumulate_rg(img, mask, cv::Rect(0, 0, 10, 10), lut, one), 1);
}

TEST(ModelFitting, FitsHeadAndTorsoOfABox) {
  const ttest::SceneColours c;
  const cv::Point2d head(80, 40);
  const cv::Mat img = ttest::person_frame({160, 120}, head, 6, c);
  const ColourModelPair p = fit_models_from_box(img, ttest::person_box(head, 6));
  EXPECT_NEAR(p.face.mu(0), rg(c.skin)(0), 0.01);
  EXPECT_NEAR(p.face.mu(1), rg(c.skin)(1), 0.01);
  EXPECT_NEAR(p.shirt.mu(0), rg(c.shirt)(0), 0.01);
  EXPECT_NEAR(p.shirt.mu(1), rg(c.shirt)(1), 0.01);
  EXPECT_GT(p.reference_face_area, 10);
  EXPECT_GT(p.reference_shirt_area, p.reference_face_area);
  EXPECT_GT(p.face_threshold, 0);
  EXPECT_LT(p.face_threshold, 1);
  EXPECT_GT(p.scene_intensity, 1);
  EXPECT_TRUE(p.face.valid());
  EXPECT_TRUE(p.shirt.valid());
}

TEST(ModelFitting, BadInput) {
  const cv::Mat img = ttest::person_frame({160, 120}, {80, 40}, 6);
  EXPECT_THROW(fit_models_from_box(img, cv::Rect2d(500, 500, 10, 10)), std::invalid_argument);
  EXPECT_THROW(fit_models_from_box(img, cv::Rect2d(10, 10, 0, 10)), std::invalid_argument);
  EXPECT_THROW(fit_models_from_box(cv::Mat(), cv::Rect2d(0, 0, 5, 5)), std::invalid_argument);
  cv::Mat grey(120, 160, CV_8UC1, cv::Scalar(90));
  EXPECT_THROW(fit_models_from_box(grey, cv::Rect2d(60, 30, 24, 42)), std::invalid_argument);
  cv::Mat achromatic(120, 160, CV_8UC3, cv::Scalar(100, 100, 100));
  try {
    fit_models_from_box(achromatic, cv::Rect2d(60, 30, 24, 42));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("chromatic"), std::string::npos) << e.what();
  }
}

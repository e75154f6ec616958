// 3x3 closing and dilation, and dilating face and shirt candidates until they touch.
#include <gtest/gtest.h>

#include "dilate_until_touch.hpp"
#include "morphology.hpp"

using namespace tether::colour;

namespace {
cv::Mat mask(int rows, int cols, std::initializer_list<cv::Rect> rects) {
  cv::Mat m(rows, cols, CV_8UC1, cv::Scalar(0));
  for (const auto& r : rects) m(r).setTo(255);
  return m;
}
}  // namespace

TEST(Morphology, DilationGrowsByOnePixel) {
  cv::Mat m = mask(9, 9, {{3, 3, 3, 3}}), out, scratch;
  dilate3x3(m, out, scratch);
  EXPECT_EQ(cv::countNonZero(out), 25);
  EXPECT_EQ(out.at<uint8_t>(2, 2), 255);
  EXPECT_EQ(out.at<uint8_t>(1, 1), 0);
  dilate3x3(out, out, scratch);  // in place
  EXPECT_EQ(cv::countNonZero(out), 49);
}

TEST(Morphology, ErosionShrinksButKeepsTheBorder) {
  cv::Mat m = mask(6, 6, {{0, 0, 4, 4}}), out, scratch;
  erode3x3(m, out, scratch);
  // Outside the image counts as foreground: the corner block loses only its inner edge.
  EXPECT_EQ(cv::countNonZero(out), 9);
  EXPECT_EQ(out.at<uint8_t>(0, 0), 255);
  EXPECT_EQ(out.at<uint8_t>(3, 3), 0);
}

TEST(Morphology, ClosingFillsAHoleAndKeepsTheShape) {
  cv::Mat m = mask(10, 10, {{2, 2, 6, 6}}), out, scratch;
  m.at<uint8_t>(4, 4) = 0;
  close3x3(m, out, scratch);
  EXPECT_EQ(out.at<uint8_t>(4, 4), 255);
  EXPECT_EQ(cv::countNonZero(out), 36);
  EXPECT_EQ(out.at<uint8_t>(1, 1), 0);
}

TEST(Morphology, Overlap) {
  cv::Mat a = mask(5, 20, {{0, 0, 3, 5}}), b = mask(5, 20, {{3, 0, 3, 5}});
  EXPECT_FALSE(masks_overlap(a, b));
  b.at<uint8_t>(4, 2) = 255;
  EXPECT_TRUE(masks_overlap(a, b));
  cv::Mat c = mask(5, 20, {{17, 4, 1, 1}}), d = mask(5, 20, {{17, 4, 1, 1}});
  EXPECT_TRUE(masks_overlap(c, d));  // in the tail after the 8-byte words
}

TEST(DilateUntilTouch, CountsTheRoundsAcrossAGap) {
  // Face columns 2-4, shirt columns 8-10: a gap of 3 columns closes after 2 rounds.
  cv::Mat face = mask(12, 14, {{2, 2, 3, 3}}), shirt = mask(12, 14, {{8, 2, 3, 3}}), scratch;
  EXPECT_EQ(dilate_until_touch(face, shirt, 4, scratch), 2);
  EXPECT_TRUE(masks_overlap(face, shirt));
}

TEST(DilateUntilTouch, AlreadyTouchingAndBounded) {
  cv::Mat face = mask(12, 14, {{2, 2, 3, 3}}), shirt = mask(12, 14, {{4, 4, 3, 3}}), scratch;
  EXPECT_EQ(dilate_until_touch(face, shirt, 4, scratch), 0);
  cv::Mat f2 = mask(12, 30, {{1, 1, 2, 2}}), s2 = mask(12, 30, {{25, 1, 2, 2}});
  EXPECT_EQ(dilate_until_touch(f2, s2, 3, scratch), -1);
}

// 8-connected components with glue-table merging, areas, centres and boxes.
#include <gtest/gtest.h>

#include "connected_components.hpp"

using namespace tether::colour;

namespace {
cv::Mat from_rows(const std::vector<std::string>& rows) {
  cv::Mat m(static_cast<int>(rows.size()), static_cast<int>(rows[0].size()), CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x) m.at<uint8_t>(y, x) = rows[y][x] == '#' ? 255 : 0;
  return m;
}
}  // namespace

TEST(ConnectedComponents, DiagonalNeighboursJoin) {
  ConnectedComponents cc;
  cc.label(from_rows({"#...", ".#..", "..#.", "...."}));
  ASSERT_EQ(cc.components().size(), 1u);
  EXPECT_EQ(cc.components()[0].area, 3);
  EXPECT_DOUBLE_EQ(cc.components()[0].cx, 1);
  EXPECT_DOUBLE_EQ(cc.components()[0].cy, 1);
}

TEST(ConnectedComponents, UShapeIsMergedThroughTheGlueTable) {
  ConnectedComponents cc;
  // Two arms get different provisional labels; the bottom row glues them.
  cc.label(from_rows({"#...#.##", "#...#.##", "#####...", "........", "..##...."}));
  ASSERT_EQ(cc.components().size(), 3u);
  const auto& u = cc.components()[0];
  EXPECT_EQ(u.area, 9);
  EXPECT_EQ(u.box, cv::Rect(0, 0, 5, 3));
  EXPECT_DOUBLE_EQ(u.cx, (0 + 4 + 0 + 4 + 0 + 1 + 2 + 3 + 4) / 9.0);
  EXPECT_DOUBLE_EQ(u.cy, (0 + 0 + 1 + 1 + 2 * 5) / 9.0);
  EXPECT_EQ(cc.components()[1].area, 4);
  EXPECT_EQ(cc.components()[2].area, 2);
  EXPECT_DOUBLE_EQ(cc.components()[2].cy, 4);
}

TEST(ConnectedComponents, SpiralNeedsRepeatedMerging) {
  ConnectedComponents cc;
  cc.label(from_rows({"#.#.#.#", "#.#.#.#", "#######"}));
  ASSERT_EQ(cc.components().size(), 1u);
  EXPECT_EQ(cc.components()[0].area, 15);
  const cv::Mat labels = cc.label_image({7, 3});
  EXPECT_EQ(labels.at<int>(0, 6), 1);
  EXPECT_EQ(labels.at<int>(0, 1), 0);
}

TEST(ConnectedComponents, OffsetAndMeasureOnASubmask) {
  ConnectedComponents cc;
  const cv::Mat dilated = from_rows({"......", ".####.", ".####.", "......"});
  cc.label(dilated, {100, 50});
  ASSERT_EQ(cc.components().size(), 1u);
  EXPECT_EQ(cc.components()[0].box, cv::Rect(101, 51, 4, 2));
  // Only two pixels of the closed mask lie inside: area and centre follow them.
  cc.measure(from_rows({"......", ".#....", "....#.", "......"}));
  EXPECT_EQ(cc.components()[0].area, 2);
  EXPECT_DOUBLE_EQ(cc.components()[0].cx, 100 + 2.5);
  EXPECT_DOUBLE_EQ(cc.components()[0].cy, 50 + 1.5);
  EXPECT_EQ(cc.components()[0].box, cv::Rect(101, 51, 4, 2));
}

TEST(ConnectedComponents, EmptyAndFullMasks) {
  ConnectedComponents cc;
  cc.label(cv::Mat(5, 37, CV_8UC1, cv::Scalar(0)));
  EXPECT_TRUE(cc.components().empty());
  cc.label(cv::Mat(5, 37, CV_8UC1, cv::Scalar(255)));
  ASSERT_EQ(cc.components().size(), 1u);
  EXPECT_EQ(cc.components()[0].area, 5 * 37);
  EXPECT_THROW(cc.label(cv::Mat(3, 3, CV_8UC3)), std::invalid_argument);
}

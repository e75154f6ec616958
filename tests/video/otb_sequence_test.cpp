// The OTB loader: the three ground-truth separators, frame order, absent boxes and bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "otb_sequence.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;
using tether::video::OtbSequence;

namespace {

// A sequence of `n` small images with `gt` as its groundtruth_rect.txt.
fs::path make_sequence(const std::string& name, int n, const std::string& gt) {
  fs::path dir = tether_test::scratch_dir() / ("otb_" + name);
  fs::create_directories(dir / "img");
  for (int i = 1; i <= n; ++i) {
    cv::Mat img(12, 16, CV_8UC3, cv::Scalar(10 * i, 20, 30));
    char file[32];
    std::snprintf(file, sizeof file, "%04d.jpg", i);
    cv::imwrite((dir / "img" / file).string(), img);
  }
  if (!gt.empty()) std::ofstream(dir / "groundtruth_rect.txt") << gt;
  return dir;
}

}  // namespace

TEST(OtbSequence, ReadsCommaSeparatedBoxes) {
  auto dir = make_sequence("comma", 3, "1,2,3,4\n5,6,7,8\n9.5,10,11,12\n");
  const OtbSequence s = OtbSequence::load(dir.string());
  ASSERT_EQ(s.size(), 3u);
  ASSERT_EQ(s.truth.size(), 3u);
  EXPECT_EQ(s.truth[2], cv::Rect2d(9.5, 10, 11, 12));
  EXPECT_TRUE(s.has_truth(0));
  EXPECT_EQ(fs::path(s.frames[1]).filename(), "0002.jpg");
}

TEST(OtbSequence, ReadsTabSeparatedBoxes) {
  auto dir = make_sequence("tab", 2, "1\t2\t3\t4\r\n5\t6\t7\t8\r\n");
  const OtbSequence s = OtbSequence::load(dir.string());
  ASSERT_EQ(s.truth.size(), 2u);
  EXPECT_EQ(s.truth[1], cv::Rect2d(5, 6, 7, 8));
}

TEST(OtbSequence, ReadsSpaceSeparatedBoxes) {
  auto dir = make_sequence("space", 2, "1 2  3 4\n 5 6 7 8 \n\n");
  const OtbSequence s = OtbSequence::load(dir.string());
  ASSERT_EQ(s.truth.size(), 2u);
  EXPECT_EQ(s.truth[0], cv::Rect2d(1, 2, 3, 4));
  EXPECT_EQ(s.truth[1], cv::Rect2d(5, 6, 7, 8));
}

TEST(OtbSequence, NanAndZeroBoxesHaveNoTruth) {
  auto dir = make_sequence("nan", 3, "1,2,3,4\nNaN,NaN,NaN,NaN\n0,0,0,0\n");
  const OtbSequence s = OtbSequence::load(dir.string());
  EXPECT_TRUE(s.has_truth(0));
  EXPECT_FALSE(s.has_truth(1));
  EXPECT_FALSE(s.has_truth(2));
  EXPECT_FALSE(s.has_truth(3));
}

TEST(OtbSequence, ReadsFramesInOrderAsBgr) {
  auto dir = make_sequence("frames", 3, "");
  const OtbSequence s = OtbSequence::load(dir.string());
  EXPECT_TRUE(s.truth.empty());
  const cv::Mat f = s.read_frame(2);
  ASSERT_EQ(f.type(), CV_8UC3);
  EXPECT_NEAR(f.at<cv::Vec3b>(5, 5)[0], 30, 3);
}

TEST(OtbSequence, MalformedGroundTruthNamesFileAndLine) {
  auto dir = make_sequence("bad", 3, "1,2,3,4\n5,6,seven,8\n");
  try {
    OtbSequence::load(dir.string());
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("groundtruth_rect.txt:2"), std::string::npos) << msg;
    EXPECT_NE(msg.find("5,6,seven,8"), std::string::npos) << msg;
  }
  auto three = make_sequence("three", 2, "1,2,3\n");
  EXPECT_THROW(OtbSequence::load(three.string()), std::runtime_error);
  auto negative = make_sequence("negative", 2, "1,2,-3,4\n");
  EXPECT_THROW(OtbSequence::load(negative.string()), std::runtime_error);
}

TEST(OtbSequence, MoreBoxesThanFramesIsAnError) {
  auto dir = make_sequence("extra", 1, "1,2,3,4\n5,6,7,8\n");
  EXPECT_THROW(OtbSequence::load(dir.string()), std::runtime_error);
}

TEST(OtbSequence, MissingFolderOrImagesIsAnError) {
  EXPECT_THROW(OtbSequence::load("/nonexistent/sequence"), std::runtime_error);
  auto dir = make_sequence("empty", 0, "");
  try {
    OtbSequence::load(dir.string());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no .jpg"), std::string::npos) << e.what();
  }
}

TEST(OtbSequence, UnreadableImageNamesTheFile) {
  auto dir = make_sequence("unreadable", 2, "1,2,3,4\n1,2,3,4\n");
  std::ofstream(dir / "img" / "0002.jpg") << "not a jpeg";
  const OtbSequence s = OtbSequence::load(dir.string());
  try {
    s.read_frame(1);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("0002.jpg"), std::string::npos) << e.what();
  }
}

TEST(OtbSequence, LoadsTheCrossingSequence) {
  const OtbSequence s = OtbSequence::load(TETHER_SHARED_DATA "/otb/Crossing");
  EXPECT_EQ(s.size(), 120u);
  EXPECT_EQ(s.truth.size(), 120u);
  EXPECT_EQ(s.truth[0], cv::Rect2d(205, 151, 17, 50));
  EXPECT_EQ(s.read_frame(0).size(), cv::Size(360, 240));
}

// The OTB loader: OTB's 1-based boxes read as 0-based pixels, the three ground-truth
// separators, frame order, absent boxes and bad input.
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
  EXPECT_EQ(s.truth[2], cv::Rect2d(8.5, 9, 11, 12));  // 9.5,10 in OTB's 1-based pixels
  EXPECT_TRUE(s.has_truth(0));
  EXPECT_EQ(fs::path(s.frames[1]).filename(), "0002.jpg");
}

TEST(OtbSequence, ReadsTabSeparatedBoxes) {
  auto dir = make_sequence("tab", 2, "1\t2\t3\t4\r\n5\t6\t7\t8\r\n");
  const OtbSequence s = OtbSequence::load(dir.string());
  ASSERT_EQ(s.truth.size(), 2u);
  EXPECT_EQ(s.truth[1], cv::Rect2d(4, 5, 7, 8));
}

TEST(OtbSequence, ReadsSpaceSeparatedBoxes) {
  auto dir = make_sequence("space", 2, "1 2  3 4\n 5 6 7 8 \n\n");
  const OtbSequence s = OtbSequence::load(dir.string());
  ASSERT_EQ(s.truth.size(), 2u);
  EXPECT_EQ(s.truth[0], cv::Rect2d(0, 1, 3, 4));
  EXPECT_EQ(s.truth[1], cv::Rect2d(4, 5, 7, 8));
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
  EXPECT_EQ(s.truth[0], cv::Rect2d(204, 150, 17, 50));  // the file's 205,151 from 1
  EXPECT_EQ(s.read_frame(0).size(), cv::Size(360, 240));
  EXPECT_EQ(s.name(), "Crossing");
}

TEST(OtbSequence, OneBasedBoxesIndexTheImageFromZero) {
  // A white 10x10 square on black at columns 10..19, rows 5..14 (0-based). OTB's MATLAB
  // convention numbers pixels from 1, so its box is written 11,6,10,10.
  const fs::path dir = tether_test::scratch_dir() / "otb_one_based";
  fs::create_directories(dir / "img");
  cv::Mat img(30, 40, CV_8UC3, cv::Scalar(0, 0, 0));
  img(cv::Rect(10, 5, 10, 10)).setTo(cv::Scalar(255, 255, 255));
  cv::imwrite((dir / "img" / "0001.png").string(), img);
  std::ofstream(dir / "groundtruth_rect.txt") << "11,6,10,10\n";
  const OtbSequence s = OtbSequence::load(dir.string());
  ASSERT_EQ(s.truth.size(), 1u);
  EXPECT_EQ(s.truth[0], cv::Rect2d(10, 5, 10, 10));
  // The box covers the square exactly: all white inside, black one pixel left of and above it.
  const cv::Mat f = s.read_frame(0);
  const cv::Rect r(s.truth[0]);
  EXPECT_EQ(cv::countNonZero(f(r).reshape(1) == 255), 10 * 10 * 3);
  EXPECT_EQ(f.at<cv::Vec3b>(r.y, r.x - 1), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(f.at<cv::Vec3b>(r.y - 1, r.x), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(f.at<cv::Vec3b>(r.y + r.height - 1, r.x + r.width - 1), cv::Vec3b(255, 255, 255));
  // Written back for OTB tools, the box is the file's again.
  EXPECT_EQ(tether::video::to_otb(s.truth[0]), cv::Rect2d(11, 6, 10, 10));
  EXPECT_EQ(tether::video::from_otb({11, 6, 10, 10}), s.truth[0]);
  EXPECT_EQ(OtbSequence::parse_ground_truth((dir / "groundtruth_rect.txt").string())[0],
            s.truth[0]);
}

// Truth maps: the PFM reader (byte order from the scale's sign, rows stored bottom to top),
// PNG truth at its scale, aloe's truth at the scale of its pair, the bad-pixel count, and
// bad files as clear errors.
#include "disparity_truth.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>

#include "scratch.hpp"
#include "stereo_test_util.hpp"

using tether_test::scratch_path;
namespace st = tether::stereo;

namespace {

// A PFM written byte by byte, independent of write_pfm: rows bottom first.
std::string hand_pfm(const std::string& name, bool little,
                     const std::vector<std::vector<float>>& rows_top_first) {
  const std::string path = scratch_path(name);
  std::ofstream out(path, std::ios::binary);
  out << "Pf\n"
      << rows_top_first[0].size() << " " << rows_top_first.size() << "\n"
      << (little ? "-1.0" : "1.0") << "\n";
  for (auto it = rows_top_first.rbegin(); it != rows_top_first.rend(); ++it)
    for (float v : *it) {
      unsigned char b[4];
      std::memcpy(b, &v, 4);  // this host is little endian (x86, arm64)
      if (!little) std::swap(b[0], b[3]), std::swap(b[1], b[2]);
      out.write(reinterpret_cast<char*>(b), 4);
    }
  return path;
}

std::string error_of(const std::string& path) {
  try {
    st::load_disparity_truth(path);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Pfm, ReadsBothByteOrdersTopRowFirst) {
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<std::vector<float>> rows{{1.5f, 2.25f, 3.0f}, {100.125f, inf, -7.5f}};
  for (bool little : {true, false}) {
    const cv::Mat m = st::read_pfm(hand_pfm(little ? "le.pfm" : "be.pfm", little, rows));
    ASSERT_EQ(m.type(), CV_32FC1);
    ASSERT_EQ(m.rows, 2);
    ASSERT_EQ(m.cols, 3);
    EXPECT_EQ(m.at<float>(0, 0), 1.5f) << (little ? "little" : "big") << " endian";
    EXPECT_EQ(m.at<float>(0, 1), 2.25f);
    EXPECT_EQ(m.at<float>(1, 0), 100.125f);
    EXPECT_TRUE(std::isinf(m.at<float>(1, 1)));
    EXPECT_EQ(m.at<float>(1, 2), -7.5f);
  }
}

TEST(Pfm, WriteThenReadIsTheSame) {
  cv::Mat m(5, 7, CV_32F);
  cv::randu(m, -100, 100);
  for (bool little : {true, false}) {
    st::write_pfm(scratch_path("rt.pfm"), m, little);
    EXPECT_EQ(cv::norm(st::read_pfm(scratch_path("rt.pfm")), m, cv::NORM_INF), 0);
  }
}

TEST(Pfm, BadFilesAreClearErrors) {
  auto err = [](const std::string& text) {
    std::ofstream(scratch_path("bad.pfm"), std::ios::binary) << text;
    try {
      st::read_pfm(scratch_path("bad.pfm"));
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(err("P6\n2 2\n255\n").find("does not start with Pf"), std::string::npos);
  EXPECT_NE(err("Pf\nx y\n-1\n").find("width and height"), std::string::npos);
  EXPECT_NE(err("Pf\n2 2\n0\n").find("scale"), std::string::npos);
  EXPECT_NE(err("Pf\n4 4\n-1.0\n" + std::string(10, '\0')).find("truncated"), std::string::npos);
  EXPECT_NE(err("").find("empty"), std::string::npos);
  // A header asking for 40 GB is refused before anything is allocated.
  EXPECT_NE(err("Pf\n100000 100000\n-1.0\n").find("truncated"), std::string::npos);
}

TEST(Truth, PfmInfinityIsUnknown) {
  const float inf = std::numeric_limits<float>::infinity();
  const cv::Mat t = st::load_disparity_truth(hand_pfm("t.pfm", true, {{10.5f, inf}, {inf, 3}}));
  EXPECT_EQ(t.at<float>(0, 0), 10.5f);
  EXPECT_TRUE(std::isnan(t.at<float>(0, 1)));
  EXPECT_EQ(t.at<float>(1, 1), 3.0f);
}

TEST(Truth, PngValuesAtTheirScale) {
  cv::Mat eight = (cv::Mat_<uchar>(1, 3) << 0, 40, 255);
  cv::imwrite(scratch_path("t8.png"), eight);
  const cv::Mat t8 = st::load_disparity_truth(scratch_path("t8.png"));
  EXPECT_TRUE(std::isnan(t8.at<float>(0)));
  EXPECT_EQ(t8.at<float>(1), 40.0f);
  EXPECT_EQ(st::load_disparity_truth(scratch_path("t8.png"), 4).at<float>(1), 10.0f);
  cv::Mat sixteen = (cv::Mat_<uint16_t>(1, 3) << 0, 256 * 30 + 128, 65535);
  cv::imwrite(scratch_path("t16.png"), sixteen);
  const cv::Mat t16 = st::load_disparity_truth(scratch_path("t16.png"));  // KITTI: / 256
  EXPECT_TRUE(std::isnan(t16.at<float>(0)));
  EXPECT_FLOAT_EQ(t16.at<float>(1), 30.5f);
  EXPECT_FLOAT_EQ(st::load_disparity_truth(scratch_path("t16.png"), 64).at<float>(1), 122.0f);
}

TEST(Truth, AloeTruthIsAtTheScaleOfItsPair) {
  // aloeGT.png is as large as aloeL.jpg (1282x1110) and holds 43..211: full-size
  // disparities, no factor (Middlebury's third-size maps would need one).
  const cv::Mat t = st::load_disparity_truth(stereo_test::data("aloeGT.png"));
  const cv::Mat l = cv::imread(stereo_test::data("aloeL.jpg"));
  EXPECT_EQ(t.size(), l.size());
  double lo = 0, hi = 0;
  cv::minMaxLoc(t, &lo, &hi, nullptr, nullptr, t == t);
  EXPECT_EQ(lo, 43);
  EXPECT_EQ(hi, 211);
}

TEST(Truth, BadPixelsCountMissingEstimatesAsBad) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const cv::Mat truth = (cv::Mat_<float>(1, 6) << 10, 10, 10, 10, nan, 20);
  const cv::Mat disp = (cv::Mat_<float>(1, 6) << 10.9f, 11.5f, nan, 0, 5, 19.2f);
  const auto b = st::bad_pixels(disp, truth);
  EXPECT_EQ(b.known, 5u);
  EXPECT_EQ(b.bad, 3u);      // 11.5 (1.5 off), NaN, 0
  EXPECT_EQ(b.missing, 2u);  // NaN, 0
  EXPECT_DOUBLE_EQ(b.rate(), 0.6);
  EXPECT_THROW(st::bad_pixels(disp, truth.colRange(0, 5)), std::runtime_error);
}

TEST(Truth, BadTruthFilesAreClearErrors) {
  EXPECT_NE(error_of(scratch_path("missing.png")).find("does not exist"), std::string::npos);
  std::ofstream(scratch_path("text.png")) << "not a png";
  EXPECT_NE(error_of(scratch_path("text.png")).find("not a readable image"), std::string::npos);
  cv::imwrite(scratch_path("colour.png"), cv::Mat(4, 4, CV_8UC3, cv::Scalar(1, 2, 3)));
  EXPECT_NE(error_of(scratch_path("colour.png")).find("single-channel"), std::string::npos);
  cv::imwrite(scratch_path("zeros.png"), cv::Mat(4, 4, CV_8U, cv::Scalar(0)));
  EXPECT_NE(error_of(scratch_path("zeros.png")).find("no pixel with a known"), std::string::npos);
}

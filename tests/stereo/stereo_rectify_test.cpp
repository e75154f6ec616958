// Rectification from an OpenCV stereo calibration file: an identity rig leaves a rectified
// pair as it is, a rotated rig's pair comes out with aligned rows, and missing or malformed
// files are errors naming the file and the key, at graph check.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>
#include <tether/testing.hpp>

#include "scratch.hpp"
#include "stereo_calibration.hpp"
#include "stereo_pair_builder.hpp"
#include "stereo_rectifier.hpp"
#include "stereo_test_util.hpp"

using namespace tether;
using tether_test::scratch_path;

namespace {

const cv::Size kSize(320, 240);

cv::Mat K(double f = 300) { return (cv::Mat_<double>(3, 3) << f, 0, 159.5, 0, f, 119.5, 0, 0, 1); }

struct Rig {
  cv::Mat M1 = K(), D1 = cv::Mat::zeros(1, 5, CV_64F), M2 = K(), D2 = cv::Mat::zeros(1, 5, CV_64F);
  cv::Mat R = cv::Mat::eye(3, 3, CV_64F), T = (cv::Mat_<double>(3, 1) << -0.12, 0, 0);
};

// Writes the rig as cv::FileStorage YAML; `skip` leaves a key out, `image_size` too if 0x0.
std::string write_calibration(const std::string& name, const Rig& rig, const std::string& skip = "",
                              cv::Size image_size = kSize) {
  const std::string path = scratch_path(name);
  cv::FileStorage fs(path, cv::FileStorage::WRITE);
  const std::pair<const char*, cv::Mat> keys[] = {{"M1", rig.M1}, {"D1", rig.D1}, {"M2", rig.M2},
                                                  {"D2", rig.D2}, {"R", rig.R},   {"T", rig.T}};
  for (const auto& [key, m] : keys)
    if (skip != key) fs << key << m;
  if (image_size.area() > 0)
    fs << "image_size" << std::vector<int>{image_size.width, image_size.height};
  return path;
}

std::string load_error(const std::string& path) {
  try {
    stereo::StereoCalibration::load(path);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(StereoRectify, IdentityRigPassesARectifiedPairThrough) {
  const std::string path = write_calibration("identity.yaml", Rig{});
  stereo::StereoPairBuilder builder({path});
  const StereoPair in = stereo_test::shifted_pair(kSize, 12, 300, 0.12);
  const StereoPair out = builder.make(in.left.pixels, in.right.pixels, "test");
  ASSERT_EQ(out.left.pixels.size(), kSize);
  // Same focal length, principal point and baseline as the rig's.
  EXPECT_NEAR(out.left.camera.fx, 300, 1e-6);
  EXPECT_NEAR(out.left.camera.cx, 159.5, 1e-6);
  EXPECT_NEAR(out.left.camera.cy, 119.5, 1e-6);
  EXPECT_NEAR(out.baseline_m, 0.12, 1e-9);
  EXPECT_TRUE(out.left.camera.distortion.empty());
  // And the same pixels.
  EXPECT_EQ(cv::norm(out.left.pixels, in.left.pixels, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(out.right.pixels, in.right.pixels, cv::NORM_INF), 0);
}

TEST(StereoRectify, NoCalibrationPassesFramesThroughWithTheParameters) {
  stereo::RigParams rig;
  rig.fx = 420;
  rig.baseline_m = 0.06;
  stereo::StereoPairBuilder builder(rig);
  const StereoPair in = stereo_test::shifted_pair(kSize, 12, 300, 0.12);
  const StereoPair out = builder.make(in.left.pixels, in.right.pixels, "test");
  EXPECT_EQ(out.left.pixels.data, in.left.pixels.data);  // not even copied
  EXPECT_EQ(out.left.camera.fx, 420);
  EXPECT_EQ(out.left.camera.fy, 420);
  EXPECT_EQ(out.left.camera.cx, 159.5);
  EXPECT_EQ(out.baseline_m, 0.06);
  EXPECT_THROW(stereo::StereoPairBuilder(stereo::RigParams{}), std::invalid_argument);
}

TEST(StereoRectify, RotatedRigComesOutWithAlignedRows) {
  // The right camera is turned by 2 degrees about the optical axis and 1 about x: the raw
  // pair's matching points sit at different rows.
  Rig rig;
  cv::Mat rvec = (cv::Mat_<double>(3, 1) << 1.0 * CV_PI / 180, 0, 2.0 * CV_PI / 180);
  cv::Rodrigues(rvec, rig.R);
  // X_r = R X_l + T; a textured plane at Z = 2 m seen by both: x_r ~ K (R + T n^T / Z) K^-1 x_l.
  const double Z = 2.0;
  const cv::Mat n = (cv::Mat_<double>(1, 3) << 0, 0, 1);
  const cv::Mat H = rig.M2 * (rig.R + rig.T * n / Z) * rig.M1.inv();
  const cv::Mat left = stereo_test::texture(kSize, 3);
  cv::Mat right;
  cv::warpPerspective(left, right, H, kSize, cv::INTER_LINEAR, cv::BORDER_REFLECT);
  const std::string path = write_calibration("rotated.yaml", rig);
  stereo::StereoPairBuilder builder({path});
  const StereoPair out = builder.make(left, right, "test");

  // Row offsets of tracked corners, before and after.
  auto row_offsets = [](const cv::Mat& l, const cv::Mat& r) {
    cv::Mat gl, gr;
    cv::cvtColor(l, gl, cv::COLOR_BGR2GRAY);
    cv::cvtColor(r, gr, cv::COLOR_BGR2GRAY);
    std::vector<cv::Point2f> pl, pr;
    cv::goodFeaturesToTrack(gl(cv::Rect(60, 50, 200, 140)), pl, 200, 0.01, 5);
    for (auto& q : pl) q += cv::Point2f(60, 50);
    std::vector<uchar> ok;
    std::vector<float> err;
    cv::calcOpticalFlowPyrLK(gl, gr, pl, pr, ok, err, cv::Size(21, 21), 4);
    std::vector<double> dy;
    for (size_t i = 0; i < pl.size(); ++i)
      if (ok[i]) dy.push_back(std::abs(pr[i].y - pl[i].y));
    std::sort(dy.begin(), dy.end());
    return dy;
  };
  const auto before = row_offsets(left, right),
             after = row_offsets(out.left.pixels, out.right.pixels);
  ASSERT_GT(before.size(), 50u);
  ASSERT_GT(after.size(), 50u);
  EXPECT_GT(before[before.size() / 2], 2.0);  // misaligned by several pixels
  EXPECT_LT(after[after.size() / 2], 0.2);    // median row offset after rectification
  EXPECT_LT(after[after.size() * 9 / 10], 0.5);
  EXPECT_NEAR(out.baseline_m, 0.12, 1e-3);
}

TEST(StereoRectify, MissingOrMalformedFilesNameTheKey) {
  EXPECT_NE(load_error(scratch_path("nowhere.yaml")).find("does not exist"), std::string::npos);
  for (const char* key : {"M1", "D1", "M2", "D2", "R", "T"}) {
    const std::string e =
        load_error(write_calibration(std::string("no_") + key + ".yaml", Rig{}, key));
    EXPECT_NE(e.find(std::string("key '") + key + "' is missing"), std::string::npos) << e;
  }
  Rig bad;
  bad.M1 = cv::Mat::eye(2, 3, CV_64F);
  std::string e = load_error(write_calibration("m1_2x3.yaml", bad));
  EXPECT_NE(e.find("key 'M1' is 2x3, expected 3x3"), std::string::npos) << e;
  bad = Rig{};
  bad.T = (cv::Mat_<double>(2, 1) << 0.1, 0);
  e = load_error(write_calibration("t_2.yaml", bad));
  EXPECT_NE(e.find("key 'T' is 2x1"), std::string::npos) << e;
  bad = Rig{};
  bad.D2 = cv::Mat::zeros(1, 3, CV_64F);
  e = load_error(write_calibration("d2_3.yaml", bad));
  EXPECT_NE(e.find("key 'D2'"), std::string::npos) << e;
  bad = Rig{};
  bad.R = cv::Mat::eye(3, 3, CV_64F) * 2;
  e = load_error(write_calibration("r_scaled.yaml", bad));
  EXPECT_NE(e.find("key 'R' is not a rotation"), std::string::npos) << e;
  {
    std::ofstream(scratch_path("junk.yaml")) << "M1: [unclosed\n";
    e = load_error(scratch_path("junk.yaml"));
    EXPECT_NE(e.find("junk.yaml"), std::string::npos) << e;
  }
  {
    std::ofstream(scratch_path("scalar.yaml")) << "%YAML:1.0\nM1: 3\n";
    e = load_error(scratch_path("scalar.yaml"));
    EXPECT_NE(e.find("key 'M1'"), std::string::npos) << e;
  }
}

TEST(StereoRectify, FramesOfAnotherSizeThanTheCalibrationAreRefused) {
  const std::string path = write_calibration("vga.yaml", Rig{}, "", {640, 480});
  stereo::StereoPairBuilder builder({path});
  const StereoPair in = stereo_test::shifted_pair(kSize, 12, 300, 0.12);
  try {
    builder.make(in.left.pixels, in.right.pixels, "test");
    FAIL() << "accepted 320x240 frames for a 640x480 calibration";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("640x480"), std::string::npos) << e.what();
  }
}

TEST(StereoRectify, GraphCheckNamesTheNodeAndTheKey) {
  const std::string path = write_calibration("no_T_graph.yaml", Rig{}, "T");
  const std::string yaml =
      "nodes:\n  cam: {plugin: stereo_image_source, params: {left: l.png, "
      "right: r.png, calibration: " +
      path + "}}\n";
  try {
    tether::testing::Harness::graph(yaml);
    FAIL() << "graph with a calibration lacking T was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'cam'"), std::string::npos) << m;
    EXPECT_NE(m.find("key 'T' is missing"), std::string::npos) << m;
  }
}

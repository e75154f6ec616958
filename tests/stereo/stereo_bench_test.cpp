// `tether bench stereo` as users run it: the JSON contract on its last line, the truth
// formats, and bad input as exit code 2 with the file named.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "cli_run.hpp"
#include "disparity_truth.hpp"
#include "scratch.hpp"
#include "stereo_test_util.hpp"

using tether_test::run_tether;
using tether_test::scratch_path;

namespace {

// A textured plane 12 px of disparity away, its truth known except in a 20 px band.
void write_plane() {
  const auto p = stereo_test::shifted_pair({200, 150}, 12, 500, 0.1);
  cv::imwrite(scratch_path("l.png"), p.left.pixels);
  cv::imwrite(scratch_path("r.png"), p.right.pixels);
  cv::Mat t8(150, 200, CV_8U, cv::Scalar(12));
  t8.rowRange(0, 20).setTo(0);
  cv::imwrite(scratch_path("t8.png"), t8);
  cv::Mat t16(150, 200, CV_16U, cv::Scalar(12 * 256));
  cv::imwrite(scratch_path("t16.png"), t16);
  cv::Mat tf(150, 200, CV_32F, cv::Scalar(12));
  tether::stereo::write_pfm(scratch_path("t.pfm"), tf, false);
}

std::string args(const std::string& truth) {
  return "bench stereo --left " + scratch_path("l.png") + " --right " + scratch_path("r.png") +
         (truth.empty() ? "" : " --truth " + truth) + " --repeat 2";
}

}  // namespace

TEST(BenchStereo, LastLineIsTheContract) {
  write_plane();
  const auto r = run_tether(args(scratch_path("t8.png")));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string last = r.out.substr(r.out.rfind('{'));
  EXPECT_EQ(last.rfind("{\"size\": \"200x150\", \"bad_px_rate\": ", 0), 0u) << last;
  const auto j = r.last();
  const std::vector<std::string> keys{"size",    "bad_px_rate", "opencv_bad_px_rate",
                                      "full_ms", "roi_ms",      "reduced_ms"};
  auto it = j.begin();
  for (const auto& k : keys) {
    ASSERT_NE(it, j.end());
    EXPECT_EQ(it.key(), k);
    ++it;
  }
  EXPECT_EQ(j["num_disparities"], 16);  // covers the truth's 12
  EXPECT_LT(j["bad_px_rate"].get<double>(), 0.05);
  EXPECT_GT(j["full_ms"].get<double>(), 0);
  EXPECT_GT(j["roi_ms"].get<double>(), 0);
  EXPECT_GT(j["reduced_ms"].get<double>(), 0);
}

TEST(BenchStereo, SixteenBitAndPfmTruth) {
  write_plane();
  for (const std::string t : {"t16.png", "t.pfm"}) {
    const auto r = run_tether(args(scratch_path(t)));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_LT(r.last()["bad_px_rate"].get<double>(), 0.05) << t;
  }
  // The same 16-bit file read at another scale puts the truth at 48 px: everything is bad.
  const auto r = run_tether(args(scratch_path("t16.png")) + " --truth-scale 64");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GT(r.last()["bad_px_rate"].get<double>(), 0.9);
}

TEST(BenchStereo, WithoutTruthRatesAreNull) {
  write_plane();
  const auto r = run_tether(args(""));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.last()["bad_px_rate"].is_null());
  EXPECT_EQ(r.last()["num_disparities"], 64);
}

TEST(BenchStereo, BadInputExitsWithTwo) {
  write_plane();
  auto r = run_tether(args(scratch_path("missing.pfm")));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing.pfm"), std::string::npos) << r.err;
  cv::imwrite(scratch_path("small.png"), cv::Mat(10, 10, CV_8U, cv::Scalar(5)));
  r = run_tether(args(scratch_path("small.png")));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("10x10"), std::string::npos) << r.err;
  r = run_tether("bench stereo --left " + scratch_path("nothing.png") + " --right " +
                 scratch_path("r.png"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("nothing.png"), std::string::npos) << r.err;
}

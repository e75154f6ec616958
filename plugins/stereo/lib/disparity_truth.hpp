// Ground-truth disparity maps and the bad-pixel rate against them. Truth formats: 8-bit PNG
// (value = disparity, 0 = unknown; Middlebury's older sets, OpenCV's aloeGT.png), 16-bit PNG
// (value / scale, 0 = unknown; KITTI: scale 256) and PFM (Middlebury 2014: inf = unknown).
#pragma once

#include <cstddef>
#include <opencv2/core.hpp>
#include <string>

namespace tether::stereo {

/// A PFM file as it is stored: "Pf" gives CV_32FC1, "PF" CV_32FC3; rows top to bottom
/// (the file holds them bottom to top); byte order from the scale's sign (< 0: little
/// endian). Throws std::runtime_error naming the file and what is wrong.
cv::Mat read_pfm(const std::string& path);
/// Writes a "Pf" file (little endian), for tests and tools.
void write_pfm(const std::string& path, const cv::Mat& image, bool little_endian = true);

/// Truth disparity, CV_32F, NaN where unknown. `scale` divides PNG values (<= 0: 1 for 8-bit,
/// 256 for 16-bit); PFM values are used as they are. Throws on unreadable files, other
/// formats, or a map with no known pixel.
cv::Mat load_disparity_truth(const std::string& path, double scale = 0);

struct BadPixels {
  size_t known = 0;    ///< pixels with truth
  size_t bad = 0;      ///< of those: |d - d_gt| > threshold, or no estimate
  size_t missing = 0;  ///< of the bad: no estimate (NaN or <= 0)
  double rate() const { return known ? static_cast<double>(bad) / known : 0; }
};

/// Compares `disparity` (CV_32F, NaN or <= 0 unknown) with `truth` (as load_disparity_truth
/// gives it) over the pixels with known truth; a pixel without an estimate counts as bad.
BadPixels bad_pixels(const cv::Mat& disparity, const cv::Mat& truth, double threshold = 1.0);

}  // namespace tether::stereo

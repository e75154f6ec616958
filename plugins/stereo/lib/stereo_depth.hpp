// Disparity with cv::StereoSGBM or cv::StereoBM, over the whole frame or only around a
// region of interest, at full or reduced resolution; and its conversion to depth in metres.
#pragma once

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <string>

namespace tether::stereo {

/// The matcher's settings (names as the stereo_depth node's parameters).
struct DisparitySettings {
  std::string algorithm = "sgbm";  ///< sgbm | bm
  std::string mode = "sgbm_3way";  ///< SGBM: sgbm | hh | sgbm_3way | hh4
  int num_disparities = 64;        ///< multiple of 16, at full resolution
  int min_disparity = 0;
  int block_size = 5;             ///< odd; SGBM 1..11, BM 5..51
  int p1 = 0, p2 = 0;             ///< SGBM penalties; 0: 8*cn*bs^2 and 32*cn*bs^2
  int uniqueness_ratio = 5;       ///< percent margin of the best cost over the second
  int speckle_window_size = 100;  ///< largest blob (px) removed as a speckle; 0: off
  int speckle_range = 2;          ///< disparity step (px) that splits blobs
  int disp12_max_diff = -1;       ///< left-right check tolerance (px); < 0: off
  int pre_filter_cap = 63;
  int texture_threshold = 10;  ///< BM only
  bool pad_left = true;        ///< give the left num_disparities columns a disparity
  bool grey = true;            ///< SGBM on grey (about 25 % faster than on bgr)
  double scale = 1.0;          ///< compute at this fraction of the resolution
  int roi_margin = 32;         ///< px computed around a ROI (plus num_disparities left)

  /// Empty when valid, else what is wrong, naming the parameter and its value.
  std::string check() const;
};

class DisparityEstimator {
 public:
  /// Throws std::invalid_argument with check()'s text.
  explicit DisparityEstimator(const DisparitySettings& settings);

  /// Disparity (CV_32F, px at the input's resolution, NaN where unknown) of the left image.
  /// With a non-empty `roi`, only the ROI is filled (NaN elsewhere) and only the ROI widened
  /// by num_disparities to the left and roi_margin on every side is computed. Throws on
  /// empty images or images of different sizes or types.
  cv::Mat compute(const cv::Mat& left, const cv::Mat& right, cv::Rect roi = {}) const;

  /// The rectangle (working resolution, may start left of 0 when padded) that compute()
  /// matches for `roi` in an image of `size` at the working resolution.
  cv::Rect matched_region(cv::Rect roi, cv::Size size) const;

  const DisparitySettings& settings() const { return s_; }

 private:
  cv::Mat compute_working(const cv::Mat& left, const cv::Mat& right, cv::Rect roi) const;

  cv::Ptr<cv::StereoMatcher> matcher_for(int channels) const;

  DisparitySettings s_;
  int nd_ = 64, min_d_ = 0;  // at the working resolution
  // Made at first use: SGBM's default penalties depend on the channel count (grey, colour).
  mutable cv::Ptr<cv::StereoMatcher> matchers_[2];
};

/// Z = f * B / d per pixel (f in px, B in metres, d in px); d <= 0, NaN, or Z outside
/// [min_depth, max_depth] (max_depth <= 0: no upper limit) gives NaN. CV_32F.
cv::Mat disparity_to_depth(const cv::Mat& disparity, double f, double baseline_m,
                           double min_depth = 0, double max_depth = 0);

}  // namespace tether::stereo

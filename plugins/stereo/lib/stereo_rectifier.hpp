// Rectification of a calibrated stereo pair: cv::stereoRectify for the rectifying rotations
// and projections, cv::initUndistortRectifyMap for the pixel maps (computed once, in the
// constructor), cv::remap per frame.
#pragma once

#include <opencv2/core.hpp>
#include <tether/types.hpp>

#include "stereo_calibration.hpp"

namespace tether::stereo {

class StereoRectifier {
 public:
  /// Maps for frames of `size`; throws when the calibration names another image size.
  StereoRectifier(const StereoCalibration& calibration, cv::Size size);

  /// Rectified copies of a left/right pair of the constructor's size.
  void rectify(const cv::Mat& left, const cv::Mat& right, cv::Mat& left_out,
               cv::Mat& right_out) const;

  /// Intrinsics of the rectified left and right images (from P1, P2; no distortion).
  const CameraInfo& left_camera() const { return left_camera_; }
  const CameraInfo& right_camera() const { return right_camera_; }
  /// Distance between the rectified optical centres: |P2(0,3) / P2(0,0)|, in T's units.
  double baseline_m() const { return baseline_m_; }
  cv::Size size() const { return size_; }
  const cv::Mat& R1() const { return R1_; }
  const cv::Mat& R2() const { return R2_; }

 private:
  cv::Size size_;
  cv::Mat map1x_, map1y_, map2x_, map2y_;
  cv::Mat R1_, R2_, P1_, P2_;
  CameraInfo left_camera_, right_camera_;
  double baseline_m_ = 0;
};

}  // namespace tether::stereo

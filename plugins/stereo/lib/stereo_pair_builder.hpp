// Turns raw left/right frames into a StereoPair: checks them, rectifies them when a
// calibration is given, and attaches the intrinsics and baseline (from the calibration, else
// from the parameters). One implementation for every stereo source.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <tether/types.hpp>

#include "stereo_calibration.hpp"
#include "stereo_rectifier.hpp"

namespace tether::stereo {

/// What a source knows about its rig when no calibration file is given (already rectified
/// frames). cx, cy < 0: the image centre.
struct RigParams {
  std::string calibration;  ///< OpenCV stereo YAML; empty: frames are rectified already
  double fx = 0, fy = 0, cx = -1, cy = -1;
  double baseline_m = 0;
};

class StereoPairBuilder {
 public:
  /// Loads and checks the calibration (when given) or the rig parameters; throws
  /// std::invalid_argument / std::runtime_error naming what is wrong.
  explicit StereoPairBuilder(RigParams rig);

  /// A pair from two frames of one size (bgr8 or mono8; other channel counts are converted).
  /// Throws on empty frames or differing sizes. `frame_id` names the source in the pair.
  StereoPair make(cv::Mat left, cv::Mat right, const std::string& frame_id);

  /// Left and right halves of a side-by-side frame (views, no copy); throws on an odd or
  /// empty width.
  static void split_side_by_side(const cv::Mat& frame, cv::Mat& left, cv::Mat& right);

  bool rectifies() const { return calibration_.has_value(); }

 private:
  RigParams rig_;
  std::optional<StereoCalibration> calibration_;
  std::unique_ptr<StereoRectifier> rectifier_;  // made at the first frame's size
};

}  // namespace tether::stereo

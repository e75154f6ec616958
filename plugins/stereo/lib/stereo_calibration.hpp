// A stereo rig's calibration in OpenCV's stereo format (cv::FileStorage YAML or XML, as
// samples/cpp/stereo_calib.cpp writes it): M1, D1, M2, D2 (intrinsics and distortion of the
// left and right camera), R, T (right camera relative to the left; T in metres), and
// optionally the image size the calibration was made at.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace tether::stereo {

struct StereoCalibration {
  cv::Mat M1, D1, M2, D2;  ///< 3x3 camera matrices; distortion 1xN (N = 4, 5, 8, 12 or 14)
  cv::Mat R, T;            ///< 3x3 rotation, 3x1 translation (metres)
  cv::Size image_size;     ///< 0x0 when the file does not say (the first frame's size is used)
  std::string path;

  /// Reads and checks `path`. Keys: M1 D1 M2 D2 R T, and `image_size` ([w, h]) or
  /// `image_width` + `image_height`. Throws std::runtime_error naming the file and the key
  /// that is missing or malformed.
  static StereoCalibration load(const std::string& path);
};

}  // namespace tether::stereo

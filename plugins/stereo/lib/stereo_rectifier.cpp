#include "stereo_rectifier.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace tether::stereo {
namespace {

CameraInfo camera_of(const cv::Mat& P, cv::Size size) {
  CameraInfo c;
  c.width = size.width;
  c.height = size.height;
  c.fx = P.at<double>(0, 0);
  c.fy = P.at<double>(1, 1);
  c.cx = P.at<double>(0, 2);
  c.cy = P.at<double>(1, 2);
  return c;
}

std::string wxh(cv::Size s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

}  // namespace

StereoRectifier::StereoRectifier(const StereoCalibration& c, cv::Size size) : size_(size) {
  if (c.image_size.area() > 0 && c.image_size != size)
    throw std::runtime_error("frames are " + wxh(size) + " but calibration '" + c.path +
                             "' is for " + wxh(c.image_size) +
                             " (key 'image_size'): calibrate at the camera's resolution");
  cv::Mat Q;
  // alpha 0: only valid pixels in the rectified images; principal points made equal so that
  // disparity is plain x_left - x_right.
  cv::stereoRectify(c.M1, c.D1, c.M2, c.D2, size, c.R, c.T, R1_, R2_, P1_, P2_, Q,
                    cv::CALIB_ZERO_DISPARITY, 0, size);
  cv::initUndistortRectifyMap(c.M1, c.D1, R1_, P1_, size, CV_32FC1, map1x_, map1y_);
  cv::initUndistortRectifyMap(c.M2, c.D2, R2_, P2_, size, CV_32FC1, map2x_, map2y_);
  left_camera_ = camera_of(P1_, size);
  right_camera_ = camera_of(P2_, size);
  baseline_m_ = std::abs(P2_.at<double>(0, 3) / P2_.at<double>(0, 0));
}

void StereoRectifier::rectify(const cv::Mat& left, const cv::Mat& right, cv::Mat& left_out,
                              cv::Mat& right_out) const {
  if (left.size() != size_ || right.size() != size_)
    throw std::runtime_error("rectifier made for " + wxh(size_) + " frames got " +
                             wxh(left.size()) + " and " + wxh(right.size()));
  cv::remap(left, left_out, map1x_, map1y_, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  cv::remap(right, right_out, map2x_, map2y_, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
}

}  // namespace tether::stereo

#include "stereo_pair_builder.hpp"

#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace tether::stereo {
namespace {

std::string wxh(cv::Size s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

Image to_image(cv::Mat m, const CameraInfo& cam) {
  Image img;
  if (m.channels() == 4) cv::cvtColor(m, m, cv::COLOR_BGRA2BGR);
  img.encoding = m.channels() == 1 ? "mono8" : "bgr8";
  img.pixels = std::move(m);
  img.camera = cam;
  return img;
}

}  // namespace

StereoPairBuilder::StereoPairBuilder(RigParams rig) : rig_(std::move(rig)) {
  if (!rig_.calibration.empty()) {
    calibration_ = StereoCalibration::load(rig_.calibration);
    return;
  }
  if (!(rig_.fx > 0) || !(rig_.baseline_m > 0))
    throw std::invalid_argument(
        "no `calibration` file, so `fx` (focal length, px) and `baseline_m` must be set and "
        "positive; got fx " +
        std::to_string(rig_.fx) + ", baseline_m " + std::to_string(rig_.baseline_m));
}

void StereoPairBuilder::split_side_by_side(const cv::Mat& frame, cv::Mat& left, cv::Mat& right) {
  if (frame.empty()) throw std::runtime_error("empty side-by-side frame");
  if (frame.cols % 2 != 0)
    throw std::runtime_error("side-by-side frame is " + wxh(frame.size()) +
                             ": its width is odd, so it has no left and right half");
  const int half = frame.cols / 2;
  left = frame.colRange(0, half);
  right = frame.colRange(half, frame.cols);
}

StereoPair StereoPairBuilder::make(cv::Mat left, cv::Mat right, const std::string& frame_id) {
  if (left.empty() || right.empty())
    throw std::runtime_error(frame_id + ": empty " + std::string(left.empty() ? "left" : "right") +
                             " frame");
  if (left.size() != right.size())
    throw std::runtime_error(frame_id + ": left frame is " + wxh(left.size()) +
                             " but right frame is " + wxh(right.size()) +
                             "; a stereo pair needs one size");
  if (left.type() != right.type())
    throw std::runtime_error(frame_id + ": left and right frames differ in type (channels " +
                             std::to_string(left.channels()) + " and " +
                             std::to_string(right.channels()) + ")");
  StereoPair pair;
  CameraInfo lc, rc;
  if (calibration_) {
    if (!rectifier_) rectifier_ = std::make_unique<StereoRectifier>(*calibration_, left.size());
    if (left.size() != rectifier_->size())
      throw std::runtime_error(frame_id + ": frame size changed from " + wxh(rectifier_->size()) +
                               " to " + wxh(left.size()));
    cv::Mat l, r;
    rectifier_->rectify(left, right, l, r);
    left = l;
    right = r;
    lc = rectifier_->left_camera();
    rc = rectifier_->right_camera();
    pair.baseline_m = rectifier_->baseline_m();
  } else {
    lc.width = left.cols;
    lc.height = left.rows;
    lc.fx = rig_.fx;
    lc.fy = rig_.fy > 0 ? rig_.fy : rig_.fx;
    lc.cx = rig_.cx >= 0 ? rig_.cx : (left.cols - 1) / 2.0;
    lc.cy = rig_.cy >= 0 ? rig_.cy : (left.rows - 1) / 2.0;
    rc = lc;
    pair.baseline_m = rig_.baseline_m;
  }
  lc.frame_id = frame_id + "/left";
  rc.frame_id = frame_id + "/right";
  pair.left = to_image(left, lc);
  pair.right = to_image(right, rc);
  return pair;
}

}  // namespace tether::stereo

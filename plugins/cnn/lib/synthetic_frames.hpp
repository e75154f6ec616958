// Generated frames for the tracker's tests and for `tether bench cnn` without a video: a
// textured, person-shaped blob (head, striped torso, legs) walking over a cluttered
// background of random rectangles, with optional occluder and depth.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace tether::cnn {

struct SyntheticScene {
  cv::Size size{320, 240};
  cv::Size2d person{24, 64};  ///< box w, h
  unsigned seed = 7;
  /// Person box centre at frame i: a sweep left to right and back, with a vertical bob.
  cv::Point2d center(int frame) const;
  cv::Rect2d box(int frame) const;
  /// The frame (bgr8); an occluder (grey bar) covers the person when `occluded`.
  cv::Mat frame(int i, bool occluded = false) const;
  /// Depth (32F m): background 5 m, person `person_depth` m.
  cv::Mat depth(int i, double person_depth = 2.0) const;

 private:
  mutable cv::Mat background_;
};

}  // namespace tether::cnn

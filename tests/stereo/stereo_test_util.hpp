// Shared pieces of the stereo tests: a textured synthetic pair with a known disparity, and
// the aloe pair of ../shared/data/stereo.
#pragma once

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <tether/types.hpp>

namespace stereo_test {

/// Random texture, smoothed a little so that block matching has gradients to work on.
inline cv::Mat texture(cv::Size size, int seed = 7) {
  cv::Mat t(size, CV_8UC3);
  cv::RNG rng(seed);
  rng.fill(t, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(t, t, cv::Size(3, 3), 0.8);
  return t;
}

/// A rectified pair of a fronto-parallel textured plane: right(x) = left(x + d).
inline tether::StereoPair shifted_pair(cv::Size size, int d, double fx, double baseline_m) {
  cv::Mat wide = texture({size.width + d, size.height});
  tether::StereoPair p;
  p.left.pixels = wide.colRange(0, size.width).clone();
  p.right.pixels = wide.colRange(d, d + size.width).clone();
  for (tether::Image* i : {&p.left, &p.right}) {
    i->camera.width = size.width;
    i->camera.height = size.height;
    i->camera.fx = i->camera.fy = fx;
    i->camera.cx = size.width / 2.0;
    i->camera.cy = size.height / 2.0;
  }
  p.baseline_m = baseline_m;
  return p;
}

inline std::string data(const std::string& name) {
  return std::string(TETHER_SHARED_DATA) + "/stereo/" + name;
}

inline tether::StereoPair aloe_pair(double scale = 1.0) {
  tether::StereoPair p;
  p.left.pixels = cv::imread(data("aloeL.jpg"), cv::IMREAD_COLOR);
  p.right.pixels = cv::imread(data("aloeR.jpg"), cv::IMREAD_COLOR);
  if (scale != 1.0) {
    cv::resize(p.left.pixels, p.left.pixels, cv::Size(), scale, scale, cv::INTER_AREA);
    cv::resize(p.right.pixels, p.right.pixels, p.left.pixels.size(), 0, 0, cv::INTER_AREA);
  }
  for (tether::Image* i : {&p.left, &p.right}) {
    i->camera.width = p.left.pixels.cols;
    i->camera.height = p.left.pixels.rows;
    i->camera.fx = i->camera.fy = 1000;
  }
  p.baseline_m = 0.1;
  return p;
}

}  // namespace stereo_test

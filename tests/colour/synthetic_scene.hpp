// Small synthetic frames with a known person for detector tests: a skin-coloured head above
// a coloured shirt on a noisy chromatic background.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace ttest {

struct SceneColours {
  cv::Scalar background{70, 120, 90};  // BGR: greenish wall
  cv::Scalar skin{80, 110, 170};
  cv::Scalar shirt{160, 70, 40};       // blue shirt
  double noise = 4;
};

/// Head disc of radius r centred at (cx, cy), shirt of 4r x 6r right below it.
inline void draw_person(cv::Mat& img, cv::Point2d head, int r, const SceneColours& c) {
  const cv::Rect shirt(cvRound(head.x - 2 * r), cvRound(head.y + r), 4 * r, 6 * r);
  cv::rectangle(img, shirt, c.shirt, cv::FILLED);
  cv::circle(img, cv::Point(cvRound(head.x), cvRound(head.y)), r, c.skin, cv::FILLED);
}

inline cv::Rect2d person_box(cv::Point2d head, int r) {
  return {head.x - 2 * r, head.y - r, 4.0 * r, 8.0 * r};
}

inline cv::Mat scene(cv::Size size, const SceneColours& c, uint64_t seed = 1) {
  cv::Mat img(size, CV_8UC3, c.background);
  return img;
}

inline void add_noise(cv::Mat& img, double sigma, uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat n(img.size(), CV_16SC3);
  rng.fill(n, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(sigma));
  cv::Mat f;
  img.convertTo(f, CV_16SC3);
  f += n;
  f.convertTo(img, CV_8UC3);
}

/// A frame with one person at `head`.
inline cv::Mat person_frame(cv::Size size, cv::Point2d head, int r, const SceneColours& c = {},
                            uint64_t seed = 1) {
  cv::Mat img = scene(size, c);
  draw_person(img, head, r, c);
  add_noise(img, c.noise, seed);
  return img;
}

}  // namespace ttest

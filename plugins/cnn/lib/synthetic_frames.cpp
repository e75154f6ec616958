#include "synthetic_frames.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace tether::cnn {

cv::Point2d SyntheticScene::center(int frame) const {
  const double span = size.width - 2.0 * person.width;
  const double phase = std::fmod(frame * 3.0, 2 * span);  // 3 px per frame
  const double x = person.width + (phase < span ? phase : 2 * span - phase);
  const double y = size.height / 2.0 + 6 * std::sin(frame * 0.15);
  return {x, y};
}

cv::Rect2d SyntheticScene::box(int frame) const {
  const cv::Point2d c = center(frame);
  return {c.x - person.width / 2, c.y - person.height / 2, person.width, person.height};
}

cv::Mat SyntheticScene::frame(int i, bool occluded) const {
  if (background_.empty() || background_.size() != size) {
    cv::RNG rng(seed);
    background_.create(size, CV_8UC3);
    background_.setTo(cv::Scalar(90, 110, 100));
    // Clutter: rectangles of every colour, some the person's size (distractor-like).
    for (int k = 0; k < 120; ++k) {
      const int w = rng.uniform(4, size.width / 6), h = rng.uniform(4, size.height / 4);
      const cv::Point p(rng.uniform(0, size.width), rng.uniform(0, size.height));
      cv::rectangle(background_, cv::Rect(p, cv::Size(w, h)),
                    cv::Scalar(rng.uniform(0, 255), rng.uniform(0, 255), rng.uniform(0, 255)), cv::FILLED);
    }
    cv::Mat noise(size, CV_8UC3);
    rng.fill(noise, cv::RNG::NORMAL, 0, 12);
    cv::add(background_, noise, background_);
  }
  cv::Mat f = background_.clone();
  const cv::Rect2d b = box(i);
  const double w = b.width, h = b.height;
  // Legs, striped torso, skin-coloured head.
  cv::rectangle(f, cv::Rect(cvRound(b.x + 0.15 * w), cvRound(b.y + 0.6 * h), cvRound(0.3 * w), cvRound(0.4 * h)),
                cv::Scalar(60, 30, 20), cv::FILLED);
  cv::rectangle(f, cv::Rect(cvRound(b.x + 0.55 * w), cvRound(b.y + 0.6 * h), cvRound(0.3 * w), cvRound(0.4 * h)),
                cv::Scalar(60, 30, 20), cv::FILLED);
  for (int s = 0; s < 4; ++s)
    cv::rectangle(f, cv::Rect(cvRound(b.x), cvRound(b.y + (0.2 + 0.1 * s) * h), cvRound(w), cvRound(0.1 * h)),
                  s % 2 ? cv::Scalar(30, 30, 220) : cv::Scalar(240, 240, 240), cv::FILLED);
  cv::ellipse(f, cv::Point(cvRound(b.x + w / 2), cvRound(b.y + 0.1 * h)),
              cv::Size(cvRound(0.3 * w), cvRound(0.1 * h)), 0, 0, 360, cv::Scalar(120, 160, 220), cv::FILLED);
  if (occluded)
    cv::rectangle(f, cv::Rect(cvRound(b.x - w), 0, cvRound(3 * w), size.height), cv::Scalar(128, 128, 128),
                  cv::FILLED);
  return f;
}

cv::Mat SyntheticScene::depth(int i, double person_depth) const {
  cv::Mat d(size, CV_32F, cv::Scalar(5.0f));
  cv::rectangle(d, box(i), cv::Scalar(person_depth), cv::FILLED);
  return d;
}

}  // namespace tether::cnn

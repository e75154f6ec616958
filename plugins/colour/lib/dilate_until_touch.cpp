#include "dilate_until_touch.hpp"

#include "morphology.hpp"

namespace tether::colour {

int dilate_until_touch(cv::Mat& face, cv::Mat& shirt, int max_rounds, cv::Mat& scratch) {
  for (int round = 0;; ++round) {
    if (masks_overlap(face, shirt)) return round;
    if (round == max_rounds) return -1;
    dilate3x3(face, face, scratch);
    dilate3x3(shirt, shirt, scratch);
  }
}

}  // namespace tether::colour

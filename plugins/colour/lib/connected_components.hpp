// 8-connected component labelling of a binary mask (paper Sec. IV): one scan top to bottom,
// left to right, assigning provisional labels and recording equivalences in a glue table; a
// second pass replaces each label by its region's. Works on runs of foreground pixels, so
// the cost follows the number of runs rather than of pixels.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace tether::colour {

/// A horizontal run of foreground pixels [x0, x1] in row y of the labelled mask (mask
/// coordinates, without the offset), and its component.
struct Run {
  int y = 0, x0 = 0, x1 = 0;
  int component = -1;
};

/// A region with its area (pixels), centre of gravity and bounding box, in image coordinates.
struct Component {
  int area = 0;
  double cx = 0, cy = 0;
  cv::Rect box;
};

class ConnectedComponents {
 public:
  /// Labels the non-zero pixels of a CV_8UC1 mask; `offset` is added to coordinates.
  void label(const cv::Mat& mask, cv::Point offset = {0, 0});

  /// Recomputes area, centre and box counting only the non-zero pixels of `mask` (same size
  /// and offset as the labelled one) inside each component: used to measure regions on the
  /// closed masks while their connectivity comes from the dilated ones.
  void measure(const cv::Mat& mask);

  const std::vector<Run>& runs() const { return runs_; }
  const std::vector<Component>& components() const { return components_; }
  /// Runs of mask row y: [first, last) indices into runs().
  std::pair<int, int> row_runs(int y) const;
  /// 0 = background, k + 1 = component k; for tests and debug images.
  cv::Mat label_image(cv::Size size) const;

 private:
  int find(int a);
  std::vector<Run> runs_;
  std::vector<int> row_start_;  // per row of the mask, index of its first run (+ one sentinel)
  std::vector<int> glue_;       // provisional label -> smaller equivalent label
  std::vector<Component> components_;
  cv::Point offset_;
};

}  // namespace tether::colour

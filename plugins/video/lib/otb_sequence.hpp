// OTB-layout image sequences: `img/0001.jpg ...` plus `groundtruth_rect.txt` (one `x,y,w,h`
// box per frame; comma, tab or space separated). Used by otb_source and by `tether eval`.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace tether::video {

/// An OTB sequence on disk. Boxes are kept exactly as written (top-left x, y, width, height in
/// pixels); a frame whose box is missing, `NaN` or of zero size has no ground truth.
struct OtbSequence {
  std::string dir;
  std::vector<std::string> frames;  ///< image paths (img/*.jpg|png), in name order
  std::vector<cv::Rect2d> truth;    ///< one per ground-truth line, frame i <-> line i+1

  /// Reads the directory listing and the ground truth. Throws std::runtime_error naming the
  /// file (and line) on a missing directory, no images, a malformed box or more boxes than
  /// frames. A sequence without groundtruth_rect.txt loads with empty `truth`.
  static OtbSequence load(const std::string& dir);

  /// Parses a groundtruth_rect.txt alone (same rules as load()).
  static std::vector<cv::Rect2d> parse_ground_truth(const std::string& path);

  size_t size() const { return frames.size(); }
  bool has_truth(size_t frame) const;

  /// Reads frame `i` as BGR; throws naming the file when it is missing or unreadable.
  cv::Mat read_frame(size_t i) const;
};

}  // namespace tether::video

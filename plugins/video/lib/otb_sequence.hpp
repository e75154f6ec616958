// OTB-layout image sequences: `img/0001.jpg ...` plus `groundtruth_rect.txt` (one `x,y,w,h`
// box per frame; comma, tab or space separated). Used by otb_source and by `tether eval`.
// OTB writes its boxes in MATLAB's 1-based pixel coordinates (the top-left pixel is (1,1));
// they are converted to 0-based pixels on reading, so a box indexes the image as OpenCV does,
// and converted back (to_otb) where results are written for OTB tools.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace tether::video {

/// OTB's 1-based box (as written in groundtruth_rect.txt) to 0-based pixels: x - 1, y - 1.
cv::Rect2d from_otb(const cv::Rect2d& otb_box);
/// 0-based pixels back to OTB's 1-based convention: x + 1, y + 1.
cv::Rect2d to_otb(const cv::Rect2d& box);

/// An OTB sequence on disk. Boxes are top-left x, y, width, height in 0-based pixels (the file's
/// 1-based values minus one in x and y); a frame whose box is missing, `NaN` or of zero size has
/// no ground truth.
struct OtbSequence {
  std::string dir;
  std::vector<std::string> frames;  ///< image paths (img/*.jpg|png), in name order
  std::vector<cv::Rect2d> truth;    ///< 0-based, one per ground-truth line, frame i <-> line i+1

  /// Reads the directory listing and the ground truth. Throws std::runtime_error naming the
  /// file (and line) on a missing directory, no images, a malformed box or more boxes than
  /// frames. A sequence without groundtruth_rect.txt loads with empty `truth`.
  static OtbSequence load(const std::string& dir);

  /// Parses a groundtruth_rect.txt alone (same rules as load()); boxes converted to 0-based.
  static std::vector<cv::Rect2d> parse_ground_truth(const std::string& path);

  size_t size() const { return frames.size(); }
  /// The sequence's name: its folder's name.
  std::string name() const;
  bool has_truth(size_t frame) const;

  /// Reads frame `i` as BGR; throws naming the file when it is missing or unreadable.
  cv::Mat read_frame(size_t i) const;
};

}  // namespace tether::video

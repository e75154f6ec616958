// The OTB evaluation protocols (Wu, Lim, Yang, CVPR 2013, Sec. 4; the OTB toolkit's
// splitSeqTRE.m and shiftInitBB.m): which runs a tracker makes on a sequence, each from a start
// frame to the sequence's end, initialised with a box.
//   OPE: one run from the first frame with its ground-truth box.
//   TRE: 20 runs starting at evenly spaced annotated frames, each with that frame's box.
//   SRE: 12 runs from the first frame, the box shifted (8) or scaled (4).
// All boxes are 0-based pixels (otb_sequence.hpp).
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace tether::eval {

enum class Protocol { kOpe, kTre, kSre };

/// "ope", "tre" or "sre"; throws std::invalid_argument naming the accepted ones.
Protocol parse_protocol(const std::string& name);
std::string protocol_name(Protocol p);  ///< "ope", "tre", "sre"

/// One run of a tracker: from 0-based frame `start` to the end, initialised with `init`.
struct RunPlan {
  std::string name;  ///< "ope", "tre-from-0011" (1-based frame), "sre-left", "sre-scale_8", ...
  size_t start = 0;
  cv::Rect2d init;
};

/// TRE start frames (0-based) as OTB's splitSeqTRE picks them: the candidates are the frames
/// whose box is valid (`has_truth`) and starts inside the image (OTB: 1-based x, y > 0); the
/// last start is the last candidate that leaves at least `min_length` frames to the end;
/// starts are the candidates at positions floor(1 : E/(segments-1) : E) and E (1-based, E that
/// last start's position). 20 starts when E >= 19; fewer on shorter sequences, and repeated
/// starts where candidates are fewer than the segments (OTB keeps those runs). With no
/// candidate leaving `min_length` frames, the first candidate alone. Empty without candidates.
std::vector<size_t> tre_start_frames(const std::vector<cv::Rect2d>& truth,
                                     const std::vector<bool>& has_truth, size_t frames,
                                     int segments = 20, size_t min_length = 20);

/// One SRE perturbation of the initial box.
struct SreBox {
  std::string name;  ///< OTB's: left, right, up, down, topLeft, topRight, bottomLeft,
                     ///< bottomRight, scale_8, scale_9, scale_11, scale_12
  cv::Rect2d box;
};

/// OTB's 12 SRE boxes for `box` in an image of `image` size, in OTB's order: shifts by
/// round(0.1 w) in x and round(0.1 h) in y (4 directions, 4 corners), then scalings by 0.8, 0.9,
/// 1.1, 1.2 about the centre, rounded to whole pixels; a box pushed over the image border is
/// moved back inside it (its size kept).
std::vector<SreBox> sre_boxes(const cv::Rect2d& box, cv::Size image);

/// The runs of `protocol` on a sequence of `frames` frames. Throws std::invalid_argument when
/// OPE or SRE has no ground truth on the first frame, or TRE no frame to start from.
std::vector<RunPlan> plan_runs(Protocol protocol, const std::vector<cv::Rect2d>& truth,
                               const std::vector<bool>& has_truth, size_t frames, cv::Size image);

}  // namespace tether::eval

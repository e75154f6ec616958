// The top-down picture of a simulated run: walls, the person's path, the robot's path (with
// where it replicated and where the person was lost), in metres with equal axes.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "follow_score.hpp"

namespace tether::sim {

struct WallLine {
  cv::Point2d a, b;
};

/// Draws the run; `title` goes on top. Throws std::runtime_error when the PNG cannot be written.
void save_top_down_png(const std::string& path, const std::vector<ScoreFrame>& frames,
                       const std::vector<WallLine>& walls, const ScoreSummary& summary,
                       const std::string& title);

/// Distance from the robot to the person over time (tracked frames as a line, the others as
/// points), with the following distance dashed.
void save_distance_png(const std::string& path, const std::vector<ScoreFrame>& frames,
                       double follow_distance_m, const std::string& title);

}  // namespace tether::sim

// Line and scatter plots written as PNG, for the results people look at (precision curves,
// innovations, step responses). Rendered with OpenCV; no plotting stack needed.
#pragma once

#include <string>
#include <vector>

namespace tether::plot {

struct Series {
  std::string label;
  std::vector<double> x, y;
  bool points = false;  ///< markers instead of a line
};

struct Figure {
  std::string title, xlabel, ylabel;
  std::vector<Series> series;
  std::vector<double> hlines;  ///< dashed horizontal reference lines
  bool logy = false;
};

/// Writes the figure; throws std::runtime_error when the file cannot be written.
void save_png(const Figure& f, const std::string& path, int width = 900, int height = 600);

}  // namespace tether::plot

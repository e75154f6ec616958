// Paper Sec. IV: the region under the chin is often shadowed and classified as background, so
// face and shirt candidates are dilated, several times if needed, until they share a pixel.
#pragma once

#include <opencv2/core.hpp>

namespace tether::colour {

/// Dilates both masks (3x3) in rounds until they overlap or `max_rounds` rounds are done.
/// Returns the number of rounds used (0 when they already overlap), or -1 when they never
/// met. `scratch` is reused between calls.
int dilate_until_touch(cv::Mat& face, cv::Mat& shirt, int max_rounds, cv::Mat& scratch);

}  // namespace tether::colour

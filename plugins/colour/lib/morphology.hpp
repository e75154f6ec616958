// Binary morphology with a 3x3 square on 0/255 masks, separable (row pass then column pass),
// without allocation when the scratch image already has the mask's size.
#pragma once

#include <opencv2/core.hpp>

namespace tether::colour {

/// dst = src dilated by 3x3 (outside the image counts as background). dst may be src.
void dilate3x3(const cv::Mat& src, cv::Mat& dst, cv::Mat& scratch);
/// dst = src eroded by 3x3 (outside the image counts as foreground, so borders survive).
void erode3x3(const cv::Mat& src, cv::Mat& dst, cv::Mat& scratch);
/// Morphological closing (dilation then erosion): fills small holes and smooths borders.
void close3x3(const cv::Mat& src, cv::Mat& dst, cv::Mat& scratch);

/// Whether two masks of one size have a common foreground pixel.
bool masks_overlap(const cv::Mat& a, const cv::Mat& b);

}  // namespace tether::colour

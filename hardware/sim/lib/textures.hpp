// Procedural, seeded surface textures with their mipmaps: walls (panels, skirting, doors,
// posters), floor (tiles), so that a tracker sees an office corridor rather than flat colour.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "world.hpp"

namespace tether::sim {

/// A texture and its mip levels (each half the size of the one before), BGR 8-bit.
struct MipTexture {
  std::vector<cv::Mat> levels;
  double texels_per_m = 100;  ///< level 0
};

MipTexture make_wall_texture(const World& w);   ///< 20.48 m x ceiling, wraps along the wall
MipTexture make_floor_texture(const World& w);  ///< 10.24 m x 10.24 m, wraps both ways

}  // namespace tether::sim

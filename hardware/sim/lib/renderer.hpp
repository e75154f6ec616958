// Software ray casting of the world from a pinhole camera, no GPU. Per frame the camera's
// row and column rays are rotated by the base pose and the head's pan and tilt; each pixel's
// ray meets the vertical walls (a 2-D test against the one or two wall segments an angular
// table built per frame names for its direction), the floor and ceiling planes, and, only
// inside their projected bounding boxes, the occluders and the people's body ellipsoids.
// Rows are shared out with cv::parallel_for_; the output does not depend on the threads.
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <cstdint>
#include <vector>

#include "person_motion.hpp"
#include "skin_palette.hpp"
#include "textures.hpp"
#include "world.hpp"

namespace tether::sim {

/// Pinhole intrinsics; cx, cy where the optical axis meets the image (pixel centres are
/// integer coordinates, OpenCV's convention).
struct Intrinsics {
  int width = 640, height = 480;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  static Intrinsics from_hfov(int width, int height, double hfov_deg);
};

/// Camera pose in the world: optical centre and yaw (rad, ccw from +x), tilt (rad, > 0 up).
struct CameraPose {
  double x = 0, y = 0, z = 1, yaw = 0, tilt = 0;
  /// The same camera moved `right` metres along its x axis (stereo: the right camera).
  CameraPose shifted_right(double right) const;
  /// Camera coordinates (x right, y down, z forward) of a world point.
  void to_camera(double wx, double wy, double wz, double* cx, double* cy, double* cz) const;
};

/// Ids of the pixels: 0 scenery; 1 + 4 i + part for person i (0 is the target), part 0 skin
/// (face), 1 hair, 2 shirt and arms, 3 trousers.
enum BodyPart : int { kSkin = 0, kHair = 1, kShirt = 2, kTrousers = 3 };

struct ScenePerson {
  const Person* look = nullptr;
  PersonPose pose;
};

struct RenderOptions {
  double noise = 0;        ///< camera noise std, grey levels
  uint64_t noise_seed = 0; ///< different per frame
  std::array<double, 3> camera_gain{1, 1, 1};  ///< B G R gains of the camera (white balance, exposure)
};

/// The light's B G R gains on surface colours: brightness times the colour temperature's
/// colour, white balance fixed at 5000 K.
std::array<double, 3> light_gains(const LightKey& light);

class Renderer {
 public:
  /// `faces[i]`: skin colours of person i (SkinPalette::face).
  Renderer(const World& w, const Intrinsics& k, std::vector<std::vector<Bgr>> faces);
  /// Renders one view. bgr: CV_8UC3; depth (optional): 32FC1, z of the camera in m (0: no
  /// surface); ids (optional): CV_8UC1 as BodyPart above.
  void render(const CameraPose& cam, const std::vector<ScenePerson>& people, const LightKey& light,
              const RenderOptions& opt, cv::Mat* bgr, cv::Mat* depth, cv::Mat* ids) const;
  const Intrinsics& intrinsics() const { return k_; }

  struct Segment {
    float x0, y0, ex, ey;  ///< start and direction (end - start)
    float s0;              ///< texture coordinate at the start, texels
    float s_len;           ///< texels along the whole segment
    float len;             ///< m
    float shade;           ///< light falling on this side
  };
  struct Ellipsoid {
    float M[9];   ///< world -> unit sphere (row major)
    float c[3];   ///< centre, world
    int person, part;
  };

 private:
  World w_;
  Intrinsics k_;
  std::vector<std::vector<Bgr>> faces_;
  std::vector<Segment> segs_;
  MipTexture wall_, floor_;
  std::vector<float> xc_, yc_;  ///< per column / per row camera ray (z = 1)
  std::vector<int8_t> noise_;   ///< camera noise table (kNoiseRows rows of noise_stride_)
  int noise_stride_ = 0;
};

}  // namespace tether::sim

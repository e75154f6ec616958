// One simulated run: the world's people walking their scripts, the robot driven by velocity
// and head commands, and the camera's view rendered at each frame. Time advances by one
// camera period per step(); the same world, configuration and commands give the same frames
// bit for bit. Needs no tether runtime (the sim_world node wraps it).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <tether/sim_types.hpp>
#include <tether/types.hpp>

#include "person_motion.hpp"
#include "renderer.hpp"
#include "robot.hpp"
#include "world.hpp"

namespace tether::sim {

struct SimConfig {
  int width = 640, height = 480;
  double fps = 15;
  double hfov_deg = 48.8;       ///< Sony EVI-D31 at its widest
  double camera_height = 1.1;   ///< m, optical centre above the floor
  double camera_forward = 0.1;  ///< m, pan axis ahead of the base centre
  bool stereo = false;
  double baseline = 0.12;       ///< m, right camera to the right of the left (ZED, Bumblebee2)
  double noise = 2.0;           ///< camera noise std, grey levels
  uint64_t seed = 1;
  std::string skin_file;        ///< empty: built-in skin tone
  /// Camera auto white balance and exposure: time constant (s) with which the camera's gains
  /// follow the light (0: fixed gains, the light's changes reach the image whole). Adapted,
  /// the channels are balanced and `exposure_compensation` of a brightness change undone.
  double auto_exposure_s = 0;
  double exposure_compensation = 0.7;
  double robot_radius = 0.26;   ///< m, the base's footprint against walls and occluders; 0: none
  double duration_s = 0;        ///< 0: the target's script plus tail_s
  double tail_s = 3;
  BaseParams base;
  OdometryError odom;
  HeadParams head;
};

/// Everything the sensors and the truth say at one frame.
struct SimFrame {
  int64_t index = 0;
  double t = 0;                 ///< s since the start
  cv::Mat image, right, depth;  ///< bgr8 (left camera), bgr8 (stereo only), 32FC1 (z, m)
  cv::Mat ids;                  ///< CV_8UC1, Renderer's pixel ids
  GroundTruth truth;
  OdometryPose odom;
  PanTiltCommand head;          ///< measured angles and rates, rates false
  SimState state;
};

class Simulation {
 public:
  Simulation(World world, SimConfig config);

  /// Commands given now; they act after each channel's delay.
  void command_base(double linear, double angular);
  void command_head(double pan, double tilt, bool rates);
  /// Advances by one camera period.
  void step();
  /// Renders and measures the present instant.
  SimFrame frame() const;

  int64_t index() const { return k_; }
  double time() const;
  double end_time() const;  ///< s, when the run ends
  bool done() const { return time() > end_time() + 1e-6; }  ///< 1 us: stamps are whole ns
  int64_t period_ns() const { return period_ns_; }
  const Intrinsics& intrinsics() const { return k_in_; }
  CameraPose camera_pose() const;
  const World& world() const { return world_; }
  const Base& base() const { return base_; }
  Base& base() { return base_; }  ///< tests: to put the robot somewhere
  const Head& head() const { return head_; }
  std::vector<ScenePerson> people_at(double t) const;
  bool bumped() const { return bumped_; }  ///< the base touched a wall or occluder last step

 private:
  void collide();
  struct Obstacle {
    double x0, y0, x1, y1;  ///< a segment
    double radius = 0;      ///< > 0: a circle of this radius at (x0, y0) instead
  };
  std::vector<Obstacle> obstacles_;
  bool bumped_ = false;
  std::array<double, 3> camera_gain_{1, 1, 1};
  std::array<double, 3> adapted_gain(double t) const;
  World world_;
  SimConfig c_;
  int64_t period_ns_;
  int64_t k_ = 0;
  Intrinsics k_in_;
  std::vector<PersonMotion> motion_;
  std::unique_ptr<Renderer> renderer_;
  Base base_;
  Head head_;
};

/// Converts a frame's data into tether messages' camera info.
CameraInfo camera_info(const Intrinsics& k, const std::string& frame_id);

}  // namespace tether::sim

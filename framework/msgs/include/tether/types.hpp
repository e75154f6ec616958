// The message types shared by the pipelines. Plugins may add their own with
// TETHER_MESSAGE_TYPE. Pixel data is held by cv::Mat, which is itself reference counted:
// a message that wraps a frame never copies its pixels.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "tether/packet.hpp"

namespace tether {

/// Pinhole intrinsics of the camera that made an image.
struct CameraInfo {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::vector<double> distortion;  ///< plumb-bob k1 k2 p1 p2 k3, empty when rectified
  std::string frame_id;
};

/// A camera frame. `encoding` follows ROS names: bgr8, rgb8, mono8, 32FC1.
struct Image {
  cv::Mat pixels;
  std::string encoding = "bgr8";
  CameraInfo camera;
};

/// A rectified stereo pair taken at one instant.
struct StereoPair {
  Image left, right;
  double baseline_m = 0;
};

/// Depth in metres per pixel of the left camera (32FC1, 0 or NaN where unknown).
struct DepthImage {
  cv::Mat depth;
  CameraInfo camera;
};

/// A rectangle in pixels; also the search window fed back from a tracker's prediction.
struct Window {
  cv::Rect2d box;
  bool full_frame = false;  ///< search everywhere (target lost)
};

/// The followed person as seen by a detector or tracker, in image pixels.
struct Target {
  bool present = false;
  cv::Point2d center;  ///< face centre (colour pipeline) or box centre
  double area = 0;     ///< face area in pixels
  cv::Rect2d box;      ///< whole person
  double confidence = 0;
  double depth_m = 0;  ///< 0 when unknown
  int id = 0;
};

/// Where the followed person really is in a frame, for evaluation: from a labelled sequence
/// (otb_source) or a generator (synthetic_person), on its own stream with the stamp of the
/// frame it describes. Tracking messages never carry it.
struct GroundTruth {
  bool present = false;  ///< the frame has a ground-truth box
  cv::Rect2d box;        ///< the whole person (OTB: the labelled box), px
  cv::Point2d center;    ///< true face centre (generated frames) or the box centre, px
  double area = 0;       ///< true face area, px^2; 0 when unknown
  int frame = 0;         ///< 1-based frame number in the sequence; 0 when unknown
};

/// A filter's state x with covariance P; `labels` names the components.
struct StateEstimate {
  Eigen::VectorXd x;
  Eigen::MatrixXd P;
  std::vector<std::string> labels;
  bool predicted_only = false;  ///< no measurement was used this step
};

/// Mobile base command: forward speed (m/s) and turn rate (rad/s).
struct VelocityCommand {
  double linear = 0;
  double angular = 0;
};

/// Camera head command: absolute angles (rad) or rates (rad/s).
struct PanTiltCommand {
  double pan = 0, tilt = 0;
  double pan_rate = 0, tilt_rate = 0;
  bool rates = false;  ///< true: the rate fields are the command
};

/// Planar pose of the base in the odometry frame, with its velocity.
struct OdometryPose {
  double x = 0, y = 0, theta = 0;
  double linear = 0, angular = 0;
};

/// What a person follower is doing (stereo follower, plugins/control follow_supervisor).
enum class FollowMode : int {
  Following = 0,    ///< target seen: PI on its depth and image column
  Replicating = 1,  ///< target unseen: driving along its stored path
  Searching = 2,    ///< at the path's end: turning on the spot
  Stopped = 3,      ///< nothing found: following ended
};

/// The follower's mode and what it knows of the target, in the odometry frame.
struct FollowerState {
  FollowMode mode = FollowMode::Following;
  bool target_visible = false;
  double unseen_s = 0;         ///< time since the target was last seen, s
  bool target_known = false;   ///< target_x/y hold a position
  double target_x = 0, target_y = 0;  ///< last observed target position, m
  int path_points = 0;         ///< points of the stored target path
  int path_index = 0;          ///< replicating: the segment being driven
  double searched_rad = 0;     ///< searching: angle turned so far
};

/// A planar path, oldest point first (m, in frame `frame_id`).
struct Path2D {
  std::vector<cv::Point2d> points;
  std::string frame_id = "odom";
};

}  // namespace tether

/// Camera intrinsics on their own stream (a ROS 2 camera_info topic, sensor_msgs/msg/CameraInfo).
TETHER_MESSAGE_TYPE(tether::CameraInfo, "CameraInfo")
TETHER_MESSAGE_TYPE(tether::Image, "Image")
TETHER_MESSAGE_TYPE(tether::StereoPair, "StereoPair")
TETHER_MESSAGE_TYPE(tether::DepthImage, "DepthImage")
TETHER_MESSAGE_TYPE(tether::Window, "Window")
TETHER_MESSAGE_TYPE(tether::Target, "Target")
TETHER_MESSAGE_TYPE(tether::GroundTruth, "GroundTruth")
TETHER_MESSAGE_TYPE(tether::StateEstimate, "StateEstimate")
TETHER_MESSAGE_TYPE(tether::VelocityCommand, "VelocityCommand")
TETHER_MESSAGE_TYPE(tether::PanTiltCommand, "PanTiltCommand")
TETHER_MESSAGE_TYPE(tether::OdometryPose, "OdometryPose")
TETHER_MESSAGE_TYPE(tether::FollowerState, "FollowerState")
TETHER_MESSAGE_TYPE(tether::Path2D, "Path2D")

// The messages of tests/ros2/cdr_vectors.json (made by make_cdr_vectors.js with the npm
// libraries) as tether sees them: for each vector, the packet tether must encode to exactly
// those bytes (when the direction is both ways) and what it must decode them to.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <tether/framework_messages.hpp>
#include <tether/message_registry.hpp>
#include <tether/sonar_scan.hpp>
#include <tether/types.hpp>

namespace ros2_test {

using tether::CodecOptions;
using tether::Packet;
using tether::Ros2Header;

inline constexpr int64_t kStamp = 1700000000123456789;

struct Case {
  std::string name;
  std::string tether_type;
  bool encodes = true;  ///< tether writes this message, byte for byte as npm
  std::string frame;    ///< header.frame_id tether is given
  CodecOptions options;
  std::function<Packet()> make;
  std::function<void(const Packet&, const Ros2Header&)> check;
};

template <class T>
Packet packet(T v) {
  return Packet::of(std::make_shared<const T>(std::move(v)), kStamp);
}

inline cv::Mat mat_of(int rows, int cols, int type, std::vector<uint8_t> bytes) {
  cv::Mat m(rows, cols, type);
  EXPECT_EQ(m.total() * m.elemSize(), bytes.size());
  std::memcpy(m.data, bytes.data(), std::min(bytes.size(), m.total() * m.elemSize()));
  return m;
}

inline std::vector<uint8_t> bytes_of(const cv::Mat& m) {
  const cv::Mat c = m.isContinuous() ? m : m.clone();
  return std::vector<uint8_t>(c.data, c.data + c.total() * c.elemSize());
}

inline std::vector<uint8_t> range(int n, int start = 0) {
  std::vector<uint8_t> v(n);
  for (int i = 0; i < n; ++i) v[i] = static_cast<uint8_t>(start + i);
  return v;
}

inline tether::CameraInfo camera_640() {
  tether::CameraInfo c;
  c.width = 640;
  c.height = 480;
  c.fx = 500;
  c.fy = 510;
  c.cx = 320;
  c.cy = 240;
  c.distortion = {0.1, -0.2, 0.001, 0.002, 0.05};
  c.frame_id = "camera";
  return c;
}

inline std::vector<Case> cases() {
  using namespace tether;
  std::vector<Case> v;
  auto header_is = [](const std::string& frame) {
    return [frame](const Ros2Header& h) {
      EXPECT_EQ(h.stamp_ns, kStamp);
      EXPECT_EQ(h.frame_id, frame);
    };
  };
  auto stamped = [](const Packet& p) { EXPECT_EQ(p.stamp_ns, kStamp); };

  v.push_back({"image_bgr8", "Image", true, "camera", {},
               [] {
                 Image i;
                 i.pixels = mat_of(2, 3, CV_8UC3, range(18));
                 return packet(i);
               },
               [=](const Packet& p, const Ros2Header& h) {
                 header_is("camera")(h);
                 stamped(p);
                 auto i = p.as<Image>();
                 EXPECT_EQ(i->encoding, "bgr8");
                 EXPECT_EQ(i->pixels.type(), CV_8UC3);
                 EXPECT_EQ(bytes_of(i->pixels), range(18));
                 EXPECT_EQ(i->camera.frame_id, "camera");
               }});
  v.push_back({"image_mono8", "Image", true, "camera", {},
               [] {
                 Image i;
                 i.pixels = mat_of(1, 3, CV_8UC1, {10, 20, 30});
                 i.encoding = "mono8";
                 return packet(i);
               },
               [=](const Packet& p, const Ros2Header& h) {
                 header_is("camera")(h);
                 auto i = p.as<Image>();
                 EXPECT_EQ(i->encoding, "mono8");
                 EXPECT_EQ(bytes_of(i->pixels), (std::vector<uint8_t>{10, 20, 30}));
               }});
  v.push_back({"image_rgb8_in", "Image", false, "", {}, nullptr,
               [=](const Packet& p, const Ros2Header& h) {
                 header_is("camera")(h);
                 auto i = p.as<Image>();
                 EXPECT_EQ(i->encoding, "bgr8");  // converted, as tether pipelines take bgr8
                 EXPECT_EQ(bytes_of(i->pixels), (std::vector<uint8_t>{3, 2, 1, 6, 5, 4}));
               }});
  v.push_back({"image_rgb8_padded_in", "Image", false, "", {}, nullptr,
               [=](const Packet& p, const Ros2Header&) {
                 auto i = p.as<Image>();
                 EXPECT_EQ(i->pixels.rows, 2);
                 EXPECT_EQ(bytes_of(i->pixels),
                           (std::vector<uint8_t>{3, 2, 1, 6, 5, 4, 9, 8, 7, 12, 11, 10}));
               }});
  for (const char* name : {"image_mono16_in", "image_mono16_be_in"})
    v.push_back({name, "Image", false, "", {}, nullptr,
                 [=](const Packet& p, const Ros2Header&) {
                   auto i = p.as<Image>();
                   EXPECT_EQ(i->encoding, "mono8");  // cv_bridge's scaling: value / 256
                   EXPECT_EQ(bytes_of(i->pixels), (std::vector<uint8_t>{0x12, 0xff}));
                 }});
  v.push_back({"depth_32fc1", "DepthImage", true, "depth", {},
               [] {
                 DepthImage d;
                 d.depth = (cv::Mat_<float>(2, 2) << 1.5f, 0.f, 2.25f, 10.f);
                 return packet(d);
               },
               [=](const Packet& p, const Ros2Header& h) {
                 header_is("depth")(h);
                 auto d = p.as<DepthImage>();
                 ASSERT_EQ(d->depth.type(), CV_32FC1);
                 EXPECT_EQ(d->depth.at<float>(0, 0), 1.5f);
                 EXPECT_EQ(d->depth.at<float>(1, 1), 10.f);
                 EXPECT_EQ(d->camera.frame_id, "depth");
               }});
  v.push_back({"depth_16uc1_in", "DepthImage", false, "", {}, nullptr,
               [=](const Packet& p, const Ros2Header&) {
                 auto d = p.as<DepthImage>();
                 ASSERT_EQ(d->depth.type(), CV_32FC1);
                 EXPECT_FLOAT_EQ(d->depth.at<float>(0, 0), 1.5f);
                 EXPECT_EQ(d->depth.at<float>(0, 1), 0.f);  // 0: no reading, in both
                 EXPECT_FLOAT_EQ(d->depth.at<float>(0, 2), 65.535f);
                 EXPECT_FLOAT_EQ(d->depth.at<float>(0, 3), 0.001f);
               }});
  v.push_back({"compressed_png_in", "Image", false, "", {}, nullptr,
               [=](const Packet& p, const Ros2Header& h) {
                 header_is("camera")(h);
                 auto i = p.as<Image>();
                 EXPECT_EQ(i->encoding, "bgr8");
                 // The PNG holds RGB (255,0,0) and (0,128,255): BGR in tether.
                 EXPECT_EQ(bytes_of(i->pixels), (std::vector<uint8_t>{0, 0, 255, 255, 128, 0}));
               }});
  v.push_back({"camera_info", "CameraInfo", true, "camera", {},
               [] { return packet(camera_640()); },
               [=](const Packet& p, const Ros2Header& h) {
                 header_is("camera")(h);
                 auto c = p.as<CameraInfo>();
                 const CameraInfo e = camera_640();
                 EXPECT_EQ(c->width, e.width);
                 EXPECT_EQ(c->height, e.height);
                 EXPECT_EQ(c->fx, e.fx);
                 EXPECT_EQ(c->fy, e.fy);
                 EXPECT_EQ(c->cx, e.cx);
                 EXPECT_EQ(c->cy, e.cy);
                 EXPECT_EQ(c->distortion, e.distortion);
                 EXPECT_EQ(c->frame_id, "camera");
               }});
  v.push_back({"detection_present", "Target", true, "camera", {},
               [] {
                 Target t;
                 t.present = true;
                 t.center = {330.5, 120.25};
                 t.depth_m = 2.5;
                 t.box = {300, 100, 40, 120};
                 t.confidence = 0.875;
                 return packet(t);
               },
               [=](const Packet& p, const Ros2Header& h) {
                 header_is("camera")(h);
                 auto t = p.as<Target>();
                 EXPECT_TRUE(t->present);
                 EXPECT_EQ(t->center, cv::Point2d(330.5, 120.25));
                 EXPECT_EQ(t->depth_m, 2.5);
                 EXPECT_EQ(t->box, cv::Rect2d(300, 100, 40, 120));
                 EXPECT_EQ(t->confidence, 0.875);
               }});
  v.push_back({"detection_absent", "Target", true, "camera", {},
               [] {
                 Target t;
                 t.box = {15, 20, 10, 30};
                 return packet(t);
               },
               [=](const Packet& p, const Ros2Header&) {
                 auto t = p.as<Target>();
                 EXPECT_FALSE(t->present);
                 EXPECT_EQ(t->box, cv::Rect2d(15, 20, 10, 30));
               }});
  v.push_back({"detection_classes_in", "Target", false, "", {}, nullptr,
               [=](const Packet& p, const Ros2Header&) {
                 auto t = p.as<Target>();
                 EXPECT_TRUE(t->present);
                 EXPECT_EQ(t->confidence, 0.75);  // the person hypothesis, not the first
                 EXPECT_EQ(t->center, cv::Point2d(100, 200));
                 EXPECT_EQ(t->box, cv::Rect2d(75, 125, 50, 150));
                 EXPECT_EQ(t->depth_m, 0);
               }});
  auto velocity = [] {
    VelocityCommand c;
    c.linear = 1.25;
    c.angular = -0.5;
    return packet(c);
  };
  auto velocity_is = [](const Packet& p) {
    auto c = p.as<VelocityCommand>();
    EXPECT_EQ(c->linear, 1.25);
    EXPECT_EQ(c->angular, -0.5);
  };
  v.push_back({"twist", "VelocityCommand", true, "", {}, velocity,
               [=](const Packet& p, const Ros2Header& h) {
                 velocity_is(p);
                 EXPECT_EQ(p.stamp_ns, 0);  // a Twist has no stamp
                 EXPECT_EQ(h.frame_id, "");
               }});
  v.push_back({"twist_stamped", "VelocityCommand", true, "base_link", {}, velocity,
               [=](const Packet& p, const Ros2Header& h) {
                 header_is("base_link")(h);
                 stamped(p);
                 velocity_is(p);
               }});
  v.push_back({"odometry", "OdometryPose", true, "odom", {},
               [] {
                 OdometryPose o;
                 o.x = 1.5;
                 o.y = -2.25;
                 o.theta = 0.5;
                 o.linear = 0.75;
                 o.angular = 0.125;
                 return packet(o);
               },
               [=](const Packet& p, const Ros2Header& h) {
                 header_is("odom")(h);
                 auto o = p.as<OdometryPose>();
                 EXPECT_EQ(o->x, 1.5);
                 EXPECT_EQ(o->y, -2.25);
                 EXPECT_NEAR(o->theta, 0.5, 1e-15);
                 EXPECT_EQ(o->linear, 0.75);
                 EXPECT_EQ(o->angular, 0.125);
               }});
  v.push_back({"path", "Path2D", true, "", {},
               [] {
                 Path2D path;
                 path.frame_id = "map";
                 path.points = {{0, 0}, {1.5, 0.5}, {3, 1.25}};
                 return packet(path);
               },
               [=](const Packet& p, const Ros2Header& h) {
                 header_is("map")(h);
                 auto path = p.as<Path2D>();
                 EXPECT_EQ(path->frame_id, "map");
                 EXPECT_EQ(path->points,
                           (std::vector<cv::Point2d>{{0, 0}, {1.5, 0.5}, {3, 1.25}}));
               }});
  v.push_back({"joint_state_angles", "PanTiltCommand", true, "head", {},
               [] {
                 PanTiltCommand c;
                 c.pan = 0.25;
                 c.tilt = -0.125;
                 return packet(c);
               },
               [=](const Packet& p, const Ros2Header& h) {
                 header_is("head")(h);
                 auto c = p.as<PanTiltCommand>();
                 EXPECT_FALSE(c->rates);
                 EXPECT_EQ(c->pan, 0.25);
                 EXPECT_EQ(c->tilt, -0.125);
               }});
  v.push_back({"joint_state_rates", "PanTiltCommand", true, "head", {},
               [] {
                 PanTiltCommand c;
                 c.rates = true;
                 c.pan_rate = 0.5;
                 c.tilt_rate = -0.25;
                 return packet(c);
               },
               [=](const Packet& p, const Ros2Header&) {
                 auto c = p.as<PanTiltCommand>();
                 EXPECT_TRUE(c->rates);
                 EXPECT_EQ(c->pan_rate, 0.5);
                 EXPECT_EQ(c->tilt_rate, -0.25);
               }});
  v.push_back({"follower_state", "FollowerState", true, "odom", {},
               [] {
                 FollowerState s;
                 s.mode = FollowMode::Replicating;
                 s.unseen_s = 1.5;
                 s.target_known = true;
                 s.target_x = 2.5;
                 s.target_y = -0.75;
                 s.path_points = 42;
                 s.path_index = 7;
                 return packet(s);
               },
               [=](const Packet& p, const Ros2Header& h) {
                 header_is("odom")(h);
                 auto s = p.as<FollowerState>();
                 EXPECT_EQ(s->mode, FollowMode::Replicating);
                 EXPECT_FALSE(s->target_visible);
                 EXPECT_EQ(s->unseen_s, 1.5);
                 EXPECT_TRUE(s->target_known);
                 EXPECT_EQ(s->target_x, 2.5);
                 EXPECT_EQ(s->target_y, -0.75);
                 EXPECT_EQ(s->path_points, 42);
                 EXPECT_EQ(s->path_index, 7);
                 EXPECT_EQ(s->searched_rad, 0);
               }});
  v.push_back({"state_estimate", "StateEstimate", true, "", {},
               [] {
                 StateEstimate s;
                 s.labels = {"u", "v"};
                 s.x = Eigen::Vector2d(320.5, 240.25);
                 s.P.resize(2, 2);
                 s.P << 4, 0.5, 0.5, 9;
                 s.predicted_only = true;
                 return packet(s);
               },
               [=](const Packet& p, const Ros2Header& h) {
                 header_is("")(h);
                 auto s = p.as<StateEstimate>();
                 EXPECT_EQ(s->labels, (std::vector<std::string>{"u", "v"}));
                 ASSERT_EQ(s->x.size(), 2);
                 EXPECT_EQ(s->x[1], 240.25);
                 ASSERT_EQ(s->P.rows(), 2);
                 EXPECT_EQ(s->P(0, 1), 0.5);
                 EXPECT_EQ(s->P(1, 1), 9);
                 EXPECT_TRUE(s->predicted_only);
               }});
  v.push_back({"window", "Window", true, "camera", {},
               [] {
                 Window w;
                 w.box = {100, 50.5, 64, 128};
                 return packet(w);
               },
               [=](const Packet& p, const Ros2Header& h) {
                 header_is("camera")(h);
                 auto w = p.as<Window>();
                 EXPECT_EQ(w->box, cv::Rect2d(100, 50.5, 64, 128));
                 EXPECT_FALSE(w->full_frame);
               }});
  v.push_back({"ground_truth", "GroundTruth", true, "camera", {},
               [] {
                 GroundTruth g;
                 g.present = true;
                 g.box = {10, 20, 30, 90};
                 g.center = {25, 32.5};
                 g.area = 144;
                 g.frame = 17;
                 return packet(g);
               },
               [=](const Packet& p, const Ros2Header& h) {
                 header_is("camera")(h);
                 auto g = p.as<GroundTruth>();
                 EXPECT_TRUE(g->present);
                 EXPECT_EQ(g->box, cv::Rect2d(10, 20, 30, 90));
                 EXPECT_EQ(g->center, cv::Point2d(25, 32.5));
                 EXPECT_EQ(g->area, 144);
                 EXPECT_EQ(g->frame, 17);
               }});
  v.push_back({"sonar_scan", "SonarScan", true, "odom", {},
               [] {
                 SonarScan s;
                 s.ranges = {1.25, 5, 0.5};
                 s.x = {0.1, 0.12, 0.1};
                 s.y = {0.13, 0, -0.13};
                 s.heading = {1.5708, 0, -1.5708};
                 s.updated = {true, false, true};
                 s.max_range = 5;
                 s.frame_id = "base_link";  // its own frame wins over the publisher's "odom"
                 return packet(s);
               },
               [=](const Packet& p, const Ros2Header& h) {
                 header_is("base_link")(h);
                 auto s = p.as<SonarScan>();
                 EXPECT_EQ(s->ranges, (std::vector<double>{1.25, 5, 0.5}));
                 EXPECT_EQ(s->heading, (std::vector<double>{1.5708, 0, -1.5708}));
                 EXPECT_EQ(s->updated, (std::vector<bool>{true, false, true}));
                 EXPECT_EQ(s->max_range, 5);
                 EXPECT_EQ(s->frame_id, "base_link");
               }});
  return v;
}

/// The ROS 2 form `ros_type` of tether type `tether_type`; fails the test when missing.
inline const tether::Ros2Codec* form(const std::string& tether_type, const std::string& ros_type) {
  tether::register_framework_messages();
  const tether::MessageType* t = tether::MessageRegistry::global().find(tether_type);
  if (!t) {
    ADD_FAILURE() << tether_type << " is not registered";
    return nullptr;
  }
  const tether::Ros2Codec* c = t->ros2_form(ros_type);
  if (!c) ADD_FAILURE() << tether_type << " has no ROS 2 form " << ros_type;
  return c;
}

}  // namespace ros2_test

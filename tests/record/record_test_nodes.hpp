// Test nodes built into the record tests: a source that plays a scripted list of packets on
// one output per framework type, and a sink that keeps every packet it receives.
#pragma once

#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <tether/plugin.hpp>
#include <tether/types.hpp>

namespace rtest {

/// Output index of each type on `rt_script_source` and input index on `rt_collect`.
enum Port {
  kImage, kDepth, kTarget, kWindow, kEstimate, kVelocity, kPanTilt, kOdometry, kTruth, kPorts
};
inline const char* port_name(int p) {
  static const char* names[] = {"image",    "depth",    "target",  "window",  "estimate",
                                "velocity", "pantilt",  "odometry", "truth"};
  return names[p];
}

struct Scripted {
  int64_t stamp_ns;
  int port;
  tether::Packet packet;
};

template <class T>
Scripted scripted(int64_t stamp_ns, int port, T value) {
  return {stamp_ns, port, tether::Packet::of<T>(std::make_shared<const T>(std::move(value)), stamp_ns)};
}

/// What the next run of rt_script_source plays; messages with equal stamps go out together.
inline std::vector<Scripted>& script() {
  static std::vector<Scripted> s;
  return s;
}
/// The source throws after sending this many messages (-1: never).
inline int& fail_after() {
  static int n = -1;
  return n;
}

struct Received {
  int64_t stamp_ns;
  int port;
  tether::Packet packet;
};
inline std::map<std::string, std::vector<Received>>& received() {
  static std::map<std::string, std::vector<Received>> r;
  return r;
}

class ScriptSource : public tether::Node {
 public:
  void declare(tether::Spec& s) override {
    s.doc("test: plays rtest::script()");
    image_ = s.output<tether::Image>("image", "");
    depth_ = s.output<tether::DepthImage>("depth", "");
    target_ = s.output<tether::Target>("target", "");
    window_ = s.output<tether::Window>("window", "");
    estimate_ = s.output<tether::StateEstimate>("estimate", "");
    velocity_ = s.output<tether::VelocityCommand>("velocity", "");
    pantilt_ = s.output<tether::PanTiltCommand>("pantilt", "");
    odometry_ = s.output<tether::OdometryPose>("odometry", "");
    truth_ = s.output<tether::GroundTruth>("truth", "");
  }
  void start(const tether::Params&) override { next_ = 0; }
  void process(tether::Context& ctx) override {
    const auto& sc = script();
    if (next_ >= sc.size()) return ctx.finish();
    const int64_t t = sc[next_].stamp_ns;
    ctx.set_stamp(t);
    for (; next_ < sc.size() && sc[next_].stamp_ns == t; ++next_) {
      if (fail_after() >= 0 && static_cast<int>(next_) >= fail_after())
        throw std::runtime_error("scripted failure");
      const tether::Packet& p = sc[next_].packet;
      switch (sc[next_].port) {
        case kImage: ctx.send(image_, p.as<tether::Image>()); break;
        case kDepth: ctx.send(depth_, p.as<tether::DepthImage>()); break;
        case kTarget: ctx.send(target_, p.as<tether::Target>()); break;
        case kWindow: ctx.send(window_, p.as<tether::Window>()); break;
        case kEstimate: ctx.send(estimate_, p.as<tether::StateEstimate>()); break;
        case kVelocity: ctx.send(velocity_, p.as<tether::VelocityCommand>()); break;
        case kPanTilt: ctx.send(pantilt_, p.as<tether::PanTiltCommand>()); break;
        case kOdometry: ctx.send(odometry_, p.as<tether::OdometryPose>()); break;
        case kTruth: ctx.send(truth_, p.as<tether::GroundTruth>()); break;
        default: break;
      }
    }
  }

 private:
  tether::Output<tether::Image> image_;
  tether::Output<tether::DepthImage> depth_;
  tether::Output<tether::Target> target_;
  tether::Output<tether::Window> window_;
  tether::Output<tether::StateEstimate> estimate_;
  tether::Output<tether::VelocityCommand> velocity_;
  tether::Output<tether::PanTiltCommand> pantilt_;
  tether::Output<tether::OdometryPose> odometry_;
  tether::Output<tether::GroundTruth> truth_;
  size_t next_ = 0;
};

class Collect : public tether::Node {
 public:
  void declare(tether::Spec& s) override {
    s.doc("test: keeps every packet, by node name");
    in_[kImage] = add<tether::Image>(s, kImage);
    in_[kDepth] = add<tether::DepthImage>(s, kDepth);
    in_[kTarget] = add<tether::Target>(s, kTarget);
    in_[kWindow] = add<tether::Window>(s, kWindow);
    in_[kEstimate] = add<tether::StateEstimate>(s, kEstimate);
    in_[kVelocity] = add<tether::VelocityCommand>(s, kVelocity);
    in_[kPanTilt] = add<tether::PanTiltCommand>(s, kPanTilt);
    in_[kOdometry] = add<tether::OdometryPose>(s, kOdometry);
    in_[kTruth] = add<tether::GroundTruth>(s, kTruth);
    s.sync(tether::SyncPolicy::Any);
  }
  void process(tether::Context& ctx) override {
    for (int p = 0; p < kPorts; ++p) {
      const tether::Packet& pkt = ctx.packet(in_[p]);
      if (!pkt.empty()) received()[ctx.node_name()].push_back({pkt.stamp_ns, p, pkt});
    }
  }

 private:
  template <class T>
  static int add(tether::Spec& s, int port) {
    tether::Input<T> in = s.input<T>(port_name(port), "").optional();
    return in.index;
  }
  int in_[kPorts] = {};
};

// Bit-for-bit comparison: -0.0 != 0.0 and NaN == NaN when their bits agree.
inline bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
inline bool same(const cv::Rect2d& a, const cv::Rect2d& b) {
  return same(a.x, b.x) && same(a.y, b.y) && same(a.width, b.width) && same(a.height, b.height);
}
inline bool same(const cv::Mat& a, const cv::Mat& b) {
  if (a.type() != b.type() || a.size() != b.size()) return false;
  for (int r = 0; r < a.rows; ++r)
    if (std::memcmp(a.ptr(r), b.ptr(r), a.cols * a.elemSize()) != 0) return false;
  return true;
}
inline bool same(const tether::CameraInfo& a, const tether::CameraInfo& b) {
  if (a.distortion.size() != b.distortion.size()) return false;
  for (size_t i = 0; i < a.distortion.size(); ++i)
    if (!same(a.distortion[i], b.distortion[i])) return false;
  return a.width == b.width && a.height == b.height && same(a.fx, b.fx) && same(a.fy, b.fy) &&
         same(a.cx, b.cx) && same(a.cy, b.cy) && a.frame_id == b.frame_id;
}
inline bool same(const tether::Image& a, const tether::Image& b) {
  return same(a.pixels, b.pixels) && a.encoding == b.encoding && same(a.camera, b.camera);
}
inline bool same(const tether::DepthImage& a, const tether::DepthImage& b) {
  return same(a.depth, b.depth) && same(a.camera, b.camera);
}
inline bool same(const tether::Target& a, const tether::Target& b) {
  return a.present == b.present && same(a.center.x, b.center.x) && same(a.center.y, b.center.y) &&
         same(a.area, b.area) && same(a.box, b.box) && same(a.confidence, b.confidence) &&
         same(a.depth_m, b.depth_m) && a.id == b.id;
}
inline bool same(const tether::GroundTruth& a, const tether::GroundTruth& b) {
  return a.present == b.present && same(a.box, b.box) && same(a.center.x, b.center.x) &&
         same(a.center.y, b.center.y) && same(a.area, b.area) && a.frame == b.frame;
}
inline bool same(const tether::Window& a, const tether::Window& b) {
  return same(a.box, b.box) && a.full_frame == b.full_frame;
}
inline bool same(const tether::StateEstimate& a, const tether::StateEstimate& b) {
  if (a.x.size() != b.x.size() || a.P.rows() != b.P.rows() || a.P.cols() != b.P.cols())
    return false;
  for (Eigen::Index i = 0; i < a.x.size(); ++i)
    if (!same(a.x(i), b.x(i))) return false;
  for (Eigen::Index i = 0; i < a.P.size(); ++i)
    if (!same(a.P.data()[i], b.P.data()[i])) return false;
  return a.labels == b.labels && a.predicted_only == b.predicted_only;
}
inline bool same(const tether::VelocityCommand& a, const tether::VelocityCommand& b) {
  return same(a.linear, b.linear) && same(a.angular, b.angular);
}
inline bool same(const tether::PanTiltCommand& a, const tether::PanTiltCommand& b) {
  return same(a.pan, b.pan) && same(a.tilt, b.tilt) && same(a.pan_rate, b.pan_rate) &&
         same(a.tilt_rate, b.tilt_rate) && a.rates == b.rates;
}
inline bool same(const tether::OdometryPose& a, const tether::OdometryPose& b) {
  return same(a.x, b.x) && same(a.y, b.y) && same(a.theta, b.theta) && same(a.linear, b.linear) &&
         same(a.angular, b.angular);
}
inline bool same_packet(const tether::Packet& a, const tether::Packet& b) {
  if (std::strcmp(a.type(), b.type()) != 0) return false;
  if (a.is<tether::Image>()) return same(*a.as<tether::Image>(), *b.as<tether::Image>());
  if (a.is<tether::DepthImage>()) return same(*a.as<tether::DepthImage>(), *b.as<tether::DepthImage>());
  if (a.is<tether::Target>()) return same(*a.as<tether::Target>(), *b.as<tether::Target>());
  if (a.is<tether::GroundTruth>())
    return same(*a.as<tether::GroundTruth>(), *b.as<tether::GroundTruth>());
  if (a.is<tether::Window>()) return same(*a.as<tether::Window>(), *b.as<tether::Window>());
  if (a.is<tether::StateEstimate>()) return same(*a.as<tether::StateEstimate>(), *b.as<tether::StateEstimate>());
  if (a.is<tether::VelocityCommand>()) return same(*a.as<tether::VelocityCommand>(), *b.as<tether::VelocityCommand>());
  if (a.is<tether::PanTiltCommand>()) return same(*a.as<tether::PanTiltCommand>(), *b.as<tether::PanTiltCommand>());
  if (a.is<tether::OdometryPose>()) return same(*a.as<tether::OdometryPose>(), *b.as<tether::OdometryPose>());
  return false;
}

/// A script from real data: `frames` OTB Crossing frames (bgr8 PNG-exact, every other one
/// also as mono8 and rgb8), Middlebury depth, OTB truth boxes as Targets and as GroundTruth, and
/// doubles chosen to
/// break a lossy writer (-0, subnormals, NaN, infinities, 1/3).
std::vector<Scripted> make_script(int frames, int64_t t0_ns = 1'000'000'000,
                                  int64_t dt_ns = 33'333'333);

/// Runs a graph of the given YAML text (plugins from the build tree); fails the test on errors.
bool run_graph_yaml(const std::string& yaml, bool deterministic, std::string* error = nullptr);

}  // namespace rtest

#include "record_test_nodes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include <tether/graph.hpp>
#include <tether/registry.hpp>
#include <tether/runtime.hpp>

TETHER_PLUGIN(rtest::ScriptSource, "rt_script_source")
TETHER_PLUGIN(rtest::Collect, "rt_collect")

namespace rtest {

namespace {

std::vector<cv::Rect2d> otb_truth(const std::string& dir) {
  std::ifstream in(dir + "/groundtruth_rect.txt");
  std::vector<cv::Rect2d> boxes;
  std::string line;
  while (std::getline(in, line)) {
    for (char& c : line)
      if (c == ',' || c == '\t') c = ' ';
    std::istringstream ss(line);
    cv::Rect2d r;
    if (ss >> r.x >> r.y >> r.width >> r.height) boxes.push_back(r);
  }
  return boxes;
}

}  // namespace

std::vector<Scripted> make_script(int frames, int64_t t0_ns, int64_t dt_ns) {
  const std::string otb = std::string(TETHER_SHARED_DATA) + "/otb/Crossing";
  const std::vector<cv::Rect2d> truth = otb_truth(otb);
  if (truth.size() < static_cast<size_t>(frames))
    throw std::runtime_error("cannot read " + otb + "/groundtruth_rect.txt");

  tether::CameraInfo cam;
  cam.width = 360;
  cam.height = 240;
  cam.fx = 300.125;
  cam.fy = 300.0 / 3.0;
  cam.cx = 179.5;
  cam.cy = 119.5;
  cam.distortion = {-0.1, 0.01, 1e-310, -0.0, 0.0};
  cam.frame_id = "camera_optical";

  cv::Mat disparity =
      cv::imread(std::string(TETHER_SHARED_DATA) + "/stereo/aloeGT.png", cv::IMREAD_GRAYSCALE);
  if (disparity.empty()) throw std::runtime_error("cannot read stereo/aloeGT.png");
  cv::resize(disparity, disparity, {}, 0.25, 0.25, cv::INTER_NEAREST);
  cv::Mat depth(disparity.size(), CV_32FC1);
  for (int r = 0; r < depth.rows; ++r)
    for (int c = 0; c < depth.cols; ++c) {
      const uchar d = disparity.at<uchar>(r, c);
      depth.at<float>(r, c) = d == 0 ? std::numeric_limits<float>::quiet_NaN() : 700.f * 0.16f / d;
    }

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<Scripted> s;
  for (int i = 0; i < frames; ++i) {
    const int64_t t = t0_ns + i * dt_ns;
    char name[32];
    std::snprintf(name, sizeof name, "/img/%04d.jpg", i + 1);
    cv::Mat bgr = cv::imread(otb + name, cv::IMREAD_COLOR);
    if (bgr.empty()) throw std::runtime_error("cannot read " + otb + name);
    tether::Image img;
    img.pixels = bgr;
    img.camera = cam;
    if (i % 3 == 1) cv::cvtColor(bgr, img.pixels, cv::COLOR_BGR2GRAY), img.encoding = "mono8";
    if (i % 3 == 2) cv::cvtColor(bgr, img.pixels, cv::COLOR_BGR2RGB), img.encoding = "rgb8";
    s.push_back(scripted(t, kImage, img));

    const cv::Rect2d& b = truth[i];
    tether::Target tg;
    tg.present = i % 4 != 3;
    tg.center = {b.x + b.width / 2, b.y + b.height / 3.0};
    tg.area = b.width * b.height / 7.0;
    tg.box = b;
    tg.confidence = 1.0 / (i + 3);
    tg.depth_m = i == 2 ? nan : i == 4 ? -0.0 : 2.5 + i * 0.1;
    tg.id = i % 2;
    s.push_back(scripted(t, kTarget, tg));

    tether::GroundTruth gt;
    gt.present = i % 5 != 4;
    if (gt.present) gt.box = b;
    gt.center = {b.x + b.width / 2, i == 3 ? nan : b.y + b.height / 2};
    gt.area = i == 1 ? -0.0 : b.width * b.height / 7.0;
    gt.frame = i + 1;
    s.push_back(scripted(t, kTruth, gt));

    tether::Window w;
    w.box = {b.x - 10.25, b.y - 1e-300, b.width + 20, b.height * M_PI};
    w.full_frame = i % 5 == 0;
    s.push_back(scripted(t + 1000, kWindow, w));

    tether::StateEstimate e;
    e.x = Eigen::Vector4d(tg.center.x, 0.1 * i, tg.center.y, -1.0 / 3.0);
    e.P = Eigen::Matrix4d::Identity() * (1.0 + i / 7.0);
    e.P(0, 1) = e.P(1, 0) = 1e-17;
    if (i == 3) e.P(3, 3) = inf;
    e.labels = {"X", "Xdot", "Y", "Ydot"};
    e.predicted_only = !tg.present;
    s.push_back(scripted(t + 1000, kEstimate, e));

    tether::PanTiltCommand pt;
    pt.pan = std::sin(i * 0.1);
    pt.tilt = -std::cos(i * 0.1) / 3;
    pt.pan_rate = i * 1e-3;
    pt.tilt_rate = -inf;
    pt.rates = i % 2 == 0;
    s.push_back(scripted(t + 2000, kPanTilt, pt));

    tether::VelocityCommand v;
    v.linear = 0.3 + i / 11.0;
    v.angular = i == 1 ? 5e-324 : -0.2 * i;
    s.push_back(scripted(t + 2000, kVelocity, v));

    tether::OdometryPose o;
    o.x = i * 0.01;
    o.y = -i / 9.0;
    o.theta = 0.7 * i - 3.0;
    o.linear = 0.31;
    o.angular = -1e-8 * i;
    s.push_back(scripted(t + 3000, kOdometry, o));

    if (i % 4 == 0) {
      tether::DepthImage d;
      d.depth = depth;
      d.camera = cam;
      s.push_back(scripted(t + 3000, kDepth, d));
    }
  }
  return s;
}

bool run_graph_yaml(const std::string& yaml, bool deterministic, std::string* error) {
  auto& reg = tether::PluginRegistry::global();
  reg.load_default();
  if (!reg.find("mcap_recorder")) reg.load_directory(TETHER_PLUGIN_DIR);
  tether::Diagnostics d;
  tether::GraphDesc g = tether::load_graph_string(yaml, "test.yaml", d);
  auto graph = d.ok() ? tether::build_graph(g, reg, d) : nullptr;
  if (!graph) {
    if (error) *error = d.format();
    return false;
  }
  tether::Runtime rt(*graph);
  tether::RunOptions o;
  o.deterministic = deterministic;
  tether::RunResult r = rt.run(o);
  if (error) *error = r.error;
  return r.ok;
}

}  // namespace rtest

// graphs/stereo_cnn_follow.yaml end to end, as shipped except for its camera (replaced by a
// stereo_image_source on generated pairs) and its log path: a textured person 2 m ahead of a
// textured wall 6 m away, rendered with the disparities of a 350 px, 0.12 m rig, walks away and
// to the side, then leaves the picture. The graph must track the person (box and depth), drive
// after them, and when they are gone replicate their path and then search.
#include <gtest/gtest.h>
#include <tether/testing.hpp>
#include <tether/types.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>

#include "scratch.hpp"

using namespace tether;
using tether::testing::Harness;
namespace fs = std::filesystem;

namespace {

constexpr int kW = 320, kH = 240;
constexpr double kFx = 350, kBaseline = 0.12;
constexpr int kSeen = 70, kGone = 40;

cv::Mat texture(cv::Size size, int seed, double blur) {
  cv::Mat t(size, CV_8UC3);
  cv::RNG rng(seed);
  rng.fill(t, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(t, t, {0, 0}, blur);
  cv::normalize(t, t, 0, 255, cv::NORM_MINMAX);
  return t;
}

struct Person {
  double x_px, z_m;  ///< left-image column of the box centre, depth
};

// Frame k: the person walks from 2.0 m to 2.6 m and 40 px right, then is gone.
Person person_at(int k) { return {kW / 2.0 + 40.0 * k / kSeen, 2.0 + 0.6 * k / kSeen}; }

cv::Rect person_box(const Person& p) {
  // A 0.45 m x 1.1 m person; its image size shrinks as it walks away.
  const int w = static_cast<int>(std::lround(0.45 * kFx / p.z_m));
  const int h = static_cast<int>(std::lround(1.1 * kFx / p.z_m));
  return {static_cast<int>(std::lround(p.x_px - w / 2.0)), kH / 2 - h / 2, w, h};
}

// A person's look at a given size: head, striped shirt, trousers, all textured.
cv::Mat person_look(cv::Size s) {
  cv::Mat p(s, CV_8UC3, cv::Scalar(40, 40, 40));
  const int head = s.height / 6;
  cv::rectangle(p, {s.width / 4, 0, s.width / 2, head}, cv::Scalar(90, 130, 200), cv::FILLED);
  cv::rectangle(p, {0, head, s.width, s.height / 2 - head}, cv::Scalar(30, 40, 200), cv::FILLED);
  for (int y = head; y < s.height / 2; y += std::max(2, s.height / 24))
    cv::line(p, {0, y}, {s.width, y}, cv::Scalar(230, 230, 40), 1);
  cv::rectangle(p, {0, s.height / 2, s.width, s.height / 2}, cv::Scalar(120, 60, 20), cv::FILLED);
  cv::Mat grain = texture(s, 5, 1.0);
  cv::addWeighted(p, 0.8, grain, 0.2, 0, p);
  return p;
}

void paste(cv::Mat& dst, const cv::Mat& src, cv::Point at) {
  const cv::Rect r = cv::Rect(at, src.size()) & cv::Rect(0, 0, dst.cols, dst.rows);
  if (r.empty()) return;
  src(cv::Rect(r.tl() - at, r.size())).copyTo(dst(r));
}

// Writes left_%03d.png / right_%03d.png; returns the true boxes of the frames with a person.
std::vector<cv::Rect> write_pairs(const std::string& dir) {
  const double bg_z = 6.0;
  const int bg_d = static_cast<int>(std::lround(kFx * kBaseline / bg_z));  // 7 px
  const cv::Mat wall = texture({kW + 64, kH}, 1, 2.0);
  std::vector<cv::Rect> boxes;
  char name[64];
  for (int k = 0; k < kSeen + kGone; ++k) {
    cv::Mat left = wall(cv::Rect(0, 0, kW, kH)).clone();
    cv::Mat right = wall(cv::Rect(bg_d, 0, kW, kH)).clone();  // right(x) = scene(x + d)
    if (k < kSeen) {
      const Person p = person_at(k);
      const cv::Rect b = person_box(p);
      const int d = static_cast<int>(std::lround(kFx * kBaseline / p.z_m));
      const cv::Mat look = person_look(b.size());
      paste(left, look, b.tl());
      paste(right, look, b.tl() - cv::Point(d, 0));
      boxes.push_back(b);
    }
    std::snprintf(name, sizeof name, "/left_%03d.png", k);
    cv::imwrite(dir + name, left);
    std::snprintf(name, sizeof name, "/right_%03d.png", k);
    cv::imwrite(dir + name, right);
  }
  return boxes;
}

// The shipped graph with its camera node replaced and its log in the scratch folder.
std::string follower_graph(const std::string& dir, const std::string& log) {
  std::ifstream in(std::string(TETHER_SOURCE_DIR) + "/graphs/stereo_cnn_follow.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string yaml = ss.str();
  const size_t cam = yaml.find("  cam:\n");
  const size_t next = yaml.find("  depth:\n");
  if (cam == std::string::npos || next == std::string::npos) return "";
  std::ostringstream src;
  src << "  cam:\n    plugin: stereo_image_source\n    params: {left: " << dir
      << "/left_%03d.png, right: " << dir << "/right_%03d.png, count: " << kSeen + kGone
      << ", fps: 30, fx: " << kFx << ", baseline_m: " << kBaseline << "}\n";
  yaml.replace(cam, next - cam, src.str());
  const std::string path = "path: output/stereo_cnn_follow.mcap";
  const size_t at = yaml.find(path);
  if (at == std::string::npos) return "";
  yaml.replace(at, path.size(), "path: " + log);
  // Weights swapped at fixed frames, so that the test repeats exactly (a camera run swaps them
  // whenever the training thread has them).
  const size_t lock = yaml.find("lockstep: false");
  if (lock == std::string::npos) return "";
  yaml.replace(lock, std::string("lockstep: false").size(), "lockstep: true");
  return yaml;
}

}  // namespace

TEST(StereoCnnFollowGraph, TracksFollowsThenReplicatesAndSearches) {
  const std::string dir = tether_test::scratch_path("pairs");
  fs::create_directories(dir);
  const std::vector<cv::Rect> truth = write_pairs(dir);
  const std::string log = tether_test::scratch_path("follow.mcap");
  const std::string yaml = follower_graph(dir, log);
  ASSERT_FALSE(yaml.empty()) << "graphs/stereo_cnn_follow.yaml lost its cam node or log path";

  Harness h = Harness::graph(yaml);
  ASSERT_TRUE(h.run()) << h.error();
  const auto targets = h.outputs<Target>("trk.target");
  const auto states = h.outputs<FollowerState>("sup.state");
  const auto commands = h.outputs<VelocityCommand>("sup.command");
  const RunResult r = h.finish();
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(targets.size(), truth.size() + kGone);
  ASSERT_EQ(states.size(), targets.size());
  ASSERT_EQ(commands.size(), targets.size());

  // Tracking: the box centre within 10 px and the depth within 0.25 m while the person is seen.
  int centred = 0, depth_ok = 0;
  for (size_t k = 0; k < truth.size(); ++k) {
    const auto& t = *targets[k];
    const cv::Point2d c(truth[k].x + truth[k].width / 2.0, truth[k].y + truth[k].height / 2.0);
    if (t.present && std::hypot(t.center.x - c.x, t.center.y - c.y) < 10) ++centred;
    if (t.present && std::abs(t.depth_m - person_at(static_cast<int>(k)).z_m) < 0.25) ++depth_ok;
  }
  std::printf("seen frames: %d centred, %d with depth within 0.25 m, of %zu\n", centred, depth_ok,
              truth.size());
  EXPECT_GE(centred, static_cast<int>(0.9 * truth.size()));
  EXPECT_GE(depth_ok, static_cast<int>(0.8 * truth.size()));

  // Following: the person is beyond D = 1 m and to the right, so forward and turning right
  // (the frames do not turn with the robot, so only on average).
  EXPECT_GT(commands[truth.size() - 5]->linear, 0.2);
  double angular = 0;
  for (size_t k = 10; k < truth.size(); ++k) angular += commands[k]->angular;
  EXPECT_LT(angular / static_cast<double>(truth.size() - 10), -0.02);
  for (size_t k = 5; k < truth.size(); ++k) EXPECT_EQ(states[k]->mode, FollowMode::Following);

  // Gone: the tracker reports absent within its missing-mode time, the supervisor replicates
  // the path after lost_timeout (0.5 s: 15 frames) and searches at its end.
  int absent = 0;
  for (size_t k = truth.size() + 20; k < targets.size(); ++k) absent += !targets[k]->present;
  EXPECT_EQ(absent, kGone - 20);
  std::vector<FollowMode> modes;
  for (const auto& s : states)
    if (modes.empty() || modes.back() != s->mode) modes.push_back(s->mode);
  ASSERT_GE(modes.size(), 2u);
  EXPECT_EQ(modes[0], FollowMode::Following);
  EXPECT_EQ(modes[1], FollowMode::Replicating);
  EXPECT_TRUE(states.back()->target_known);
  EXPECT_GT(states.back()->target_x, 1.5);  // the last sighting lies ahead, in odometry
  EXPECT_GT(fs::file_size(log), 1000u);
}

// pi_follow, odometry_integrator and follow_supervisor as nodes (tether/testing.hpp's
// Harness): hand-computed commands, gains files and bad input, and the follower closed-loop
// with a unicycle robot integrated here, a person walking an L-shaped corridor round a
// corner and out of sight.
#include <gtest/gtest.h>
#include <tether/testing.hpp>
#include <tether/types.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "odometry.hpp"
#include "scratch.hpp"
#include "targets.hpp"

using namespace tether;
using tether::testing::Harness;

namespace {

constexpr int64_t kMs = 1'000'000;

tether::testing::ParamMap params(const std::map<std::string, std::string>& p) {
  tether::testing::ParamMap pm;
  for (const auto& [k, v] : p) pm[k] = ConfigValue::parse_yaml(v);
  return pm;
}

Target seen(double x, double depth) {
  Target t = tether_test::target_at(x, 240);
  t.depth_m = depth;
  return t;
}

/// The message of `err`, or "" when making the node succeeded.
std::string refused(const std::string& plugin, const std::map<std::string, std::string>& p) {
  try {
    Harness h = Harness::node(plugin, params(p));
    h.feed("target", seen(320, 1), 0);
    if (!h.run()) return h.error();
    const RunResult r = h.finish();
    return r.ok ? "" : r.error;
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
}

const std::map<std::string, std::string> kBare = {
    {"kp_distance", "0.5"},      {"ki_distance", "0.1"},       {"kp_column", "0.002"},
    {"ki_column", "0.001"},      {"deadband_m", "0"},          {"deadband_px", "0"},
    {"max_linear_accel", "100"}, {"max_angular_accel", "100"}, {"max_angular", "10"},
    {"default_period", "0.1"},   {"image_width", "640"}};

}  // namespace

TEST(PiFollow, CommandsMatchTheHandComputedPiLaw) {
  Harness h = Harness::node("pi_follow", params(kBare));
  // 100 ms apart: d = 2 m (e = 1), x = 420 px right of Xmid = 320 (e = -100).
  for (int i = 0; i < 3; ++i) h.feed("target", seen(420, 2.0), i * 100 * kMs);
  ASSERT_TRUE(h.run()) << h.error();
  const auto c = h.outputs<VelocityCommand>("command");
  ASSERT_EQ(c.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(c[i]->linear, 0.5 + 0.1 * 0.1 * (i + 1), 1e-12) << i;
    EXPECT_NEAR(c[i]->angular, -0.2 - 0.001 * 10 * (i + 1), 1e-12) << i;  // right: < 0
  }
}

TEST(PiFollow, NanDepthStopsForwardMotionAndAbsentTargetRampsToZero) {
  auto p = kBare;
  p["max_linear_accel"] = "1.0";  // 0.1 m/s per 100 ms
  Harness h = Harness::node("pi_follow", params(p));
  int64_t t = 0;
  for (int i = 0; i < 10; ++i, t += 100 * kMs) h.feed("target", seen(320, 3.0), t);
  h.feed("target", seen(320, std::nan("")), t);
  t += 100 * kMs;
  for (int i = 0; i < 10; ++i, t += 100 * kMs) h.feed("target", tether_test::missed(), t);
  ASSERT_TRUE(h.run()) << h.error();
  const auto c = h.outputs<VelocityCommand>("command");
  ASSERT_EQ(c.size(), 21u);
  EXPECT_NEAR(c[9]->linear, 1.0, 1e-12);   // saturated at max_linear (ramped 0.1 a step)
  EXPECT_NEAR(c[10]->linear, 0.9, 1e-12);  // depth unknown: slowing to 0
  EXPECT_DOUBLE_EQ(c.back()->linear, 0);
  EXPECT_DOUBLE_EQ(c.back()->angular, 0);
}

TEST(PiFollow, GainsFileAndDynamicGains) {
  const std::string f = tether_test::scratch_path("follow_gains.yaml");
  std::ofstream(f) << "distance: {kp: 0.25, ki: 0}\ncolumn: {kp: 0.004, ki: 0}\n";
  auto p = kBare;
  p["gains_file"] = f;
  p["kp_distance"] = "9";
  Harness h = Harness::node("pi_follow", params(p));
  h.feed("target", seen(420, 2.0), 0);
  ASSERT_TRUE(h.run()) << h.error();
  EXPECT_EQ(h.set_param("kp_distance", 0.5), "");  // on top of the file's gains
  h.feed("target", seen(420, 2.0), 100 * kMs);
  ASSERT_TRUE(h.run()) << h.error();
  const auto c = h.outputs<VelocityCommand>("command");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_NEAR(c[0]->linear, 0.25, 1e-12);
  EXPECT_NEAR(c[0]->angular, -0.4, 1e-12);
  EXPECT_NEAR(c[1]->linear, 0.5, 1e-12);
  EXPECT_NEAR(c[1]->angular, -0.4, 1e-12);
  EXPECT_NE(h.set_param("max_linear", -1), "");
}

TEST(PiFollow, BadGainsFilesAndLimitsAreClearErrors) {
  const std::string f = tether_test::scratch_path("bad_gains.yaml");
  std::ofstream(f) << "distance: {kp: 0.25, ki: [1\n";
  std::string e = refused("pi_follow", {{"gains_file", f}});
  EXPECT_NE(e.find(f), std::string::npos) << e;
  EXPECT_NE(e.find("malformed YAML"), std::string::npos) << e;
  std::ofstream(f) << "distance: {kp: 0.25, ki: fast}\ncolumn: {kp: 0.004, ki: 0}\n";
  e = refused("pi_follow", {{"gains_file", f}});
  EXPECT_NE(e.find("'distance.ki' must be a number"), std::string::npos) << e;
  std::ofstream(f) << "speed: {kp: 0.25, ki: 0}\n";
  e = refused("follow_supervisor", {{"gains_file", f}});
  EXPECT_NE(e.find("follow_supervisor needs the 'distance: {kp, ki}' and 'column: {kp, ki}'"),
            std::string::npos)
      << e;
  e = refused("pi_follow", {{"gains_file", "/nonexistent/gains.yaml"}});
  EXPECT_NE(e.find("/nonexistent/gains.yaml: cannot open gains file"), std::string::npos) << e;
  e = refused("pi_follow", {{"max_linear", "-0.5"}});
  EXPECT_NE(e.find("max_linear"), std::string::npos) << e;
  EXPECT_NE(e.find("-0.5"), std::string::npos) << e;
  e = refused("follow_supervisor", {{"max_angular_accel", "-2"}});
  EXPECT_NE(e.find("max_angular_accel"), std::string::npos) << e;
  e = refused("follow_supervisor", {{"history", "0"}});
  EXPECT_NE(e.find("history"), std::string::npos) << e;
}

TEST(PiFollow, CameraInfoOfTheDepthInputSetsXmid) {
  Harness h = Harness::node("pi_follow", params(kBare));
  DepthImage d;
  d.camera.width = 672, d.camera.fx = 350, d.camera.cx = 336;
  h.feed("depth", d, 0);
  h.feed("target", seen(336, 1.0), 0);
  ASSERT_TRUE(h.run()) << h.error();
  const auto c = h.outputs<VelocityCommand>("command");
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(c[0]->angular, 0, 1e-12);  // at cx = 336, not at 640/2
}

TEST(OdometryIntegrator, HoldsEachVelocityUntilTheNextStamp) {
  Harness h = Harness::node("odometry_integrator", params({{"initial_pose", "[1, 0, 0]"}}));
  // 0.5 m/s with 0.25 rad/s for 2*pi s: a quarter circle of radius 2 round (1, 2).
  const int n = 100;
  const double T = 2 * M_PI / n;
  for (int i = 0; i <= n; ++i)
    h.feed("velocity", VelocityCommand{0.5, 0.25}, static_cast<int64_t>(i * T * 1e9));
  ASSERT_TRUE(h.run()) << h.error();
  const auto o = h.outputs<OdometryPose>("odometry");
  ASSERT_EQ(o.size(), static_cast<size_t>(n + 1));
  EXPECT_DOUBLE_EQ(o[0]->x, 1);
  EXPECT_NEAR(o.back()->x, 3, 1e-6);
  EXPECT_NEAR(o.back()->y, 2, 1e-6);
  EXPECT_NEAR(o.back()->theta, M_PI / 2, 1e-6);
  EXPECT_NEAR(std::hypot(o[n / 2]->x - 1, o[n / 2]->y - 2), 2, 1e-9);  // on the circle
  Harness bad = Harness::node("odometry_integrator");
  bad.feed("velocity", VelocityCommand{std::nan(""), 0}, 0);
  EXPECT_FALSE(bad.run());
  EXPECT_NE(bad.error().find("velocity is not finite"), std::string::npos) << bad.error();
}

TEST(FollowSupervisor, NanPoseIsAClearError) {
  Harness h = Harness::node("follow_supervisor");
  h.feed("odometry", OdometryPose{std::nan(""), 0, 0, 0, 0}, 0);
  h.feed("target", seen(320, 2.0), 0);
  EXPECT_FALSE(h.run());
  EXPECT_NE(h.error().find("odometry pose is not finite"), std::string::npos) << h.error();
}

namespace {

/// A corridor along +x that turns left into one along +y at x = 6; the person walks its
/// middle. Its inner wall corner, at (5.7, 0.3), hides the person from a robot still in the
/// first leg once the person has turned it.
struct Corridor {
  static bool blocks(cv::Point2d a, cv::Point2d b) {
    // The inner wall is the quadrant x < 5.7, y > 0.3: the sight line crosses it when its
    // point at x = 5.7 (if it spans that x) is above y = 0.3.
    const double xc = 5.7, yc = 0.3;
    if ((a.x - xc) * (b.x - xc) >= 0) return false;
    const double y = a.y + (b.y - a.y) * (xc - a.x) / (b.x - a.x);
    return y > yc;
  }
};

/// The person: waits at (1.5, 0), walks to (6, 0), turns left and walks up to `stop_y`, at
/// 0.6 m/s; `vanish_after` (s of walking; < 0: never) it is gone (walked through a door).
struct Person {
  double stop_y = 3.0, vanish_after = -1, wait = 1.0, speed = 0.6;
  cv::Point2d at(double t) const {
    const double s = std::max(0.0, t - wait) * speed;
    if (s < 4.5) return {1.5 + s, 0};
    return {6.0, std::min(s - 4.5, stop_y)};
  }
  bool gone(double t) const { return vanish_after >= 0 && t - wait > vanish_after; }
};

/// What a stereo tracker would report: depth along the optical axis and the image column,
/// when the person is in the 90 deg field of view, in range and in line of sight.
Target observe(const OdometryPose& robot, cv::Point2d person, bool gone) {
  const double c = std::cos(robot.theta), s = std::sin(robot.theta);
  const cv::Point2d d = person - cv::Point2d(robot.x, robot.y);
  const double fwd = c * d.x + s * d.y, left = -s * d.x + c * d.y;
  const double fx = 320, cx = 320;  // 640 px, hfov 90 deg
  Target t;
  if (gone || fwd < 0.3 || std::abs(left) > fwd || std::hypot(fwd, left) > 8 ||
      Corridor::blocks({robot.x, robot.y}, person))
    return t;
  t = tether_test::target_at(cx - fx * left / fwd, 240);
  t.depth_m = fwd;
  return t;
}

struct LoopRun {
  std::vector<FollowMode> modes;  ///< each change of mode, in order
  std::vector<OdometryPose> robot;
  std::vector<FollowerState> states;
  std::vector<double> times;
  cv::Point2d last_seen{0, 0};  ///< true person position at the last sighting
  double last_seen_t = -1;
  Path2D last_path;
  double max_v = 0, max_w = 0, max_dv = 0;
};

/// 20 Hz closed loop: the supervisor's command drives a unicycle for 50 ms, whose pose is the
/// next odometry message.
/// `odometry_gain`: the wheel odometry reads distances and turns this many times their true
/// size (the paper: errors under 4% on smooth floors); the robot moves truly.
LoopRun closed_loop(const Person& person, double seconds, double odometry_gain = 1.0) {
  Harness h =
      Harness::node("follow_supervisor", params({{"image_width", "640"}, {"hfov_deg", "90"}}));
  LoopRun r;
  OdometryPose pose, odometry;
  VelocityCommand last;
  const double T = 0.05;
  for (int k = 0; k * T < seconds; ++k) {
    const double t = k * T;
    const int64_t stamp = static_cast<int64_t>(std::llround(t * 1e9)) + kMs;
    const cv::Point2d p = person.at(t);
    const Target target = observe(pose, p, person.gone(t));
    if (target.present) r.last_seen = p, r.last_seen_t = t;
    h.feed("odometry", odometry, stamp);
    h.feed("target", target, stamp);
    if (!h.run()) {
      ADD_FAILURE() << h.error();
      return r;
    }
    const auto cmds = h.outputs<VelocityCommand>("command");
    const auto states = h.outputs<FollowerState>("state");
    const auto paths = h.outputs<Path2D>("path");
    if (cmds.empty() || states.empty() || paths.empty()) {
      ADD_FAILURE() << "no output at step " << k;
      return r;
    }
    const VelocityCommand c = *cmds.back().value;
    const FollowerState st = *states.back().value;
    r.last_path = *paths.back().value;
    h.clear_outputs();
    if (r.modes.empty() || r.modes.back() != st.mode) r.modes.push_back(st.mode);
    r.max_v = std::max(r.max_v, std::abs(c.linear));
    r.max_w = std::max(r.max_w, std::abs(c.angular));
    r.max_dv = std::max(r.max_dv, std::abs(c.linear - last.linear));
    last = c;
    r.states.push_back(st);
    r.times.push_back(t);
    pose = control::integrate_unicycle(pose, c.linear, c.angular, T);
    odometry = control::integrate_unicycle(odometry, c.linear * odometry_gain,
                                           c.angular * odometry_gain, T);
    r.robot.push_back(pose);
  }
  return r;
}

double distance(const OdometryPose& a, cv::Point2d b) { return std::hypot(a.x - b.x, a.y - b.y); }

}  // namespace

TEST(FollowSupervisor, ReplicatesThePathRoundTheCornerThenSearchesAndStops) {
  Person person;
  person.vanish_after = 9.0;  // 0.9 m up the second leg: through a door, never seen again
  const LoopRun r = closed_loop(person, 60);
  ASSERT_FALSE(r.robot.empty());
  const std::vector<FollowMode> expected = {FollowMode::Following, FollowMode::Replicating,
                                            FollowMode::Searching, FollowMode::Stopped};
  ASSERT_EQ(r.modes, expected);
  // Where the search began: within 0.3 m of where the person was last seen.
  size_t search = 0;
  while (r.states[search].mode != FollowMode::Searching) ++search;
  EXPECT_LT(distance(r.robot[search], r.last_seen), 0.3)
      << "robot (" << r.robot[search].x << ", " << r.robot[search].y << "), last seen ("
      << r.last_seen.x << ", " << r.last_seen.y << ")";
  size_t replicate = 0;
  while (r.states[replicate].mode != FollowMode::Replicating) ++replicate;
  std::printf("closed loop: last seen (%.3f, %.3f) at %.2f s; replicating from %.2f s, "
              "searching from %.2f s at %.3f m from it; stopped at %.3f m\n",
              r.last_seen.x, r.last_seen.y, r.last_seen_t, r.times[replicate], r.times[search],
              distance(r.robot[search], r.last_seen), distance(r.robot.back(), r.last_seen));
  // The replicated path went round the corner: the robot reached the second leg.
  EXPECT_GT(r.last_seen.y, 0.1);
  // It turned on the spot through the search angle, then stopped there for good.
  EXPECT_LT(distance(r.robot.back(), r.last_seen), 0.3);
  EXPECT_GE(r.states.back().searched_rad, 2 * M_PI - 1e-6);
  EXPECT_EQ(r.states.back().mode, FollowMode::Stopped);
  EXPECT_TRUE(r.states.back().target_known);
  EXPECT_GE(r.last_path.points.size(), 20u);
  // Speed and acceleration limits held in every mode (defaults: 1.0 m/s, 0.8 m/s^2).
  EXPECT_LE(r.max_v, 1.0 + 1e-9);
  EXPECT_LE(r.max_w, 1.2 + 1e-9);
  EXPECT_LE(r.max_dv, 0.8 * 0.05 + 1e-9);
}

TEST(FollowSupervisor, ReplicationToleratesFourPercentOdometryError) {
  for (double gain : {0.96, 1.04}) {
    Person person;
    person.vanish_after = 9.0;
    const LoopRun r = closed_loop(person, 60, gain);
    ASSERT_FALSE(r.robot.empty());
    ASSERT_EQ(r.modes.back(), FollowMode::Stopped) << gain;
    size_t search = 0;
    while (r.states[search].mode != FollowMode::Searching) ++search;
    std::printf("closed loop, odometry x%.2f: searching at %.3f m from the last sighting\n", gain,
                distance(r.robot[search], r.last_seen));
    EXPECT_LT(distance(r.robot[search], r.last_seen), 0.3) << gain;
  }
}

TEST(FollowSupervisor, FindsThePersonAgainAfterTheCornerAndFollows) {
  Person person;  // walks on up the second leg and stays there
  person.stop_y = 4.0;
  const LoopRun r = closed_loop(person, 40);
  ASSERT_FALSE(r.robot.empty());
  ASSERT_GE(r.modes.size(), 3u);
  EXPECT_EQ(r.modes[0], FollowMode::Following);
  EXPECT_EQ(r.modes[1], FollowMode::Replicating);  // lost behind the corner
  EXPECT_EQ(r.modes.back(), FollowMode::Following);
  EXPECT_EQ(std::count(r.modes.begin(), r.modes.end(), FollowMode::Stopped), 0);
  // Back to following: it ends near D = 1 m from the person, in the second leg. The distance
  // integral that let it keep pace with the walking person carries it past D when the person
  // stops (about 0.25 m with the default gains), and it never reverses by default.
  const cv::Point2d end = person.at(40);
  std::printf("closed loop: found again, ends %.3f m from the person\n",
              distance(r.robot.back(), end));
  EXPECT_GT(distance(r.robot.back(), end), 0.6);
  EXPECT_LT(distance(r.robot.back(), end), 1.2);
  EXPECT_GT(r.robot.back().y, 1.5);
  EXPECT_TRUE(r.states.back().target_visible);
}

TEST(FollowSupervisor, TheDocumentedGraphSnippetRuns) {
  // The snippet of docs/control.md, with the log written to a scratch file.
  std::ifstream doc(std::string(TETHER_SOURCE_DIR) + "/docs/control.md");
  ASSERT_TRUE(doc) << "docs/control.md";
  std::string line, yaml;
  bool in = false;
  while (std::getline(doc, line)) {
    if (line.rfind("# follow_supervisor closed on odometry_integrator", 0) == 0) in = true;
    if (in && line.rfind("```", 0) == 0) break;
    if (in) yaml += line + "\n";
  }
  ASSERT_FALSE(yaml.empty()) << "snippet not found in docs/control.md";
  const std::string log_path = tether_test::scratch_path("snippet.mcap");
  const size_t at = yaml.find("output/follow.mcap");
  ASSERT_NE(at, std::string::npos);
  yaml.replace(at, std::string("output/follow.mcap").size(), log_path);

  Harness h = Harness::graph(yaml);
  // Seen 2 m ahead for 1 s, then gone for 6 s: follow, replicate, search.
  for (int k = 0; k < 140; ++k) {
    Target t;
    if (k < 20) t = seen(336, 2.0);
    h.feed("sup.target", t, k * 50 * kMs + 1);
    ASSERT_TRUE(h.run()) << h.error();
  }
  const auto states = h.outputs<FollowerState>("sup.state");
  const auto odom = h.outputs<OdometryPose>("odom.odometry");
  const RunResult r = h.finish();
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(states.size(), 140u);
  ASSERT_EQ(odom.size(), 140u);
  EXPECT_GT(odom.back()->x, 0.5);  // the integrator moved the robot along the commands
  std::vector<FollowMode> modes;
  for (const auto& s : states)
    if (modes.empty() || modes.back() != s->mode) modes.push_back(s->mode);
  ASSERT_GE(modes.size(), 3u);
  EXPECT_EQ(modes[0], FollowMode::Following);
  EXPECT_EQ(modes[1], FollowMode::Replicating);
  EXPECT_EQ(modes[2], FollowMode::Searching);
  EXPECT_TRUE(std::filesystem::file_size(log_path) > 1000) << log_path;
}

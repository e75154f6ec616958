// pan_tilt_pd, base_rotation, face_area_speed, velocity_mux and command_log, each on its own
// (tether/testing.hpp's Harness, inputs fed one message at a time with their stamps), and
// chained in small graphs.
#include <gtest/gtest.h>
#include <tether/testing.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>

#include "scratch.hpp"
#include "targets.hpp"

using namespace tether;
using tether::testing::Harness;
using tether_test::missed;
using tether_test::Stamped;
using tether_test::target_at;
using tether_test::TargetScript;

namespace {

constexpr int64_t kMs = 1'000'000;
const double kDeg = M_PI / 180;

/// What a controller sent, or why it did not run.
template <class Command>
struct Commands {
  bool ok = false;
  std::string error;  ///< invalid parameters, or the node's failure
  std::vector<Command> sent;
};

/// Node `plugin` with `params` (YAML values, as a graph file writes them), `script` fed into
/// `in_port`; what its `command` output sent.
template <class Command, class In>
Commands<Command> run_node(const std::string& plugin, const std::string& in_port,
                           const std::vector<Stamped<In>>& script,
                           const std::map<std::string, std::string>& params) {
  tether::testing::ParamMap pm;
  for (const auto& [k, v] : params) pm[k] = ConfigValue::parse_yaml(v);
  Commands<Command> c;
  std::optional<Harness> h;
  try {
    h.emplace(Harness::node(plugin, pm));
  } catch (const std::invalid_argument& e) {
    c.error = e.what();
    return c;
  }
  tether_test::play(*h, in_port, script);
  const RunResult r = h->finish();
  c.ok = r.ok;
  c.error = r.error;
  for (const auto& m : h->outputs<Command>("command")) c.sent.push_back(*m);
  return c;
}

Commands<PanTiltCommand> pan_tilt(const TargetScript& script,
                                  const std::map<std::string, std::string>& params = {}) {
  return run_node<PanTiltCommand>("pan_tilt_pd", "target", script, params);
}

Commands<VelocityCommand> speed(const TargetScript& script,
                                const std::map<std::string, std::string>& params = {}) {
  return run_node<VelocityCommand>("face_area_speed", "target", script, params);
}

/// n targets at (x, y) with the given face area, 40 ms apart.
TargetScript steady_script(double x, double y, int n, double area = 400) {
  TargetScript script;
  for (int i = 0; i < n; ++i) {
    auto t = target_at(x, y);
    t.area = area;
    script.push_back({i * 40 * kMs, t});
  }
  return script;
}

}  // namespace

TEST(PanTiltPd, FaceAtTheReferenceGivesNoMotion) {
  // 640x480: the reference is (320, 480/5 = 96), 4/5 of the height from the bottom.
  auto r = pan_tilt(steady_script(320, 96, 5));
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.sent.size(), 5u);
  for (const auto& c : r.sent) {
    EXPECT_NEAR(c.pan_rate, 0, 1e-12);
    EXPECT_NEAR(c.tilt_rate, 0, 1e-12);
    EXPECT_TRUE(c.rates);
  }
}

TEST(PanTiltPd, ProportionalStepMatchesThePinholeAngle) {
  // Face 100 px right of and 50 px below the reference; no derivative, no limits.
  auto r = pan_tilt(steady_script(420, 146, 3),
                    {{"kp_pan", "2"}, {"kd_pan", "0"}, {"kp_tilt", "1"}, {"kd_tilt", "0"},
                     {"max_pan_accel", "1000"}, {"max_tilt_accel", "1000"},
                     {"max_pan_rate", "100"}, {"max_tilt_rate", "100"}});
  ASSERT_TRUE(r.ok) << r.error;
  const double fx = 320 / std::tan(48.8 * kDeg / 2), fy = 240 / std::tan(37.6 * kDeg / 2);
  const auto& c = r.sent;
  ASSERT_EQ(c.size(), 3u);
  EXPECT_NEAR(c[0].pan_rate, -2 * std::atan(100 / fx), 1e-9);  // turn right: negative pan
  EXPECT_NEAR(c[0].tilt_rate, -1 * std::atan(50 / fy), 1e-9);  // face low: tilt down
  // The commanded angle integrates the rate over the 40 ms period.
  EXPECT_NEAR(c[1].pan, c[0].pan + c[1].pan_rate * 0.04, 1e-9);
}

TEST(PanTiltPd, RatesRespectSpeedAndAccelerationLimits) {
  // Far right: a large error.
  auto r = pan_tilt(steady_script(630, 96, 40),
                    {{"kp_pan", "50"}, {"max_pan_rate", "0.5"}, {"max_pan_accel", "2.5"}});
  ASSERT_TRUE(r.ok) << r.error;
  const auto& c = r.sent;
  ASSERT_EQ(c.size(), 40u);
  EXPECT_NEAR(c[0].pan_rate, -2.5 / 30, 1e-9);  // first period: accel * default_period
  double prev = 0;
  for (const auto& k : c) {
    EXPECT_LE(std::abs(k.pan_rate), 0.5 + 1e-12);
    EXPECT_LE(std::abs(k.pan_rate - prev), 2.5 * 0.04 + 1e-9);
    prev = k.pan_rate;
  }
  EXPECT_NEAR(c.back().pan_rate, -0.5, 1e-12);
}

TEST(PanTiltPd, StopsAtThePanLimit) {
  auto r = pan_tilt(steady_script(630, 96, 60),
                    {{"kp_pan", "50"}, {"max_pan_accel", "1000"}, {"pan_limits", "[-0.2, 0.2]"}});
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.sent.size(), 60u);
  EXPECT_DOUBLE_EQ(r.sent.back().pan, -0.2);
  EXPECT_DOUBLE_EQ(r.sent.back().pan_rate, 0);
}

TEST(PanTiltPd, LostTargetDeceleratesToRest) {
  TargetScript script;
  for (int i = 0; i < 10; ++i) script.push_back({i * 40 * kMs, target_at(600, 96)});
  for (int i = 10; i < 30; ++i) script.push_back({i * 40 * kMs, missed()});
  auto r = pan_tilt(script, {{"max_pan_accel", "3"}});
  ASSERT_TRUE(r.ok) << r.error;
  const auto& c = r.sent;
  ASSERT_EQ(c.size(), 30u);
  EXPECT_LT(c[9].pan_rate, -0.1);
  EXPECT_GT(c[10].pan_rate, c[9].pan_rate);  // slowing, not jumping to zero
  EXPECT_LE(c[10].pan_rate - c[9].pan_rate, 3 * 0.04 + 1e-9);
  EXPECT_DOUBLE_EQ(c.back().pan_rate, 0);
}

TEST(PanTiltPd, GainsFileOverridesParams) {
  const auto p = std::filesystem::path(tether_test::scratch_path("pt_gains.yaml"));
  std::ofstream(p) << "pan: {kp: 0.5, kd: 0}\ntilt: {kp: 0.0, kd: 0}\n";
  auto r = pan_tilt(steady_script(420, 96, 2),
                    {{"gains_file", p.string()}, {"kp_pan", "9"}, {"max_pan_accel", "1000"},
                     {"max_pan_rate", "100"}});
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_FALSE(r.sent.empty());
  const double fx = 320 / std::tan(48.8 * kDeg / 2);
  EXPECT_NEAR(r.sent[0].pan_rate, -0.5 * std::atan(100 / fx), 1e-9);

  r = pan_tilt(steady_script(420, 96, 2), {{"gains_file", "/nonexistent/g.yaml"}});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("/nonexistent/g.yaml"), std::string::npos) << r.error;
  std::ofstream(p) << "rotation: {kp: 1, ki: 0}\n";
  r = pan_tilt(steady_script(420, 96, 2), {{"gains_file", p.string()}});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("'pan' and 'tilt'"), std::string::npos) << r.error;
}

TEST(FaceAreaSpeed, DrivesTowardASmallFaceAndNeverReverses) {
  // Face area a quarter of the reference: twice as far, error sqrt(4) - 1 = 1.
  auto r = speed(steady_script(320, 96, 3, 100),
                 {{"ref_area", "400"}, {"kp", "0.1"}, {"ki", "0"}, {"max_linear_accel", "100"}});
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.sent.size(), 3u);
  EXPECT_NEAR(r.sent[0].linear, 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(r.sent[0].angular, 0);

  r = speed(steady_script(320, 96, 3, 1600), {{"ref_area", "400"}});  // too close
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.sent.size(), 3u);
  for (const auto& v : r.sent) EXPECT_DOUBLE_EQ(v.linear, 0);
}

TEST(FaceAreaSpeed, DerivativeAddsThePersonsRelativeSpeed) {
  // The face shrinks as the person walks away at 0.5 m/s from 1.5 m (area ~ 1/d^2): the error
  // sqrt(ref/area) - 1 = d/1.5 - 1 grows at 0.5/1.5 per second, so kd = 1.5 adds 0.5 m/s once
  // the low-pass has settled; without kd the same error gives kp*e only.
  TargetScript script;
  for (int i = 0; i < 50; ++i) {
    auto t = target_at(320, 96);
    const double d = 1.5 + 0.5 * i * 0.04;
    t.area = 900 * (1.5 / d) * (1.5 / d);
    script.push_back({i * 40 * kMs, t});
  }
  const std::map<std::string, std::string> base = {
      {"ref_area", "900"}, {"kp", "0"}, {"ki", "0"}, {"max_linear", "5"},
      {"max_linear_accel", "100"}, {"deadband", "0"}, {"kd_filter", "0.1"}};
  auto with_kd = base;
  with_kd["kd"] = "1.5";
  auto r0 = speed(script, base), r1 = speed(script, with_kd);
  ASSERT_TRUE(r0.ok && r1.ok) << r0.error << r1.error;
  EXPECT_DOUBLE_EQ(r0.sent.back().linear, 0);
  EXPECT_NEAR(r1.sent.back().linear, 0.5, 0.01);
  EXPECT_DOUBLE_EQ(r1.sent.front().linear, 0);  // no derivative from a single sample
}

TEST(FaceAreaSpeed, TakesTheFirstAreaAsReferenceAndLimitsSpeed) {
  TargetScript script;
  auto near_face = target_at(320, 96);
  near_face.area = 900;
  script.push_back({0, near_face});
  for (int i = 1; i < 60; ++i) {
    auto t = target_at(320, 96);
    t.area = 100;  // walked away: 3x the distance
    script.push_back({i * 40 * kMs, t});
  }
  auto r = speed(script, {{"kp", "1"}, {"ki", "0.2"}, {"max_linear", "0.25"},
                          {"max_linear_accel", "0.5"}});
  ASSERT_TRUE(r.ok) << r.error;
  const auto& v = r.sent;
  ASSERT_EQ(v.size(), 60u);
  EXPECT_DOUBLE_EQ(v[0].linear, 0);            // at the reference
  EXPECT_NEAR(v[1].linear, 0.5 * 0.04, 1e-9);  // acceleration limited
  EXPECT_DOUBLE_EQ(v.back().linear, 0.25);     // speed limited (the paper's 25 cm/s)
}

TEST(BaseRotation, TurnsToCancelThePanWithIntegralAction) {
  // The head held at +0.3 rad (left), 40 ms apart: turn left, Kp*0.3 + Ki*0.3*t, until the
  // 0.6 rad/s limit.
  std::vector<Stamped<PanTiltCommand>> head;
  for (int i = 0; i < 100; ++i) {
    PanTiltCommand c;
    c.pan = 0.3;
    c.rates = true;
    head.push_back({i * 40 * kMs, c});
  }
  auto r = run_node<VelocityCommand>("base_rotation", "pan", head,
                                     {{"kp", "1.0"}, {"ki", "0.5"}, {"max_angular", "0.6"},
                                      {"max_angular_accel", "100.0"}});
  ASSERT_TRUE(r.ok) << r.error;
  const auto& v = r.sent;
  ASSERT_EQ(v.size(), 100u);
  EXPECT_NEAR(v[0].angular, 0.3 + 0.5 * 0.3 * (1.0 / 30), 1e-9);  // first: default period
  EXPECT_NEAR(v[1].angular, v[0].angular + 0.5 * 0.3 * 0.04, 1e-9);  // then the stamps'
  EXPECT_GT(v[10].angular, v[1].angular);
  EXPECT_DOUBLE_EQ(v.back().angular, 0.6);
  EXPECT_DOUBLE_EQ(v.back().linear, 0);
}

TEST(BaseRotation, FollowsPanTiltPdPinnedAtItsLimit) {
  // targets -> pan_tilt_pd (pan pinned at +0.3 rad) -> base_rotation, in one graph.
  auto h = Harness::graph(R"(
nodes:
  head: {plugin: pan_tilt_pd, params: {pan_limits: [0.3, 0.3]}}
  rot: {plugin: base_rotation, params: {kp: 1.0, ki: 0.5, max_angular: 0.6, max_angular_accel: 100.0}}
edges:
  - head.command -> rot.pan
)");
  ASSERT_TRUE(tether_test::play(h, "head.target", steady_script(500, 96, 100))) << h.error();
  ASSERT_TRUE(h.finish().ok) << h.error();
  for (const auto& c : h.outputs<PanTiltCommand>("head.command")) EXPECT_DOUBLE_EQ(c->pan, 0.3);
  const auto v = h.outputs<VelocityCommand>("rot.command");
  ASSERT_EQ(v.size(), 100u);
  EXPECT_NEAR(v[0]->angular, 0.3 + 0.5 * 0.3 * (1.0 / 30), 1e-9);
  EXPECT_GT(v[10]->angular, v[1]->angular);
  EXPECT_DOUBLE_EQ(v.back()->angular, 0.6);
  EXPECT_DOUBLE_EQ(v.back()->linear, 0);
}

TEST(VelocityMux, SendsTheLatestOfEachOnEveryArrival) {
  auto h = Harness::node("velocity_mux", {{"timeout", 0.5}});
  VelocityCommand lin, ang;
  lin.linear = 0.2;
  lin.angular = 9;  // not the linear input's part: ignored
  ang.angular = -0.4;
  ang.linear = 9;
  h.feed("linear", lin, 0);
  ASSERT_TRUE(h.run()) << h.error();
  h.feed("angular", ang, 40 * kMs);
  ASSERT_TRUE(h.run()) << h.error();
  lin.linear = 0.1;
  h.feed("linear", lin, 80 * kMs);
  ASSERT_TRUE(h.run()) << h.error();
  // 1 s without a linear command: it counts as 0, the angular one (0.45 s old) still holds.
  h.feed("angular", ang, 530 * kMs);
  h.feed("angular", ang, 1080 * kMs);
  ASSERT_TRUE(h.finish().ok) << h.error();
  const auto out = h.outputs<VelocityCommand>("command");
  ASSERT_EQ(out.size(), 5u);
  EXPECT_DOUBLE_EQ(out[0]->linear, 0.2);
  EXPECT_DOUBLE_EQ(out[0]->angular, 0);  // no angular command yet
  EXPECT_DOUBLE_EQ(out[1]->linear, 0.2);
  EXPECT_DOUBLE_EQ(out[1]->angular, -0.4);
  EXPECT_DOUBLE_EQ(out[2]->linear, 0.1);
  EXPECT_DOUBLE_EQ(out[2]->angular, -0.4);
  EXPECT_EQ(out[2].stamp_ns, 80 * kMs);
  EXPECT_DOUBLE_EQ(out[3]->linear, 0.1);  // 0.45 s old: fresh
  EXPECT_DOUBLE_EQ(out[4]->linear, 0);    // 1 s old: timed out
  EXPECT_DOUBLE_EQ(out[4]->angular, -0.4);
}

TEST(VelocityMux, CombinesLatestLinearAndAngular) {
  // targets -> pan_tilt_pd -> base_rotation (angular) and face_area_speed (linear) -> mux.
  auto h = Harness::graph(R"(
nodes:
  head: {plugin: pan_tilt_pd}
  rot: {plugin: base_rotation}
  speed: {plugin: face_area_speed, params: {ref_area: 400.0}}
  mux: {plugin: velocity_mux}
edges:
  - head.command -> rot.pan
  - speed.command -> mux.linear
  - rot.command -> mux.angular
)");
  for (const auto& m : steady_script(500, 96, 20, 100)) {  // one target to both, as a fan-out
    h.feed("head.target", m.value, m.stamp_ns);
    h.feed("speed.target", m.value, m.stamp_ns);
    ASSERT_TRUE(h.run()) << h.error();
  }
  ASSERT_TRUE(h.finish().ok) << h.error();
  const auto v = h.outputs<VelocityCommand>("mux.command");
  ASSERT_EQ(v.size(), 40u);  // one per arrival on either input
  EXPECT_GT(v.back()->linear, 0);   // far face: forward
  EXPECT_LT(v.back()->angular, 0);  // face right: pan right, base turns right
}

TEST(CommandLog, WritesCsvAndRejectsUnwritablePaths) {
  std::vector<Stamped<PanTiltCommand>> commands;
  for (int i = 0; i < 4; ++i) {
    PanTiltCommand c;
    c.pan_rate = -0.1 * i;
    c.rates = true;
    commands.push_back({i * 40 * kMs, c});
  }
  auto run_log = [&](const std::string& path) {
    std::string error;
    try {
      auto h = Harness::node("command_log", {{"path", path}});
      tether_test::play(h, "command", commands);
      error = h.finish().error;
    } catch (const std::invalid_argument& e) {
      error = e.what();
    }
    return error;
  };
  const auto p = std::filesystem::path(tether_test::scratch_path("command_log.csv"));
  std::string error = run_log(p.string());
  ASSERT_EQ(error, "");
  std::ifstream in(p);
  std::string line;
  int rows = 0;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("stamp_ns,type,", 0), 0u);
  while (std::getline(in, line)) {
    EXPECT_NE(line.find(",pan_tilt,"), std::string::npos);
    EXPECT_EQ(line.rfind(std::to_string(rows * 40 * kMs) + ",", 0), 0u) << line;  // the stamp
    ++rows;
  }
  EXPECT_EQ(rows, 4);

  error = run_log("/proc/no/such/dir/log.csv");
  EXPECT_NE(error, "");
  EXPECT_NE(error.find("/proc/no/such/dir/log.csv"), std::string::npos) << error;
}

TEST(CommandLog, LogsPanTiltPdCommandsInAGraph) {
  // targets -> pan_tilt_pd -> command_log: what the controller sends is what is logged.
  const auto p = std::filesystem::path(tether_test::scratch_path("command_log_graph.csv"));
  auto h = Harness::graph(R"(
nodes:
  ctl: {plugin: pan_tilt_pd}
  log: {plugin: command_log, params: {path: ")" + p.string() + R"("}}
edges:
  - ctl.command -> log.command
)");
  ASSERT_TRUE(tether_test::play(h, "ctl.target", steady_script(400, 96, 4))) << h.error();
  ASSERT_TRUE(h.finish().ok) << h.error();
  std::ifstream in(p);
  std::string line;
  int rows = 0;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("stamp_ns,type,", 0), 0u);
  while (std::getline(in, line)) {
    EXPECT_NE(line.find(",pan_tilt,"), std::string::npos);
    ++rows;
  }
  EXPECT_EQ(rows, 4);
  EXPECT_EQ(h.outputs<PanTiltCommand>("ctl.command").size(), 4u);
}

// pan_tilt_pd, base_rotation, face_area_speed, velocity_mux and command_log in graphs.
#include <gtest/gtest.h>
#include <tether/graph.hpp>
#include <tether/runtime.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "../filters/scripted_nodes.hpp"
#include "graph_run.hpp"
#include "scratch.hpp"

using namespace tether;
using ttest::missed;
using ttest::records;
using ttest::script;
using ttest::target_at;

namespace {

constexpr int64_t kMs = 1'000'000;
const double kDeg = M_PI / 180;

/// script -> NODE(plugin, params) -> recorder(rec_plugin); returns the run result.
RunResult run_chain(const std::string& plugin, const std::string& in_port,
                    const std::map<std::string, std::string>& params, const std::string& rec) {
  GraphDesc g;
  g.add_node("src", "test_target_script");
  auto& n = g.add_node("ctl", plugin);
  for (const auto& [k, v] : params) n.params[k] = tether::ConfigValue::parse_yaml(v);
  g.add_node("out", rec);
  g.add_edge("src.target", "ctl." + in_port);
  g.add_edge("ctl.command", "out.in");
  records<PanTiltCommand>().clear();
  records<VelocityCommand>().clear();
  return tether_test::run_deterministic(g);
}

std::vector<PanTiltCommand> pan_tilt() {
  std::vector<PanTiltCommand> v;
  for (auto& [s, c] : records<PanTiltCommand>()["out"]) v.push_back(c);
  return v;
}
std::vector<VelocityCommand> velocity() {
  std::vector<VelocityCommand> v;
  for (auto& [s, c] : records<VelocityCommand>()["out"]) v.push_back(c);
  return v;
}

void steady_script(double x, double y, int n, double area = 400) {
  script().clear();
  for (int i = 0; i < n; ++i) {
    auto t = target_at(x, y);
    t.area = area;
    script().push_back({i * 40 * kMs, t});
  }
}

}  // namespace

TEST(PanTiltPd, FaceAtTheReferenceGivesNoMotion) {
  // 640x480: the reference is (320, 480/5 = 96), 4/5 of the height from the bottom.
  steady_script(320, 96, 5);
  auto r = run_chain("pan_tilt_pd", "target", {}, "test_record_pan_tilt");
  ASSERT_TRUE(r.ok) << r.error;
  for (const auto& c : pan_tilt()) {
    EXPECT_NEAR(c.pan_rate, 0, 1e-12);
    EXPECT_NEAR(c.tilt_rate, 0, 1e-12);
    EXPECT_TRUE(c.rates);
  }
}

TEST(PanTiltPd, ProportionalStepMatchesThePinholeAngle) {
  // Face 100 px right of and 50 px below the reference; no derivative, no limits.
  steady_script(420, 146, 3);
  auto r = run_chain("pan_tilt_pd", "target",
                     {{"kp_pan", "2"}, {"kd_pan", "0"}, {"kp_tilt", "1"}, {"kd_tilt", "0"},
                      {"max_pan_accel", "1000"}, {"max_tilt_accel", "1000"},
                      {"max_pan_rate", "100"}, {"max_tilt_rate", "100"}},
                     "test_record_pan_tilt");
  ASSERT_TRUE(r.ok) << r.error;
  const double fx = 320 / std::tan(48.8 * kDeg / 2), fy = 240 / std::tan(37.6 * kDeg / 2);
  const auto c = pan_tilt();
  ASSERT_EQ(c.size(), 3u);
  EXPECT_NEAR(c[0].pan_rate, -2 * std::atan(100 / fx), 1e-9);  // turn right: negative pan
  EXPECT_NEAR(c[0].tilt_rate, -1 * std::atan(50 / fy), 1e-9);  // face low: tilt down
  // The commanded angle integrates the rate over the 40 ms period.
  EXPECT_NEAR(c[1].pan, c[0].pan + c[1].pan_rate * 0.04, 1e-9);
}

TEST(PanTiltPd, RatesRespectSpeedAndAccelerationLimits) {
  steady_script(630, 96, 40);  // far right: a large error
  auto r = run_chain("pan_tilt_pd", "target",
                     {{"kp_pan", "50"}, {"max_pan_rate", "0.5"}, {"max_pan_accel", "2.5"}},
                     "test_record_pan_tilt");
  ASSERT_TRUE(r.ok) << r.error;
  const auto c = pan_tilt();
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
  steady_script(630, 96, 60);
  auto r = run_chain("pan_tilt_pd", "target",
                     {{"kp_pan", "50"}, {"max_pan_accel", "1000"}, {"pan_limits", "[-0.2, 0.2]"}},
                     "test_record_pan_tilt");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_DOUBLE_EQ(pan_tilt().back().pan, -0.2);
  EXPECT_DOUBLE_EQ(pan_tilt().back().pan_rate, 0);
}

TEST(PanTiltPd, LostTargetDeceleratesToRest) {
  script().clear();
  for (int i = 0; i < 10; ++i) script().push_back({i * 40 * kMs, target_at(600, 96)});
  for (int i = 10; i < 30; ++i) script().push_back({i * 40 * kMs, missed()});
  auto r = run_chain("pan_tilt_pd", "target", {{"max_pan_accel", "3"}}, "test_record_pan_tilt");
  ASSERT_TRUE(r.ok) << r.error;
  const auto c = pan_tilt();
  EXPECT_LT(c[9].pan_rate, -0.1);
  EXPECT_GT(c[10].pan_rate, c[9].pan_rate);  // slowing, not jumping to zero
  EXPECT_LE(c[10].pan_rate - c[9].pan_rate, 3 * 0.04 + 1e-9);
  EXPECT_DOUBLE_EQ(c.back().pan_rate, 0);
}

TEST(PanTiltPd, GainsFileOverridesParams) {
  const auto p = std::filesystem::path(tether_test::scratch_path("pt_gains.yaml"));
  std::ofstream(p) << "pan: {kp: 0.5, kd: 0}\ntilt: {kp: 0.0, kd: 0}\n";
  steady_script(420, 96, 2);
  auto r = run_chain("pan_tilt_pd", "target",
                     {{"gains_file", p.string()}, {"kp_pan", "9"}, {"max_pan_accel", "1000"},
                      {"max_pan_rate", "100"}},
                     "test_record_pan_tilt");
  ASSERT_TRUE(r.ok) << r.error;
  const double fx = 320 / std::tan(48.8 * kDeg / 2);
  EXPECT_NEAR(pan_tilt()[0].pan_rate, -0.5 * std::atan(100 / fx), 1e-9);

  r = run_chain("pan_tilt_pd", "target", {{"gains_file", "/nonexistent/g.yaml"}},
                "test_record_pan_tilt");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("/nonexistent/g.yaml"), std::string::npos) << r.error;
  std::ofstream(p) << "rotation: {kp: 1, ki: 0}\n";
  r = run_chain("pan_tilt_pd", "target", {{"gains_file", p.string()}}, "test_record_pan_tilt");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("'pan' and 'tilt'"), std::string::npos) << r.error;
}

TEST(FaceAreaSpeed, DrivesTowardASmallFaceAndNeverReverses) {
  // Face area a quarter of the reference: twice as far, error sqrt(4) - 1 = 1.
  steady_script(320, 96, 3, 100);
  auto r = run_chain("face_area_speed", "target",
                     {{"ref_area", "400"}, {"kp", "0.1"}, {"ki", "0"}, {"max_linear_accel", "100"}},
                     "test_record_velocity");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_NEAR(velocity()[0].linear, 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(velocity()[0].angular, 0);

  steady_script(320, 96, 3, 1600);  // too close
  r = run_chain("face_area_speed", "target", {{"ref_area", "400"}}, "test_record_velocity");
  ASSERT_TRUE(r.ok) << r.error;
  for (const auto& v : velocity()) EXPECT_DOUBLE_EQ(v.linear, 0);
}

TEST(FaceAreaSpeed, TakesTheFirstAreaAsReferenceAndLimitsSpeed) {
  script().clear();
  auto near_face = target_at(320, 96);
  near_face.area = 900;
  script().push_back({0, near_face});
  for (int i = 1; i < 60; ++i) {
    auto t = target_at(320, 96);
    t.area = 100;  // walked away: 3x the distance
    script().push_back({i * 40 * kMs, t});
  }
  auto r = run_chain("face_area_speed", "target",
                     {{"kp", "1"}, {"ki", "0.2"}, {"max_linear", "0.25"},
                      {"max_linear_accel", "0.5"}},
                     "test_record_velocity");
  ASSERT_TRUE(r.ok) << r.error;
  const auto v = velocity();
  EXPECT_DOUBLE_EQ(v[0].linear, 0);  // at the reference
  EXPECT_NEAR(v[1].linear, 0.5 * 0.04, 1e-9);  // acceleration limited
  EXPECT_DOUBLE_EQ(v.back().linear, 0.25);     // speed limited (the paper's 25 cm/s)
}

TEST(BaseRotation, TurnsToCancelThePanWithIntegralAction) {
  // base_rotation takes PanTiltCommand; build script -> pan_tilt_pd -> base_rotation.
  steady_script(500, 96, 100);
  GraphDesc g;
  g.add_node("src", "test_target_script");
  g.add_node("head", "pan_tilt_pd").params["pan_limits"] = tether::ConfigValue::parse_yaml("[0.3, 0.3]");
  auto& rot = g.add_node("rot", "base_rotation");
  rot.params["kp"] = tether::ConfigValue(1.0);
  rot.params["ki"] = tether::ConfigValue(0.5);
  rot.params["max_angular"] = tether::ConfigValue(0.6);
  rot.params["max_angular_accel"] = tether::ConfigValue(100.0);
  g.add_node("out", "test_record_velocity");
  g.add_edge("src.target", "head.target");
  g.add_edge("head.command", "rot.pan");
  g.add_edge("rot.command", "out.in");
  records<VelocityCommand>().clear();
  const RunResult r = tether_test::run_deterministic(g);
  ASSERT_TRUE(r.ok) << r.error;
  const auto v = velocity();
  // Pan pinned at +0.3 rad (left): turn left, Kp*0.3 + Ki*0.3*t, until the 0.6 rad/s limit.
  EXPECT_NEAR(v[0].angular, 0.3 + 0.5 * 0.3 * (1.0 / 30), 1e-9);
  EXPECT_GT(v[10].angular, v[1].angular);
  EXPECT_DOUBLE_EQ(v.back().angular, 0.6);
  EXPECT_DOUBLE_EQ(v.back().linear, 0);
}

TEST(VelocityMux, CombinesLatestLinearAndAngular) {
  steady_script(500, 96, 20, 100);
  GraphDesc g;
  g.add_node("src", "test_target_script");
  g.add_node("head", "pan_tilt_pd");
  g.add_node("rot", "base_rotation");
  g.add_node("speed", "face_area_speed").params["ref_area"] = tether::ConfigValue(400.0);
  g.add_node("mux", "velocity_mux");
  g.add_node("out", "test_record_velocity");
  g.add_edge("src.target", "head.target");
  g.add_edge("head.command", "rot.pan");
  g.add_edge("src.target", "speed.target");
  g.add_edge("speed.command", "mux.linear");
  g.add_edge("rot.command", "mux.angular");
  g.add_edge("mux.command", "out.in");
  records<VelocityCommand>().clear();
  const RunResult r = tether_test::run_deterministic(g);
  ASSERT_TRUE(r.ok) << r.error;
  const auto v = velocity();
  ASSERT_EQ(v.size(), 40u);  // one per arrival on either input
  EXPECT_GT(v.back().linear, 0);   // far face: forward
  EXPECT_LT(v.back().angular, 0);  // face right: pan right, base turns right
}

TEST(CommandLog, WritesCsvAndRejectsUnwritablePaths) {
  auto run_log = [](const std::string& path) {
    GraphDesc g;
    g.add_node("src", "test_target_script");
    g.add_node("ctl", "pan_tilt_pd");
    g.add_node("log", "command_log").params["path"] = tether::ConfigValue(path);
    g.add_edge("src.target", "ctl.target");
    g.add_edge("ctl.command", "log.command");
    return tether_test::run_deterministic(g);
  };
  const auto p = std::filesystem::path(tether_test::scratch_path("command_log.csv"));
  steady_script(400, 96, 4);
  auto r = run_log(p.string());
  ASSERT_TRUE(r.ok) << r.error;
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

  r = run_log("/proc/no/such/dir/log.csv");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("/proc/no/such/dir/log.csv"), std::string::npos) << r.error;
}

// The kalman_cv plugin in a graph: filtered target, state estimate and the predicted window
// under steady tracking, missed detections, irregular stamps and bad parameters.
#include <gtest/gtest.h>
#include <tether/graph.hpp>
#include <tether/runtime.hpp>

#include <filesystem>
#include <fstream>

#include "graph_run.hpp"
#include "scratch.hpp"
#include "scripted_nodes.hpp"

using namespace tether;
using ttest::missed;
using ttest::records;
using ttest::script;
using ttest::target_at;

namespace {

constexpr int64_t kMs = 1'000'000;

struct Outputs {
  RunResult result;
  std::vector<std::pair<int64_t, Target>> targets;
  std::vector<std::pair<int64_t, StateEstimate>> estimates;
  std::vector<std::pair<int64_t, Window>> windows;
};

Outputs run_filter(const std::map<std::string, std::string>& params) {
  GraphDesc g;
  g.add_node("src", "test_target_script");
  auto& kf = g.add_node("kf", "kalman_cv");
  for (const auto& [k, v] : params) kf.params[k] = tether::ConfigValue::parse_yaml(v);
  g.add_node("targets", "test_record_target");
  g.add_node("estimates", "test_record_estimate");
  g.add_node("windows", "test_record_window");
  g.add_edge("src.target", "kf.measurement");
  g.add_edge("kf.target", "targets.in");
  g.add_edge("kf.estimate", "estimates.in");
  g.add_edge("kf.window", "windows.in");
  Outputs o;
  records<Target>().clear();
  records<StateEstimate>().clear();
  records<Window>().clear();
  o.result = tether_test::run_deterministic(g);
  o.targets = records<Target>()["targets"];
  o.estimates = records<StateEstimate>()["estimates"];
  o.windows = records<Window>()["windows"];
  return o;
}

}  // namespace

TEST(KalmanCvNode, SmoothsAndPredictsTheWindowAhead) {
  script().clear();
  for (int i = 0; i < 30; ++i)  // 3 px per 40 ms = 75 px/s to the right
    script().push_back({i * 40 * kMs, target_at(100 + 3.0 * i, 120)});
  auto o = run_filter({{"q", "[100, 100]"}, {"r", "[1, 1]"}, {"window_scale", "2.0"},
                       {"window_sigma", "0"}});
  ASSERT_TRUE(o.result.ok) << o.result.error;
  ASSERT_EQ(o.targets.size(), 30u);
  ASSERT_EQ(o.windows.size(), 30u);
  ASSERT_EQ(o.estimates.size(), 30u);
  const Target& last = o.targets.back().second;
  EXPECT_TRUE(last.present);
  EXPECT_NEAR(last.center.x, 100 + 3.0 * 29, 0.5);
  EXPECT_NEAR(last.center.y, 120, 0.5);
  const StateEstimate& e = o.estimates.back().second;
  ASSERT_EQ(e.x.size(), 4);
  EXPECT_NEAR(e.x(1), 75, 3);
  EXPECT_EQ(e.labels[1], "Xdot");
  // The window is the 40x100 box, doubled, centred where the box will be next frame.
  const Window& w = o.windows.back().second;
  EXPECT_FALSE(w.full_frame);
  EXPECT_NEAR(w.box.width, 80, 1e-9);
  EXPECT_NEAR(w.box.height, 200, 1e-9);
  const double box_cx_next = 100 + 3.0 * 30;      // face x next frame = box centre x
  const double box_cy = 120 - 10 + 50;            // box centre below the face
  EXPECT_NEAR(w.box.x + w.box.width / 2, box_cx_next, 0.6);
  EXPECT_NEAR(w.box.y + w.box.height / 2, box_cy, 0.5);
}

TEST(KalmanCvNode, CoastsThroughMissesThenLosesTheTarget) {
  script().clear();
  int64_t t = 0;
  for (int i = 0; i < 10; ++i, t += 33 * kMs) script().push_back({t, target_at(50 + 2.0 * i, 80)});
  for (int i = 0; i < 4; ++i, t += 33 * kMs) script().push_back({t, missed()});
  auto o = run_filter({{"max_misses", "2"}, {"window_sigma", "3"}});
  ASSERT_TRUE(o.result.ok) << o.result.error;
  ASSERT_EQ(o.targets.size(), 14u);
  // Misses 1 and 2: still present (predicted), estimate marked predicted-only, window grows.
  for (int k : {10, 11}) {
    EXPECT_TRUE(o.targets[k].second.present) << k;
    EXPECT_EQ(o.targets[k].second.confidence, 0) << k;
    EXPECT_GT(o.targets[k].second.center.x, o.targets[k - 1].second.center.x) << k;
    EXPECT_GT(o.windows[k].second.box.width, o.windows[k - 1].second.box.width) << k;
  }
  EXPECT_TRUE(o.estimates.back().second.predicted_only);
  // Miss 3 > max_misses: lost, full-frame search.
  for (int k : {12, 13}) {
    EXPECT_FALSE(o.targets[k].second.present) << k;
    EXPECT_TRUE(o.windows[k].second.full_frame) << k;
  }
  EXPECT_FALSE(o.windows[9].second.full_frame);
}

TEST(KalmanCvNode, FullFrameUntilTheFirstDetection) {
  script().clear();
  script().push_back({0, missed()});
  script().push_back({33 * kMs, missed()});
  script().push_back({66 * kMs, target_at(10, 10)});
  auto o = run_filter({});
  ASSERT_TRUE(o.result.ok) << o.result.error;
  EXPECT_TRUE(o.windows[0].second.full_frame);
  EXPECT_TRUE(o.windows[1].second.full_frame);
  EXPECT_FALSE(o.windows[2].second.full_frame);
  EXPECT_FALSE(o.targets[1].second.present);
  EXPECT_TRUE(o.targets[2].second.present);
  EXPECT_EQ(o.estimates.size(), 1u);
}

TEST(KalmanCvNode, UsesStampsForThePeriod) {
  // 100 px/s at irregular stamps: the velocity follows time, not frame count.
  script().clear();
  const int64_t stamps_ms[] = {0, 30, 70, 90, 160, 200, 210, 290, 330, 400, 480, 500, 560, 640};
  for (int64_t ms : stamps_ms) script().push_back({ms * kMs, target_at(100 + 0.1 * ms, 50)});
  for (const char* gain : {"full", "steady_state"}) {
    auto o = run_filter({{"r", "[0.01, 0.01]"}, {"q", "[1, 1]"}, {"gain", gain},
                         {"initial_velocity_std", "1000"}});
    ASSERT_TRUE(o.result.ok) << o.result.error;
    EXPECT_NEAR(o.estimates.back().second.x(1), 100, 5) << gain;
    EXPECT_NEAR(o.targets.back().second.center.x, 164, 0.5) << gain;
  }
}

TEST(KalmanCvNode, NonFiniteDetectionsAreMisses) {
  script().clear();
  for (int i = 0; i < 5; ++i) script().push_back({i * 33 * kMs, target_at(100, 100)});
  script().push_back({5 * 33 * kMs, target_at(NAN, 100)});
  auto o = run_filter({});
  ASSERT_TRUE(o.result.ok) << o.result.error;
  EXPECT_NEAR(o.targets.back().second.center.x, 100, 1);
  EXPECT_TRUE(o.estimates.back().second.predicted_only);
  EXPECT_TRUE(o.estimates.back().second.x.allFinite());
}

TEST(KalmanCvNode, RestartsAfterALongGap) {
  script().clear();
  script().push_back({0, target_at(10, 10)});
  script().push_back({33 * kMs, target_at(11, 10)});
  script().push_back({5000 * kMs, target_at(300, 200)});  // 5 s later, elsewhere
  auto o = run_filter({{"max_period", "1.0"}});
  ASSERT_TRUE(o.result.ok) << o.result.error;
  EXPECT_DOUBLE_EQ(o.targets.back().second.center.x, 300);  // re-initialised, not blended
  EXPECT_DOUBLE_EQ(o.estimates.back().second.x(1), 0);
}

TEST(KalmanCvNode, GateRejectsJumpsToAnotherFace) {
  script().clear();
  for (int i = 0; i < 15; ++i) script().push_back({i * 33 * kMs, target_at(100, 100)});
  script().push_back({15 * 33 * kMs, target_at(250, 100)});
  auto o = run_filter({{"gate", "13.8"}, {"r", "[4, 4]"}, {"q", "[100, 100]"}});
  ASSERT_TRUE(o.result.ok) << o.result.error;
  EXPECT_NEAR(o.targets.back().second.center.x, 100, 1);
  EXPECT_TRUE(o.estimates.back().second.predicted_only);
}

TEST(KalmanCvNode, ReadsTheModelFile) {
  const auto path = std::filesystem::path(tether_test::scratch_path("kalman_node_model.yaml"));
  std::ofstream(path) << "model: constant_velocity\nq: [1.0e-6, 1.0e-6]\nr: [1.0e6, 1.0e6]\n";
  script().clear();
  for (int i = 0; i < 20; ++i) script().push_back({i * 33 * kMs, target_at(0, 0)});
  script().push_back({20 * 33 * kMs, target_at(50, 0)});
  // Tiny q from the file (not the huge q param): the filter hardly follows the jump.
  auto o = run_filter({{"model_file", path.string()}, {"q", "[1e6, 1e6]"}});
  ASSERT_TRUE(o.result.ok) << o.result.error;
  EXPECT_LT(o.targets.back().second.center.x, 5.0);
}

TEST(KalmanCvNode, BadModelInputsFailWithClearErrors) {
  script().clear();
  script().push_back({0, target_at(0, 0)});
  auto o = run_filter({{"model_file", "/nonexistent/kalman.yaml"}});
  EXPECT_FALSE(o.result.ok);
  EXPECT_NE(o.result.error.find("/nonexistent/kalman.yaml"), std::string::npos) << o.result.error;

  const auto bad = std::filesystem::path(tether_test::scratch_path("kalman_node_bad.yaml"));
  std::ofstream(bad) << "model: constant_velocity\nq: [fast, 1]\nr: [1, 1]\n";
  o = run_filter({{"model_file", bad.string()}});
  EXPECT_FALSE(o.result.ok);
  EXPECT_NE(o.result.error.find("'q' must be a number"), std::string::npos) << o.result.error;

  o = run_filter({{"q", "[1, 2, 3]"}});
  EXPECT_FALSE(o.result.ok);
  EXPECT_NE(o.result.error.find("two values"), std::string::npos) << o.result.error;
}

TEST(KalmanCvNode, RejectsAnUnknownGainModeBeforeRunning) {
  auto& reg = PluginRegistry::global();
  reg.load_default();
  GraphDesc g;
  g.add_node("src", "test_target_script");
  g.add_node("kf", "kalman_cv").params["gain"] = tether::ConfigValue("optimal");
  g.add_edge("src.target", "kf.measurement");
  Diagnostics d;
  EXPECT_FALSE(build_graph(g, reg, d));
  EXPECT_NE(d.format().find("gain"), std::string::npos) << d.format();
}

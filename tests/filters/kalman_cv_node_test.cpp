// The kalman_cv node on its own (tether/testing.hpp's Harness): filtered target, state
// estimate and the predicted window under steady tracking, missed detections, irregular stamps
// and bad parameters. Measurements are fed one at a time with their stamps.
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
using tether::testing::Received;
using tether_test::missed;
using tether_test::target_at;
using tether_test::TargetScript;

namespace {

constexpr int64_t kMs = 1'000'000;

struct Outputs {
  bool ok = false;
  std::string error;  ///< why not: invalid parameters, or the node's failure
  std::vector<Received<Target>> targets;
  std::vector<Received<StateEstimate>> estimates;
  std::vector<Received<Window>> windows;
};

/// kalman_cv with `params` (YAML values, as a graph file writes them), fed `script`.
Outputs run_filter(const TargetScript& script, const std::map<std::string, std::string>& params) {
  tether::testing::ParamMap pm;
  for (const auto& [k, v] : params) pm[k] = ConfigValue::parse_yaml(v);
  Outputs o;
  std::optional<Harness> h;
  try {
    h.emplace(Harness::node("kalman_cv", pm));
  } catch (const std::invalid_argument& e) {  // rejected before running
    o.error = e.what();
    return o;
  }
  tether_test::play(*h, "measurement", script);
  const RunResult r = h->finish();
  o.ok = r.ok;
  o.error = r.error;
  o.targets = h->outputs<Target>("target");
  o.estimates = h->outputs<StateEstimate>("estimate");
  o.windows = h->outputs<Window>("window");
  return o;
}

}  // namespace

TEST(KalmanCvNode, SmoothsAndPredictsTheWindowAhead) {
  TargetScript script;
  for (int i = 0; i < 30; ++i)  // 3 px per 40 ms = 75 px/s to the right
    script.push_back({i * 40 * kMs, target_at(100 + 3.0 * i, 120)});
  auto o = run_filter(script, {{"q", "[100, 100]"}, {"r", "[1, 1]"}, {"window_scale", "2.0"},
                       {"window_sigma", "0"}});
  ASSERT_TRUE(o.ok) << o.error;
  ASSERT_EQ(o.targets.size(), 30u);
  ASSERT_EQ(o.windows.size(), 30u);
  ASSERT_EQ(o.estimates.size(), 30u);
  for (int i = 0; i < 30; ++i) {  // one message per output per measurement, with its stamp
    EXPECT_EQ(o.targets[i].stamp_ns, i * 40 * kMs) << i;
    EXPECT_EQ(o.estimates[i].stamp_ns, i * 40 * kMs) << i;
    EXPECT_EQ(o.windows[i].stamp_ns, i * 40 * kMs) << i;
  }
  const Target& last = *o.targets.back();
  EXPECT_TRUE(last.present);
  EXPECT_NEAR(last.center.x, 100 + 3.0 * 29, 0.5);
  EXPECT_NEAR(last.center.y, 120, 0.5);
  const StateEstimate& e = *o.estimates.back();
  ASSERT_EQ(e.x.size(), 4);
  EXPECT_NEAR(e.x(1), 75, 3);
  EXPECT_EQ(e.labels[1], "Xdot");
  // The window is the 40x100 box, doubled, centred where the box will be next frame.
  const Window& w = *o.windows.back();
  EXPECT_FALSE(w.full_frame);
  EXPECT_NEAR(w.box.width, 80, 1e-9);
  EXPECT_NEAR(w.box.height, 200, 1e-9);
  const double box_cx_next = 100 + 3.0 * 30;      // face x next frame = box centre x
  const double box_cy = 120 - 10 + 50;            // box centre below the face
  EXPECT_NEAR(w.box.x + w.box.width / 2, box_cx_next, 0.6);
  EXPECT_NEAR(w.box.y + w.box.height / 2, box_cy, 0.5);
}

TEST(KalmanCvNode, CoastsThroughMissesThenLosesTheTarget) {
  TargetScript script;
  int64_t t = 0;
  for (int i = 0; i < 10; ++i, t += 33 * kMs) script.push_back({t, target_at(50 + 2.0 * i, 80)});
  for (int i = 0; i < 4; ++i, t += 33 * kMs) script.push_back({t, missed()});
  auto o = run_filter(script, {{"max_misses", "2"}, {"window_sigma", "3"}});
  ASSERT_TRUE(o.ok) << o.error;
  ASSERT_EQ(o.targets.size(), 14u);
  // Misses 1 and 2: still present (predicted), estimate marked predicted-only, window grows.
  for (int k : {10, 11}) {
    EXPECT_TRUE(o.targets[k]->present) << k;
    EXPECT_EQ(o.targets[k]->confidence, 0) << k;
    EXPECT_GT(o.targets[k]->center.x, o.targets[k - 1]->center.x) << k;
    EXPECT_GT(o.windows[k]->box.width, o.windows[k - 1]->box.width) << k;
  }
  EXPECT_TRUE(o.estimates.back()->predicted_only);
  // Miss 3 > max_misses: lost, full-frame search.
  for (int k : {12, 13}) {
    EXPECT_FALSE(o.targets[k]->present) << k;
    EXPECT_TRUE(o.windows[k]->full_frame) << k;
  }
  EXPECT_FALSE(o.windows[9]->full_frame);
}

TEST(KalmanCvNode, FullFrameUntilTheFirstDetection) {
  TargetScript script;
  script.push_back({0, missed()});
  script.push_back({33 * kMs, missed()});
  script.push_back({66 * kMs, target_at(10, 10)});
  auto o = run_filter(script, {});
  ASSERT_TRUE(o.ok) << o.error;
  EXPECT_TRUE(o.windows[0]->full_frame);
  EXPECT_TRUE(o.windows[1]->full_frame);
  EXPECT_FALSE(o.windows[2]->full_frame);
  EXPECT_FALSE(o.targets[1]->present);
  EXPECT_TRUE(o.targets[2]->present);
  EXPECT_EQ(o.estimates.size(), 1u);
}

TEST(KalmanCvNode, UsesStampsForThePeriod) {
  // 100 px/s at irregular stamps: the velocity follows time, not frame count.
  TargetScript script;
  const int64_t stamps_ms[] = {0, 30, 70, 90, 160, 200, 210, 290, 330, 400, 480, 500, 560, 640};
  for (int64_t ms : stamps_ms) script.push_back({ms * kMs, target_at(100 + 0.1 * ms, 50)});
  for (const char* gain : {"full", "steady_state"}) {
    auto o = run_filter(script, {{"r", "[0.01, 0.01]"}, {"q", "[1, 1]"}, {"gain", gain},
                         {"initial_velocity_std", "1000"}});
    ASSERT_TRUE(o.ok) << o.error;
    EXPECT_NEAR(o.estimates.back()->x(1), 100, 5) << gain;
    EXPECT_NEAR(o.targets.back()->center.x, 164, 0.5) << gain;
  }
}

TEST(KalmanCvNode, NonFiniteDetectionsAreMisses) {
  TargetScript script;
  for (int i = 0; i < 5; ++i) script.push_back({i * 33 * kMs, target_at(100, 100)});
  script.push_back({5 * 33 * kMs, target_at(NAN, 100)});
  auto o = run_filter(script, {});
  ASSERT_TRUE(o.ok) << o.error;
  EXPECT_NEAR(o.targets.back()->center.x, 100, 1);
  EXPECT_TRUE(o.estimates.back()->predicted_only);
  EXPECT_TRUE(o.estimates.back()->x.allFinite());
}

TEST(KalmanCvNode, RestartsAfterALongGap) {
  TargetScript script;
  script.push_back({0, target_at(10, 10)});
  script.push_back({33 * kMs, target_at(11, 10)});
  script.push_back({5000 * kMs, target_at(300, 200)});  // 5 s later, elsewhere
  auto o = run_filter(script, {{"max_period", "1.0"}});
  ASSERT_TRUE(o.ok) << o.error;
  EXPECT_DOUBLE_EQ(o.targets.back()->center.x, 300);  // re-initialised, not blended
  EXPECT_DOUBLE_EQ(o.estimates.back()->x(1), 0);
}

TEST(KalmanCvNode, GateRejectsJumpsToAnotherFace) {
  TargetScript script;
  for (int i = 0; i < 15; ++i) script.push_back({i * 33 * kMs, target_at(100, 100)});
  script.push_back({15 * 33 * kMs, target_at(250, 100)});
  auto o = run_filter(script, {{"gate", "13.8"}, {"r", "[4, 4]"}, {"q", "[100, 100]"}});
  ASSERT_TRUE(o.ok) << o.error;
  EXPECT_NEAR(o.targets.back()->center.x, 100, 1);
  EXPECT_TRUE(o.estimates.back()->predicted_only);
}

TEST(KalmanCvNode, ReadsTheModelFile) {
  const auto path = std::filesystem::path(tether_test::scratch_path("kalman_node_model.yaml"));
  std::ofstream(path) << "model: constant_velocity\nq: [1.0e-6, 1.0e-6]\nr: [1.0e6, 1.0e6]\n";
  TargetScript script;
  for (int i = 0; i < 20; ++i) script.push_back({i * 33 * kMs, target_at(0, 0)});
  script.push_back({20 * 33 * kMs, target_at(50, 0)});
  // Tiny q from the file (not the huge q param): the filter hardly follows the jump.
  auto o = run_filter(script, {{"model_file", path.string()}, {"q", "[1e6, 1e6]"}});
  ASSERT_TRUE(o.ok) << o.error;
  EXPECT_LT(o.targets.back()->center.x, 5.0);
}

TEST(KalmanCvNode, BadModelInputsFailWithClearErrors) {
  TargetScript script;
  script.push_back({0, target_at(0, 0)});
  auto o = run_filter(script, {{"model_file", "/nonexistent/kalman.yaml"}});
  EXPECT_FALSE(o.ok);
  EXPECT_NE(o.error.find("/nonexistent/kalman.yaml"), std::string::npos) << o.error;

  const auto bad = std::filesystem::path(tether_test::scratch_path("kalman_node_bad.yaml"));
  std::ofstream(bad) << "model: constant_velocity\nq: [fast, 1]\nr: [1, 1]\n";
  o = run_filter(script, {{"model_file", bad.string()}});
  EXPECT_FALSE(o.ok);
  EXPECT_NE(o.error.find("'q' must be a number"), std::string::npos) << o.error;

  // Three values for q: refused, naming q and the two it takes (by start() or, where q is
  // declared with a length, already by the parameter check).
  o = run_filter(script, {{"q", "[1, 2, 3]"}});
  EXPECT_FALSE(o.ok);
  EXPECT_TRUE(o.targets.empty());
  EXPECT_NE(o.error.find("'q'"), std::string::npos) << o.error;
  EXPECT_TRUE(o.error.find("two values") != std::string::npos ||
              o.error.find("expects exactly 2") != std::string::npos)
      << o.error;
}

TEST(KalmanCvNode, RejectsAnUnknownGainModeBeforeRunning) {
  // Rejected by parameter validation, as a graph file would be: no node is started.
  try {
    Harness::node("kalman_cv", {{"gain", "optimal"}});
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gain"), std::string::npos) << e.what();
  }
  auto o = run_filter({{0, target_at(0, 0)}}, {{"gain", "optimal"}});
  EXPECT_FALSE(o.ok);
  EXPECT_TRUE(o.targets.empty());
}

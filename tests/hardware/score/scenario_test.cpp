// The graphs/sim scenarios, closed loop through `tether run --deterministic`, against the goals
// of the simulator issue. Each case runs one scenario graph as shipped (outputs redirected to
// a scratch folder) and reads the JSON summary on its last stdout line. `Short` cases cut the
// walk (CTest, every run); `Full` cases walk it all (label "scenario": make scenarios).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

#include "cli_run.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;

namespace {

struct ScenarioRun {
  int status = -1;
  std::string out;  ///< stdout and stderr
  nlohmann::ordered_json summary;
};

// Runs graphs/sim/NAME.yaml; `extra` adds --set options.
ScenarioRun scenario(const std::string& name, const std::string& extra = "") {
  const fs::path dir = tether_test::scratch_dir() / name;
  fs::create_directories(dir);
  const tether_test::CliRun c = tether_test::run_tether(
      "run graphs/sim/" + name + ".yaml --deterministic --set score.plot=" +
      (dir / "top.png").string() + " --set video.path=" + (dir / "view.avi").string() + " " + extra);
  ScenarioRun r;
  r.status = c.code;
  r.out = c.out + c.err;
  try {
    r.summary = c.last();  // the summary is stdout's last line
  } catch (const std::exception&) {
  }
  EXPECT_TRUE(fs::exists(dir / "top.png")) << "no top-down plot";
  EXPECT_GT(fs::exists(dir / "view.avi") ? fs::file_size(dir / "view.avi") : 0u, 10000u)
      << "no camera video";
  return r;
}

void expect_contract(const nlohmann::ordered_json& j, const std::string& scenario,
                     const std::string& follower) {
  ASSERT_TRUE(j.is_object()) << "no JSON summary line";
  const std::vector<std::string> keys = {"scenario", "follower", "followed_m",
                                         "distance_error_mean_m", "distance_error_max_m",
                                         "replication_error_max_m", "frames",
                                         "realtime_factor", "ended"};
  size_t i = 0;
  for (const auto& [k, v] : j.items()) {
    if (i < keys.size()) EXPECT_EQ(k, keys[i]) << "key " << i;
    ++i;
  }
  EXPECT_EQ(j["scenario"], scenario);
  EXPECT_EQ(j["follower"], follower);
  EXPECT_TRUE(j["ended"] == "success" || j["ended"] == "lost" || j["ended"] == "stopped");
}

// The CNN family is built only where libtorch is installed.
bool cnn_built() { return fs::exists(TETHER_PLUGIN_DIR "/libcnn_tracker.so"); }
#define SKIP_WITHOUT_CNN() \
  if (!cnn_built()) GTEST_SKIP() << "the cnn_tracker plugin is not built (libtorch missing)"

double num(const nlohmann::ordered_json& j, const char* key) { return j[key].get<double>(); }

}  // namespace

#ifndef TETHER_SCENARIO_FULL
// Short versions: the first part of a walk (CTest, every run).

// Colour follower, corridor: the first 25 s of the walk, through its first stop.
TEST(Scenario, CorridorColourShort) {
  ScenarioRun r = scenario("corridor_colour", "--set sim.duration_s=25");
  ASSERT_EQ(r.status, 0) << r.out;
  expect_contract(r.summary, "corridor", "colour");
  EXPECT_EQ(r.summary["ended"], "stopped") << r.summary.dump();  // cut before the end
  EXPECT_GE(num(r.summary, "followed_m"), 18.0) << r.summary.dump();
  EXPECT_LT(num(r.summary, "distance_error_mean_m"), 0.2) << r.summary.dump();
  EXPECT_TRUE(r.summary["replication_error_max_m"].is_null());
  EXPECT_NEAR(r.summary["frames"].get<int>(), 25 * 15, 1);  // frames at 0, 1/15, ... 25 s
}

// Stereo-CNN follower, corners: the first 40 s, round both corners (the person is out of view
// round at least one of them), replicating the person's path and following again.
TEST(Scenario, CornersCnnShort) {
  SKIP_WITHOUT_CNN();
  ScenarioRun r = scenario("corners_cnn", "--set sim.duration_s=40");
  ASSERT_EQ(r.status, 0) << r.out;
  expect_contract(r.summary, "corners", "cnn");
  EXPECT_EQ(r.summary["ended"], "stopped") << r.summary.dump();
  EXPECT_GE(num(r.summary, "followed_m"), 36.0) << r.summary.dump();
  ASSERT_FALSE(r.summary["replication_error_max_m"].is_null()) << "never replicated";
  EXPECT_LE(num(r.summary, "replication_error_max_m"), 0.5) << r.summary.dump();
}

// The same run twice gives the same summary (the deterministic scheduler and a seeded world).
TEST(Scenario, ARunIsReproducible) {
  ScenarioRun a = scenario("distractor_colour", "--set sim.duration_s=6");
  ScenarioRun b = scenario("distractor_colour", "--set sim.duration_s=6");
  ASSERT_EQ(a.status, 0) << a.out;
  for (const char* k : {"followed_m", "distance_error_mean_m", "distance_error_max_m", "frames"})
    EXPECT_EQ(a.summary[k], b.summary[k]) << k;
}

#else
// Full walks, with the goals of the simulator issue (label "scenario": `make scenarios`).

TEST(ScenarioFull, CorridorColourFollowsFiftyMetresWithinTwentyCentimetres) {
  ScenarioRun r = scenario("corridor_colour");
  ASSERT_EQ(r.status, 0) << r.out;
  expect_contract(r.summary, "corridor", "colour");
  EXPECT_EQ(r.summary["ended"], "success") << r.summary.dump();
  EXPECT_GE(num(r.summary, "followed_m"), 50.0) << r.summary.dump();
  EXPECT_LT(num(r.summary, "distance_error_mean_m"), 0.2) << r.summary.dump();
}

TEST(ScenarioFull, CornersCnnReplicatesThePathAndResumes) {
  SKIP_WITHOUT_CNN();
  ScenarioRun r = scenario("corners_cnn");
  ASSERT_EQ(r.status, 0) << r.out;
  expect_contract(r.summary, "corners", "cnn");
  EXPECT_EQ(r.summary["ended"], "success") << r.summary.dump();
  ASSERT_FALSE(r.summary["replication_error_max_m"].is_null()) << "never replicated";
  EXPECT_LE(num(r.summary, "replication_error_max_m"), 0.3) << r.summary.dump();
}

TEST(ScenarioFull, DistractorCnnStaysOnThePerson) {
  SKIP_WITHOUT_CNN();
  ScenarioRun r = scenario("distractor_cnn");
  ASSERT_EQ(r.status, 0) << r.out;
  expect_contract(r.summary, "distractor", "cnn");
  EXPECT_EQ(r.summary["ended"], "success") << r.summary.dump();
}

// The other scenarios: each runs to its end and keeps the summary's contract.
class ScenarioFullRuns : public ::testing::TestWithParam<const char*> {};
TEST_P(ScenarioFullRuns, RunsToTheEnd) {
  const std::string name = GetParam();
  if (name.size() > 4 && name.substr(name.size() - 4) == "_cnn") SKIP_WITHOUT_CNN();
  ScenarioRun r = scenario(name);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto cut = name.rfind('_');
  expect_contract(r.summary, name.substr(0, cut), name.substr(cut + 1));
  RecordProperty("summary", r.summary.dump());
}
INSTANTIATE_TEST_SUITE_P(Scenarios, ScenarioFullRuns,
                         ::testing::Values("corners_colour", "lighting_colour", "occlusion_colour",
                                           "distractor_colour", "corridor_cnn", "lighting_cnn",
                                           "occlusion_cnn"));
#endif

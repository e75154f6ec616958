// The graphs/sim scenarios, closed loop through `tether run --deterministic`, against the goals
// of the simulator issue. Each case runs one scenario graph as shipped (outputs redirected to
// a scratch folder) and reads the JSON summary on its last stdout line. `Short` cases cut the
// walk (CTest, every run); `Full` cases walk it all (label "scenario": make scenarios).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>

#include "scratch.hpp"

namespace fs = std::filesystem;

namespace {

struct Run {
  int status = -1;
  std::string out;  ///< stdout and stderr
  nlohmann::json summary;
};

// Runs graphs/sim/NAME.yaml; `extra` adds --set options.
Run scenario(const std::string& name, const std::string& extra = "") {
  const fs::path dir = tether_test::scratch_dir() / name;
  fs::create_directories(dir);
  const std::string cmd = "cd " TETHER_SOURCE_DIR " && TETHER_PLUGIN_PATH=" TETHER_PLUGIN_DIR
                          " " TETHER_BINARY_DIR "/bin/tether run graphs/sim/" + name +
                          ".yaml --deterministic --set score.plot=" + (dir / "top.png").string() +
                          " --set video.path=" + (dir / "view.avi").string() + " " + extra +
                          " 2>&1";
  Run r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p)) r.out += buf.data();
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  // The summary is the last line on stdout; logs go to stderr, so find the last JSON line.
  std::istringstream lines(r.out);
  for (std::string l; std::getline(lines, l);)
    if (!l.empty() && l.front() == '{') r.summary = nlohmann::json::parse(l, nullptr, false);
  EXPECT_TRUE(fs::exists(dir / "top.png")) << "no top-down plot";
  EXPECT_GT(fs::exists(dir / "view.avi") ? fs::file_size(dir / "view.avi") : 0u, 10000u)
      << "no camera video";
  return r;
}

void expect_contract(const nlohmann::json& j, const std::string& scenario,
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

}  // namespace

// Colour follower, corridor: paper 1's success criterion, 50 m or more without losing the
// person, and a mean distance error under 0.2 m.
TEST(Scenario, CorridorColourShort) {
  Run r = scenario("corridor_colour", "--set sim.duration_s=25");
  ASSERT_EQ(r.status, 0) << r.out;
  expect_contract(r.summary, "corridor", "colour");
  EXPECT_EQ(r.summary["ended"], "stopped") << r.summary.dump();  // cut before the end
  EXPECT_GE(r.summary["followed_m"].get<double>(), 18.0) << r.summary.dump();
  EXPECT_LT(r.summary["distance_error_mean_m"].get<double>(), 0.2) << r.summary.dump();
  EXPECT_TRUE(r.summary["replication_error_max_m"].is_null());
}

TEST(ScenarioFull, CorridorColour) {
  Run r = scenario("corridor_colour");
  ASSERT_EQ(r.status, 0) << r.out;
  expect_contract(r.summary, "corridor", "colour");
  EXPECT_EQ(r.summary["ended"], "success") << r.summary.dump();
  EXPECT_GE(r.summary["followed_m"].get<double>(), 50.0) << r.summary.dump();
  EXPECT_LT(r.summary["distance_error_mean_m"].get<double>(), 0.2) << r.summary.dump();
  EXPECT_GE(r.summary["realtime_factor"].get<double>(), 2.0) << r.summary.dump();
}

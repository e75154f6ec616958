// `tether eval` end to end on the OTB Crossing sequence, with the KCF baseline, and its
// refusals of bad input.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "scratch.hpp"

namespace fs = std::filesystem;

namespace {

struct Output {
  int status = -1;
  std::string out;  // stdout and stderr
  std::string last_line;
};

Output tether(const std::string& args) {
  const std::string cmd = "TETHER_PLUGIN_PATH=" TETHER_PLUGIN_DIR " " TETHER_BINARY_DIR
                          "/bin/tether " + args + " 2>&1";
  Output o;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return o;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p)) o.out += buf.data();
  const int st = pclose(p);
  o.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::istringstream lines(o.out);
  for (std::string l; std::getline(lines, l);)
    if (!l.empty()) o.last_line = l;
  return o;
}

const std::string kCrossing = std::string(TETHER_SHARED_DATA) + "/otb/Crossing";
const std::string kGraph = std::string(TETHER_SOURCE_DIR) + "/graphs/colour_track_video.yaml";

}  // namespace

TEST(EvalCommand, ScoresTheColourGraphAndKcfOnCrossing) {
  const fs::path out = tether_test::scratch_dir() / "eval";
  const Output o = tether("eval --graph " + kGraph + " --sequence " + kCrossing + " --out " +
                          out.string() + " --baseline kcf,csrt");
  ASSERT_EQ(o.status, 0) << o.out;
  EXPECT_NE(o.out.find("kcf: frame 120/120"), std::string::npos) << "progress on stderr";

  const auto j = nlohmann::json::parse(o.last_line);
  EXPECT_EQ(j["sequence"], "Crossing");
  ASSERT_EQ(j["results"].size(), 3u);
  const auto& graph = j["results"][0];
  const auto& kcf = j["results"][1];
  const auto& csrt = j["results"][2];
  EXPECT_EQ(graph["tracker"], "colour_track_video");
  EXPECT_EQ(kcf["tracker"], "kcf");
  for (const auto& r : j["results"]) {
    for (const char* k : {"precision_20", "precision_50", "success_auc", "fps"}) {
      ASSERT_TRUE(r[k].is_number()) << k;
      EXPECT_GE(r[k].get<double>(), 0) << k;
    }
    EXPECT_LE(r["precision_20"].get<double>(), r["precision_50"].get<double>());
    EXPECT_LE(r["success_auc"].get<double>(), 1.0);
    EXPECT_TRUE(r["frames_lost"].is_number_integer());
    EXPECT_GT(r["fps"].get<double>(), 0);
  }
  // Regression guards, measured with OpenCV 4.6: CSRT follows the pedestrian throughout;
  // KCF tracks the first 11 frames, then reports a loss (peak below detect_thresh) and stops.
  EXPECT_GT(csrt["precision_20"].get<double>(), 0.9);
  EXPECT_GT(csrt["success_auc"].get<double>(), 0.5);
  EXPECT_EQ(csrt["frames_lost"], 0);
  EXPECT_GE(kcf["precision_20"].get<double>(), 10.0 / 120);
  EXPECT_GT(kcf["frames_lost"].get<int>(), 0);

  // Per-frame CSV: a header and 120 rows per tracker; plots written.
  std::ifstream csv(out / "per_frame.csv");
  std::string line;
  int rows = 0;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("frame,tracker,present,x,y,w,h", 0), 0u);
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 360);
  EXPECT_GT(fs::file_size(out / "precision.png"), 1000u);
  EXPECT_GT(fs::file_size(out / "success.png"), 1000u);
  EXPECT_TRUE(fs::exists(out / "results.json"));
  // The graph's own recordings were redirected into --out.
  EXPECT_TRUE(fs::exists(out / "csv.csv"));
  EXPECT_TRUE(fs::exists(out / "overlay.avi"));
  // eval feeds the sequence's ground truth to the graph's CSV: its truth columns are filled.
  std::ifstream graph_csv(out / "csv.csv");
  std::string header, first;
  std::getline(graph_csv, header);
  std::getline(graph_csv, first);
  EXPECT_NE(header.find(",has_truth,truth_x,truth_y,truth_w,truth_h"), std::string::npos);
  const std::string truth_columns = ",1,205.000,151.000,17.000,50.000";
  ASSERT_GE(first.size(), truth_columns.size()) << first;
  EXPECT_EQ(first.substr(first.size() - truth_columns.size()), truth_columns) << first;
}

TEST(EvalCommand, BadInputsExitWithCodeTwo) {
  Output o = tether("eval --graph " + kGraph + " --sequence /nonexistent/seq");
  EXPECT_EQ(o.status, 2) << o.out;
  EXPECT_NE(o.out.find("/nonexistent/seq"), std::string::npos) << o.out;

  o = tether("eval --graph " + kGraph + " --sequence " + kCrossing + " --baseline kcf,siamfc");
  EXPECT_EQ(o.status, 2) << o.out;
  EXPECT_NE(o.out.find("unknown baseline tracker 'siamfc'"), std::string::npos) << o.out;

  const fs::path g = tether_test::scratch_dir() / "eval_no_tracker.yaml";
  std::ofstream(g) << "nodes:\n  src: {plugin: otb_source, params: {path: x}}\n"
                    << "  sink: {plugin: null_sink}\n"
                    << "edges:\n  - src.truth -> sink.in\n";
  const fs::path never = tether_test::scratch_dir() / "never";
  o = tether("eval --graph " + g.string() + " --sequence " + kCrossing + " --out " +
             never.string());
  EXPECT_EQ(o.status, 2) << o.out;
  EXPECT_NE(o.out.find("--output NODE.PORT"), std::string::npos) << o.out;
  EXPECT_FALSE(fs::exists(never)) << "a failed eval leaves no empty output folder";

  o = tether("eval --graph " + kGraph + " --sequence " + kCrossing + " --out /proc/tether_eval");
  EXPECT_EQ(o.status, 2) << o.out;
  EXPECT_NE(o.out.find("/proc/tether_eval: cannot create folder"), std::string::npos) << o.out;
}

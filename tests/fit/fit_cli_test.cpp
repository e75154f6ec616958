// `tether fit kalman` / `tether fit gains` as users run them: the JSON contract on the last
// line, the files written, and bad input answered with exit code 2 and FILE:LINE messages.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_run.hpp"
#include "control_laws.hpp"
#include "kalman_cv_model.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;

namespace {

using tether_test::CliRun;
using tether_test::run_tether;
using tether_test::slurp;

const fs::path kDir = tether_test::scratch_dir();

std::string write(const std::string& name, const std::string& text) {
  fs::create_directories(kDir);
  const std::string p = (kDir / name).string();
  std::ofstream(p) << text;
  return p;
}

void expect_bad_input(const std::string& file, const std::string& message) {
  const CliRun r = run_tether("fit kalman " + file + " --out " + (kDir / "bad.yaml").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
}

}  // namespace

TEST(FitKalmanCli, FitsSimulatedDataAndPrintsTheContract) {
  const std::string csv = (kDir / "sim.csv").string(), model = (kDir / "sim.yaml").string();
  ASSERT_EQ(run_tether("fit simulate --samples 3000 --seed 5 --miss 0.05 --jitter 0.2 --out " + csv).code, 0);
  const CliRun r = run_tether("fit kalman " + csv + " --out " + model);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = r.last();
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"q", "r", "q_stderr", "r_stderr", "nis_mean",
                                            "nis_consistent", "rmse_before", "rmse_after",
                                            "samples", "seconds"}));
  EXPECT_EQ(j["q"].size(), 2u);
  EXPECT_TRUE(j["nis_consistent"].get<bool>());
  EXPECT_NEAR(j["q"][0].get<double>(), 2000, 5 * j["q_stderr"][0].get<double>());
  EXPECT_NEAR(j["r"][1].get<double>(), 4, 5 * j["r_stderr"][1].get<double>());
  EXPECT_LE(j["rmse_after"].get<double>(), j["rmse_before"].get<double>());
  // The YAML is kalman_cv's model_file and says what the JSON says.
  const auto m = tether::filters::KalmanCvModel::load_yaml(model);
  EXPECT_NEAR(m.q(0), j["q"][0].get<double>(), 1e-6 * m.q(0));
  EXPECT_TRUE(fs::file_size(kDir / "sim_innovations.png") > 1000);
  EXPECT_TRUE(fs::file_size(kDir / "sim_nis.png") > 1000);
  EXPECT_NE(slurp((kDir / "sim_report.txt").string()).find("one-step-ahead RMSE"), std::string::npos);
  EXPECT_NE(r.err.find("iteration"), std::string::npos);  // progress goes to stderr

  // --evaluate scores the model on other data: same JSON without the stderr fields.
  const std::string other = (kDir / "other.csv").string();
  ASSERT_EQ(run_tether("fit simulate --samples 2000 --seed 9 --out " + other).code, 0);
  const CliRun e = run_tether("fit kalman --model " + model + " --evaluate " + other);
  ASSERT_EQ(e.code, 0) << e.err;
  const auto je = e.last();
  EXPECT_FALSE(je.contains("q_stderr"));
  EXPECT_FALSE(je.contains("r_stderr"));
  EXPECT_EQ(je["samples"].get<int>(), 2000);
  EXPECT_EQ(je["q"], j["q"]);
}

TEST(FitKalmanCli, FitsEthTrajectories) {
  const CliRun r = run_tether("fit kalman " + std::string(TETHER_SHARED_DATA) +
                       "/trajectories/biwi_eth.txt --units m --out " + (kDir / "eth.yaml").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = r.last();
  EXPECT_EQ(j["samples"].get<int>(), 8908);
  for (int i = 0; i < 2; ++i) {
    EXPECT_GT(j["q"][i].get<double>(), 0);
    EXPECT_GT(j["r"][i].get<double>(), 0);
    EXPECT_LT(j["q_stderr"][i].get<double>(), j["q"][i].get<double>());
  }
  // Pedestrians in metres: far better predicted than with kalman_cv's pixel defaults.
  EXPECT_LT(j["rmse_after"].get<double>(), j["rmse_before"].get<double>());
}

TEST(FitKalmanCli, BadInputIsExitCodeTwoWithFileAndLine) {
  const std::string empty = write("empty.csv", "");
  expect_bad_input(empty, empty + ": empty file");
  const std::string cols = write("cols.csv", "id,time,px,py\n1,0,1,2\n");
  expect_bad_input(cols, cols + ":1: missing column 'track'");
  const std::string text = write("text.csv", "track,t,x,y\n1,0,1,2\n1,0.1,1.5,two\n");
  expect_bad_input(text, text + ":3: column 'y': 'two' is not a finite number");
  const std::string one = write("one.csv", "track,t,x,y\n1,0,1,2\n");
  expect_bad_input(one, one + ":2: too few detections to fit: 1 in 1 track(s)");
  const std::string eth = write("one.txt", "780\t1\t8.457\t3.588\n");
  expect_bad_input(eth, eth + ": cannot tell the frame rate");
  const CliRun r = run_tether("fit kalman --evaluate " + one);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--evaluate needs --model"), std::string::npos) << r.err;
}

TEST(FitGainsCli, WritesGainsTheControllersRead) {
  const std::string log = (kDir / "rotation.csv").string(), out = (kDir / "gains.yaml").string();
  ASSERT_EQ(run_tether("fit simulate --channel rotation --K 0.9 --tau 0.3 --delay 0.12 --duration 40 "
                   "--noise 0.01 --out " + log).code, 0);
  const CliRun r = run_tether("fit gains " + log + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = r.last();
  ASSERT_EQ(j["channels"].size(), 1u);
  const auto& c = j["channels"][0];
  EXPECT_EQ(c["channel"], "rotation");
  EXPECT_NEAR(c["tau"].get<double>(), 0.3, 0.03);
  EXPECT_NEAR(c["delay"].get<double>(), 0.12, 0.012);
  EXPECT_LT(c["cost_after"].get<double>(), c["cost_before"].get<double>());
  const auto g = tether::control::GainsFile::load_yaml(out);
  EXPECT_TRUE(g.pan.present && g.tilt.present && g.rotation.present && g.speed.present);
  EXPECT_DOUBLE_EQ(g.rotation.kp, c["gains"]["kp"].get<double>());
  EXPECT_TRUE(fs::file_size(kDir / "gains_rotation_identification.png") > 1000);
  EXPECT_TRUE(fs::file_size(kDir / "gains_rotation_step.png") > 1000);

  const std::string flat = write("flat.csv", "t,command,response\n0,1,0\n0.1,1,0\n");
  const CliRun bad = run_tether("fit gains " + flat + " --channel speed --out " + out);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find(flat + ":3: channel 'speed' has only 2 rows"), std::string::npos) << bad.err;
}

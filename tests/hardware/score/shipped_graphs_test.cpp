// Every graph shipped under graphs/ passes `tether check` (the robot graphs with their real
// drivers, the simulated scenarios with their includes), so a renamed port or parameter in
// a plugin cannot leave a shipped graph broken. Fragments (graphs/sim/followers, worlds) are
// checked through the scenarios that include them.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cli_run.hpp"

namespace fs = std::filesystem;

TEST(ShippedGraphs, EveryGraphPassesTetherCheck) {
  const bool cnn = fs::exists(TETHER_PLUGIN_DIR "/libcnn_tracker.so");
  int checked = 0;
  for (const auto& e : fs::recursive_directory_iterator(TETHER_SOURCE_DIR "/graphs")) {
    const fs::path p = e.path();
    if (p.extension() != ".yaml") continue;
    const std::string s = p.string();
    if (s.find("/followers/") != std::string::npos || s.find("/worlds/") != std::string::npos)
      continue;
    const std::string text = tether_test::slurp(s);
    if (!cnn && (text.find("cnn") != std::string::npos)) continue;  // no libtorch here
    const tether_test::CliRun c = tether_test::run_tether("check " + s);
    EXPECT_EQ(c.code, 0) << s << ":\n" << c.out << c.err;
    ++checked;
  }
  EXPECT_GE(checked, 15);
}

// Every graph shipped under graphs/ passes `tether check` (the robot graphs with their real
// drivers, the simulated scenarios with their includes), so a renamed port or parameter in
// a plugin cannot leave a shipped graph broken. Fragments (graphs/sim/followers, worlds) are
// checked through the scenarios that include them.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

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
    std::string text;
    {
      FILE* f = fopen(s.c_str(), "r");
      ASSERT_NE(f, nullptr) << s;
      std::array<char, 4096> buf{};
      while (fgets(buf.data(), buf.size(), f)) text += buf.data();
      fclose(f);
    }
    if (!cnn && (text.find("cnn") != std::string::npos)) continue;  // no libtorch here
    const std::string cmd = "cd " TETHER_SOURCE_DIR " && TETHER_PLUGIN_PATH=" TETHER_PLUGIN_DIR
                            " " TETHER_BINARY_DIR "/bin/tether check " + s + " 2>&1";
    std::string out;
    FILE* pp = popen(cmd.c_str(), "r");
    ASSERT_NE(pp, nullptr);
    std::array<char, 4096> buf{};
    while (fgets(buf.data(), buf.size(), pp)) out += buf.data();
    const int st = pclose(pp);
    EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << s << ":\n" << out;
    ++checked;
  }
  EXPECT_GE(checked, 15);
}

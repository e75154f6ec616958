// sim_world in a real-time run of build/bin/tether: it paces itself to the wall clock at
// `speedup` sim seconds per second (deterministic runs never wait).
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>

#include "cli_run.hpp"

namespace {

double run_seconds(const std::string& args) {
  const std::string graph = tether_test::scratch_path("sim_rt.yaml");
  std::ofstream(graph) << "nodes:\n"
                          "  sim: {plugin: sim_world, params: {world: " TETHER_SOURCE_DIR
                          "/graphs/sim/worlds/corridor.yaml, width: 64, height: 48, "
                          "duration_s: 1.5}}\n"
                          "  sink: {plugin: null_sink}\n"
                          "edges:\n  - sim.state -> sink.in\n";
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = tether_test::run_tether("run " + graph + " " + args);
  EXPECT_EQ(r.code, 0) << r.err;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST(SimWorldRealTime, PacesToTheWallClockAtItsSpeedup) {
  // 1.5 s of sim time: at least 1.5 s at speedup 1, at least 0.75 s at speedup 2.
  EXPECT_GE(run_seconds(""), 1.5);
  EXPECT_GE(run_seconds("--set sim.speedup=2"), 0.75);
}

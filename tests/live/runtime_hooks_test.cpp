// The runtime hooks the live view stands on (framework): Runtime::live_stats while a graph
// runs, Runtime::set_output_tap / tap_output, and `tether run` extensions (RunExtension).
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include <tether/cli.hpp>
#include <tether/graph.hpp>
#include <tether/runtime.hpp>

namespace {

std::unique_ptr<tether::Graph> ticks(int count, double rate_hz) {
  auto& reg = tether::PluginRegistry::global();
  reg.load_default();
  tether::GraphDesc d;
  auto& clock = d.add_node("clock", "tick_source");
  clock.params["count"] = count;
  clock.params["rate_hz"] = rate_hz;
  d.add_node("relay", "pass_through");
  d.add_node("sink", "null_sink");
  d.add_edge("clock.tick", "relay.in");
  d.add_edge("relay.out", "sink.in");
  tether::Diagnostics diags;
  auto g = tether::build_graph(d, reg, diags);
  EXPECT_TRUE(g) << diags.format();
  return g;
}

}  // namespace

TEST(RuntimeHooks, LiveStatsWhileRunningAndEmptyOtherwise) {
  auto g = ticks(60, 100);  // 0.6 s
  ASSERT_TRUE(g);
  tether::Runtime rt(*g);
  EXPECT_TRUE(rt.live_stats().nodes.empty());
  std::atomic<bool> done{false};
  tether::RunResult seen;
  std::thread watcher([&] {
    while (!done) {
      auto s = rt.live_stats();
      if (!s.nodes.empty() && s.nodes[1].messages > 10) {
        seen = s;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  tether::RunResult r = rt.run({});
  done = true;
  watcher.join();
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(seen.nodes.size(), 3u);
  EXPECT_EQ(seen.nodes[1].name, "relay");
  EXPECT_GT(seen.nodes[1].messages, 10u);
  EXPECT_LT(seen.nodes[1].messages, 60u);  // seen during the run, not after it
  EXPECT_GT(seen.nodes[1].mean_us, 0);
  ASSERT_EQ(seen.edges.size(), 2u);
  EXPECT_EQ(seen.edges[0].from, "clock.tick");
  EXPECT_GT(seen.edges[0].delivered, 10u);
  EXPECT_GT(seen.wall_s, 0.05);
  EXPECT_TRUE(rt.live_stats().nodes.empty());
}

TEST(RuntimeHooks, OutputTapSeesOnlyTheOutputsSwitchedOn) {
  for (bool deterministic : {false, true}) {
    auto g = ticks(20, 1000);
    ASSERT_TRUE(g);
    tether::Runtime rt(*g);
    std::atomic<int> relay_out{0}, clock_tick{0};
    std::atomic<int64_t> last_stamp{0};
    rt.set_output_tap([&](int node, int output, const tether::Packet& p) {
      if (node == rt.graph().find("relay") && output == 0) ++relay_out;
      if (node == rt.graph().find("clock")) ++clock_tick;
      last_stamp = p.stamp_ns;
    });
    rt.tap_output(rt.graph().find("relay"), 0, true);
    tether::RunOptions o;
    o.deterministic = deterministic;
    ASSERT_TRUE(rt.run(o).ok);
    EXPECT_EQ(relay_out.load(), 20);
    EXPECT_EQ(clock_tick.load(), 0);  // not switched on
    EXPECT_NE(last_stamp.load(), 0);
    rt.tap_output(rt.graph().find("relay"), 0, false);
    relay_out = 0;
    ASSERT_TRUE(rt.run(o).ok);
    EXPECT_EQ(relay_out.load(), 0);
    EXPECT_THROW(rt.tap_output(0, 5, true), std::out_of_range);
  }
}

TEST(RuntimeHooks, RunExtensionsAreListedInRegistrationOrder) {
  const size_t before = tether::cli::run_extensions().size();
  tether::cli::RunExtensionRegistrar add(
      {[](CLI::App&) {},
       [](tether::Runtime&, const tether::RunOptions&, const std::string&) -> std::shared_ptr<void> {
         return std::make_shared<int>(1);
       }});
  ASSERT_EQ(tether::cli::run_extensions().size(), before + 1);
  auto g = ticks(1, 10);
  tether::Runtime rt(*g);
  EXPECT_TRUE(tether::cli::run_extensions().back().attach(rt, {}, "x.yaml"));
  tether::cli::run_extensions().pop_back();
}

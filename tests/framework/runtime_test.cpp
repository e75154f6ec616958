// Both schedulers: delivery, ordering, queue policies, synchronisation, feedback, shutdown.
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <fstream>
#include <sstream>
#include <thread>

#include "test_nodes.hpp"
#include "tether/runtime.hpp"

using namespace tether;

namespace {

std::unique_ptr<Graph> make(const std::string& yaml) {
  PluginRegistry::global().load_default();
  Diagnostics d;
  GraphDesc desc = load_graph_string(yaml, "test.yaml", d);
  auto g = build_graph(desc, PluginRegistry::global(), d);
  EXPECT_TRUE(d.ok()) << d.format();
  return g;
}

RunResult run(Graph& g, bool deterministic) {
  Runtime rt(g);
  RunOptions o;
  o.deterministic = deterministic;
  o.watchdog_s = 0;
  return rt.run(o);
}

// A node lives for one run: what it saw is read from the instance of the latest run.

/// What recorder `node` received in the latest run.
const std::vector<tt::Seen>& seen(const Graph& g, const std::string& node = "rec") {
  static const std::vector<tt::Seen> none;
  auto* r = dynamic_cast<tt::Recorder*>(g.node(node));
  if (!r) {
    ADD_FAILURE() << "node '" << node << "' is not a t_recorder instance";
    return none;
  }
  return r->seen;
}

std::vector<int64_t> values(const Graph& g, const std::string& node = "rec") {
  std::vector<int64_t> v;
  for (const auto& s : seen(g, node)) v.push_back(s.v);
  return v;
}

/// How often the latest run's instance of `node` was stopped.
int stops(const Graph& g, const std::string& node) {
  auto* n = dynamic_cast<tt::CountsStops*>(g.node(node));
  if (!n) {
    ADD_FAILURE() << "node '" << node << "' does not count its stops";
    return -1;
  }
  return n->stops;
}

const char* kChain = R"(
nodes:
  count: {plugin: t_counter, params: {count: 200}}
  double: {plugin: t_scale}
  rec: {plugin: t_recorder}
edges:
  - count.value -> double.in
  - double.out -> rec.value
)";

class BothSchedulers : public ::testing::TestWithParam<bool> {};

TEST_P(BothSchedulers, BlockingEdgesDeliverEverythingInOrder) {
  auto g = make(kChain);
  RunResult r = run(*g, GetParam());
  ASSERT_TRUE(r.ok) << r.error;
  auto v = values(*g);
  ASSERT_EQ(v.size(), 200u);
  for (int i = 0; i < 200; ++i) EXPECT_EQ(v[i], 2 * i);
  const auto& rec = seen(*g);
  EXPECT_EQ(rec[5].stamp, 5 * 10'000'000);  // the stamp travels with the message
  EXPECT_EQ(rec[5].seq, 5u);
  EXPECT_EQ(stops(*g, "count"), 1);
  EXPECT_EQ(stops(*g, "double"), 1);
  EXPECT_EQ(stops(*g, "rec"), 1);
  ASSERT_EQ(r.nodes.size(), 3u);
  EXPECT_EQ(r.nodes[2].messages, 200u);
  EXPECT_EQ(r.edges[1].delivered, 200u);
  EXPECT_EQ(r.edges[1].dropped, 0u);
}

TEST_P(BothSchedulers, ExactSyncPairsEqualStampsAndDropsTheUnmatched) {
  // b's stamps are 0,20,40..: only every other a-message has a partner.
  auto g = make(R"(
nodes:
  a: {plugin: t_counter, params: {count: 20, step_ms: 10}}
  b: {plugin: t_counter, params: {count: 10, step_ms: 20}}
  join: {plugin: t_join_exact}
  rec: {plugin: t_recorder}
edges:
  - a.value -> join.a
  - b.value -> join.b
  - join.sum -> rec.value
)");
  RunResult r = run(*g, GetParam());
  ASSERT_TRUE(r.ok) << r.error;
  auto v = values(*g);
  ASSERT_EQ(v.size(), 10u);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(v[k], 2 * k * 1000 + k);
  // a's odd messages, and its last one, dropped when the join ends with b's stream.
  EXPECT_EQ(r.edges[0].dropped, 10u);
}

TEST_P(BothSchedulers, ApproximateSyncPairsStampsWithinTolerance) {
  // b is offset by 3 ms (tolerance 4 ms): every message pairs.
  auto g = make(R"(
nodes:
  a: {plugin: t_counter, params: {count: 10, step_ms: 10}}
  b: {plugin: t_counter, params: {count: 10, step_ms: 10, offset_ms: 3}}
  join: {plugin: t_join_approx}
  rec: {plugin: t_recorder}
edges:
  - a.value -> join.a
  - b.value -> join.b
  - join.sum -> rec.value
)");
  RunResult r = run(*g, GetParam());
  ASSERT_TRUE(r.ok) << r.error;
  auto v = values(*g);
  ASSERT_EQ(v.size(), 10u);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(v[k], k * 1000 + k);
  EXPECT_EQ(seen(*g)[3].stamp, 33'000'000);  // the newest of the set
}

TEST_P(BothSchedulers, AnySyncFiresOncePerMessage) {
  auto g = make(R"(
nodes:
  a: {plugin: t_counter, params: {count: 5, step_ms: 10}}
  b: {plugin: t_counter, params: {count: 3, step_ms: 10, offset_ms: 5}}
  join: {plugin: t_join_any}
  rec: {plugin: t_recorder}
edges:
  - a.value -> join.a
  - b.value -> join.b
  - join.sum -> rec.value
)");
  RunResult r = run(*g, GetParam());
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(values(*g).size(), 8u);
}

TEST_P(BothSchedulers, DelayedFeedbackEdgeReachesTheLatestInput) {
  auto g = make(R"(
nodes:
  count: {plugin: t_counter, params: {count: 50}}
  rec: {plugin: t_recorder}
  double: {plugin: t_scale}
  fb: {plugin: t_scale, params: {factor: 1}}
edges:
  - count.value -> double.in
  - double.out -> rec.value
  - double.out -> fb.in
  - {from: fb.out, to: rec.hint, delayed: true}
)");
  RunResult r = run(*g, GetParam());
  ASSERT_TRUE(r.ok) << r.error;
  const auto& rec = seen(*g);
  ASSERT_EQ(rec.size(), 50u);
  if (GetParam()) {
    EXPECT_EQ(rec[0].hint, -1);  // nothing fed back yet
    // Deterministic: the value fed back is always the previous message's.
    for (size_t i = 1; i < rec.size(); ++i) EXPECT_EQ(rec[i].hint, rec[i - 1].v) << i;
  } else {
    // Real time: the newest value fed back so far, which only moves forward.
    for (size_t i = 1; i < rec.size(); ++i) EXPECT_GE(rec[i].hint, rec[i - 1].hint);
    EXPECT_GE(rec.back().hint, 0);
  }
}

TEST_P(BothSchedulers, ASourceWithOnlyLatestInputsFiresOnItsOwnAndSeesTheFeedback) {
  auto g = make(R"(
nodes:
  plant: {plugin: t_plant, params: {count: 50, rate_hz: 1000}}
  ctrl: {plugin: t_scale}
  rec: {plugin: t_recorder}
edges:
  - plant.value -> ctrl.in
  - ctrl.out -> rec.value
  - {from: ctrl.out, to: plant.u, delayed: true}
)");
  RunResult r = run(*g, GetParam());
  ASSERT_TRUE(r.ok) << r.error;
  auto* plant = dynamic_cast<tt::Plant*>(g->node("plant"));
  ASSERT_NE(plant, nullptr);
  const auto& u = plant->commands;
  ASSERT_EQ(u.size(), 50u);
  EXPECT_EQ(values(*g).size(), 50u);
  EXPECT_EQ(u[0], -1);
  if (GetParam()) {
    // Deterministic: each firing sees the command computed from the previous one (x2).
    for (size_t k = 1; k < u.size(); ++k) EXPECT_EQ(u[k], 2 * static_cast<int64_t>(k - 1)) << k;
  } else {
    for (size_t k = 1; k < u.size(); ++k) EXPECT_GE(u[k], u[k - 1]);
    EXPECT_GE(u.back(), 0);
  }
}

TEST_P(BothSchedulers, ASourceWithLatestInputsEndsWhenAllItsInputsHaveEnded) {
  // An endless plant (a driver) fed by a finite command stream ends with it.
  auto g = make(R"(
nodes:
  count: {plugin: t_counter, params: {count: 5, rate_hz: 100}}
  ctrl: {plugin: t_scale}
  plant: {plugin: t_plant, params: {count: 1000000000, rate_hz: 1000}}
  rec: {plugin: t_recorder}
edges:
  - count.value -> ctrl.in
  - ctrl.out -> plant.u
  - plant.value -> rec.value
)");
  RunResult r = run(*g, GetParam());
  ASSERT_TRUE(r.ok) << r.error;
  auto* plant = dynamic_cast<tt::Plant*>(g->node("plant"));
  ASSERT_NE(plant, nullptr);
  ASSERT_FALSE(plant->commands.empty());
  EXPECT_LT(plant->commands.size(), 100000u);
  EXPECT_EQ(stops(*g, "plant"), 1);
}

TEST_P(BothSchedulers, ANodeThatThrowsStopsTheRunAndEveryNodeIsStopped) {
  auto g = make(R"(
nodes:
  count: {plugin: t_counter, params: {count: 1000}}
  double: {plugin: t_scale, params: {throw_at: 17}}
  rec: {plugin: t_recorder}
edges:
  - count.value -> double.in
  - double.out -> rec.value
)");
  RunResult r = run(*g, GetParam());
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.failed_node, "double");
  EXPECT_EQ(r.error, "node 'double' failed: bad value 17");
  EXPECT_EQ(r.exit_code(), 1);
  EXPECT_EQ(stops(*g, "count"), 1);
  EXPECT_EQ(stops(*g, "double"), 1);
  EXPECT_EQ(stops(*g, "rec"), 1);
  EXPECT_LE(values(*g).size(), 17u);
}

INSTANTIATE_TEST_SUITE_P(Schedulers, BothSchedulers, ::testing::Values(true, false),
                         [](const auto& info) { return info.param ? "Deterministic" : "RealTime"; });

TEST(DeterministicScheduler, IdenticalOutputsOnEveryRun) {
  auto g = make(R"(
nodes:
  a: {plugin: t_counter, params: {count: 300, step_ms: 1}}
  b: {plugin: t_counter, params: {count: 200, step_ms: 1.5}}
  join: {plugin: t_join_any}
  double: {plugin: t_scale}
  rec: {plugin: t_recorder}
edges:
  - a.value -> join.a
  - b.value -> join.b
  - join.sum -> double.in
  - double.out -> rec.value
)");
  ASSERT_TRUE(run(*g, true).ok);
  const std::vector<tt::Seen> first = seen(*g);  // a copy: the next run has a new recorder
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(run(*g, true).ok);
    const auto& again = seen(*g);
    ASSERT_EQ(again.size(), first.size());
    for (size_t i = 0; i < first.size(); ++i) {
      EXPECT_EQ(again[i].v, first[i].v);
      EXPECT_EQ(again[i].stamp, first[i].stamp);
    }
  }
}

TEST(RealTimeScheduler, DropOldestKeepsTheNewestWhenTheConsumerIsSlow) {
  auto g = make(R"(
nodes:
  count: {plugin: t_counter, params: {count: 200}}
  rec: {plugin: t_recorder, params: {sleep_us: 2000}}
edges:
  - {from: count.value, to: rec.value, policy: drop-oldest, depth: 2}
)");
  RunResult r = run(*g, false);
  ASSERT_TRUE(r.ok);
  auto v = values(*g);
  EXPECT_LT(v.size(), 100u);  // the source is far faster than 2 ms per message
  EXPECT_GT(r.edges[0].dropped, 100u);
  EXPECT_EQ(v.size() + r.edges[0].dropped, 200u);  // each message either delivered or counted
  EXPECT_EQ(v.back(), 199);                        // the newest always survives
  EXPECT_TRUE(std::is_sorted(v.begin(), v.end()));
  EXPECT_LE(r.edges[0].max_depth, 2u);
}

TEST(RealTimeScheduler, KeepLatestHoldsOneMessage) {
  auto g = make(R"(
nodes:
  count: {plugin: t_counter, params: {count: 100}}
  rec: {plugin: t_recorder, params: {sleep_us: 2000}}
edges:
  - {from: count.value, to: rec.value, policy: keep-latest}
)");
  RunResult r = run(*g, false);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(values(*g).back(), 99);
  EXPECT_EQ(r.edges[0].max_depth, 1u);
  EXPECT_GT(r.edges[0].dropped, 50u);
}

TEST(RealTimeScheduler, BlockingEdgeBoundsTheQueue) {
  auto g = make(R"(
nodes:
  count: {plugin: t_counter, params: {count: 100}}
  rec: {plugin: t_recorder, params: {sleep_us: 200}}
edges:
  - {from: count.value, to: rec.value, depth: 3}
)");
  RunResult r = run(*g, false);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(values(*g).size(), 100u);
  EXPECT_LE(r.edges[0].max_depth, 3u);
}

TEST(RealTimeScheduler, StopRequestEndsAnEndlessSourceAndDrains) {
  auto g = make(R"(
nodes:
  count: {plugin: t_counter, params: {count: 100000000, rate_hz: 1000}}
  rec: {plugin: t_recorder}
edges:
  - count.value -> rec.value
)");
  Runtime rt(*g);
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    rt.request_stop();
  });
  RunOptions o;
  RunResult r = rt.run(o);
  stopper.join();
  EXPECT_TRUE(r.ok);
  EXPECT_TRUE(r.interrupted);
  EXPECT_EQ(r.exit_code(), 130);
  EXPECT_LT(r.wall_s, 5.0);
  auto v = values(*g);
  EXPECT_GT(v.size(), 10u);
  EXPECT_EQ(v.size(), r.edges[0].delivered);  // drained: nothing sent was lost
  EXPECT_EQ(stops(*g, "rec"), 1);
}

TEST(RealTimeScheduler, StartFailureStopsTheNodesAlreadyStarted) {
  auto g = make(R"(
nodes:
  count: {plugin: t_counter}
  bad: {plugin: t_bad_start}
edges:
  - count.value -> bad.in
)");
  RunResult r = run(*g, false);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error, "node 'bad' failed: start: device missing");
  EXPECT_EQ(stops(*g, "count"), 1);
}

TEST(RealTimeScheduler, WatchdogNamesTheStuckNodeAndTheFullEdge) {
  auto g = make(R"(
nodes:
  count: {plugin: t_counter, params: {count: 50}}
  slow: {plugin: t_scale, params: {hang_ms: 900}}
  rec: {plugin: t_recorder}
edges:
  - {from: count.value, to: slow.in, depth: 2}
  - slow.out -> rec.value
)");
  std::ostringstream log;
  auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(log);
  auto previous = spdlog::default_logger();
  spdlog::set_default_logger(std::make_shared<spdlog::logger>("capture", sink));
  Runtime rt(*g);
  RunOptions o;
  o.watchdog_s = 0.3;
  RunResult r = rt.run(o);
  spdlog::set_default_logger(previous);
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(values(*g).size(), 50u);
  std::string text = log.str();
  EXPECT_NE(text.find("watchdog: node 'slow' (plugin 't_scale') has not returned from process()"),
            std::string::npos) << text;
  EXPECT_NE(text.find("count.value -> slow.in: 2/2 (full: 'count' blocked for"), std::string::npos)
      << text;
}

TEST(RealTimeScheduler, TraceIsChromeTraceEventJson) {
  auto g = make(kChain);
  Runtime rt(*g);
  RunOptions o;
  o.trace_path = ::testing::TempDir() + "/trace.json";
  ASSERT_TRUE(rt.run(o).ok);
  std::ifstream f(o.trace_path);
  std::stringstream s;
  s << f.rdbuf();
  std::string text = s.str();
  EXPECT_EQ(text.rfind("{\"displayTimeUnit\":\"ms\",\"traceEvents\":[", 0), 0u);
  EXPECT_NE(text.find("{\"name\":\"double\",\"cat\":\"t_scale\",\"ph\":\"X\",\"ts\":"), std::string::npos);
  EXPECT_NE(text.find("\"thread_name\""), std::string::npos);
}

}  // namespace

// A node instance lives for one run: running one graph object twice gives identical results
// on both schedulers, and results are read from the instance that ran.
#include <gtest/gtest.h>

#include "tether/runtime.hpp"
#include "test_nodes.hpp"

using namespace tether;

namespace {

/// Counts what it receives in its own fields (no global state): a second run must start at 0.
class StampList : public Node {
 public:
  void declare(Spec& s) override {
    s.doc("test: keeps the stamps it receives");
    in_ = s.input<Any>("in", "anything");
  }
  void start(const Params&) override { ++starts; }
  void process(Context& ctx) override { stamps.push_back(ctx.stamp_ns()); }
  std::vector<int64_t> stamps;
  int starts = 0;

 private:
  Input<Any> in_;
};

}  // namespace

TETHER_PLUGIN(StampList, "t_stamp_list")

namespace {

std::unique_ptr<Graph> make(const std::string& yaml) {
  PluginRegistry::global().load_default();
  Diagnostics d;
  auto g = build_graph(load_graph_string(yaml, "lifecycle.yaml", d), PluginRegistry::global(), d);
  EXPECT_TRUE(d.ok()) << d.format();
  return g;
}

class Lifecycle : public ::testing::TestWithParam<bool> {};

TEST_P(Lifecycle, SameGraphRunTwiceGivesIdenticalResults) {
  // tick_source keeps a counter and a next-tick time; a reused instance would continue them.
  auto g = make(R"(
nodes:
  clock: {plugin: tick_source, params: {rate_hz: 2000, count: 40}}
  relay: {plugin: pass_through}
  list: {plugin: t_stamp_list}
edges:
  - clock.tick -> relay.in
  - relay.out -> list.in
)");
  ASSERT_TRUE(g);
  Runtime rt(*g);
  RunOptions o;
  o.deterministic = GetParam();
  o.watchdog_s = 0;
  Node* declared = g->node("list");

  RunResult first = rt.run(o);
  ASSERT_TRUE(first.ok) << first.error;
  auto* a = dynamic_cast<StampList*>(g->node("list"));
  ASSERT_NE(a, nullptr);
  EXPECT_NE(static_cast<Node*>(a), declared) << "the instance validation declared must not run";
  const std::vector<int64_t> stamps1 = a->stamps;
  EXPECT_EQ(a->starts, 1);

  RunResult second = rt.run(o);
  ASSERT_TRUE(second.ok) << second.error;
  auto* b = dynamic_cast<StampList*>(g->node("list"));
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->starts, 1) << "a fresh instance is started once";
  ASSERT_EQ(b->stamps.size(), 40u);
  ASSERT_EQ(stamps1.size(), 40u);
  EXPECT_EQ(first.nodes[2].messages, second.nodes[2].messages);
  if (GetParam()) {
    EXPECT_EQ(b->stamps, stamps1);  // deterministic: the same stamps, bit for bit
  } else {
    // Real time: stamps are clock times, but each run's ticks are spaced by the period again.
    for (size_t i = 1; i < 40; ++i) EXPECT_GE(b->stamps[i] - b->stamps[i - 1], 400'000);
    EXPECT_GT(b->stamps.front(), stamps1.back());
  }
}

INSTANTIATE_TEST_SUITE_P(BothSchedulers, Lifecycle, ::testing::Values(false, true),
                         [](const auto& i) { return i.param ? "Deterministic" : "RealTime"; });

/// declare() sees the node's configured parameters: its ports may follow them.
class Fanout : public Node {
 public:
  void declare(Spec& s) override {
    s.doc("test: one output per name in 'names'");
    in_ = s.input<Any>("in", "anything");
    s.param("names", "a", "comma-separated output names");
    std::string names = s.config<std::string>("names", "a");
    size_t start = 0;
    while (start <= names.size()) {
      size_t comma = names.find(',', start);
      if (comma == std::string::npos) comma = names.size();
      outs_.push_back(s.output_like(in_, names.substr(start, comma - start), "a copy"));
      start = comma + 1;
    }
  }
  void process(Context& ctx) override {
    for (auto& o : outs_) ctx.forward(o, ctx.packet(in_));
  }

 private:
  Input<Any> in_;
  std::vector<Output<Any>> outs_;
};

/// Declares one port name twice.
class TwicePort : public Node {
 public:
  void declare(Spec& s) override {
    s.input<Any>("in", "first");
    s.input<Any>("in", "second");
  }
  void process(Context&) override {}
};

}  // namespace

TETHER_PLUGIN(Fanout, "t_fanout")
TETHER_PLUGIN(TwicePort, "t_twice_port")

TEST(Declare, PortsFollowConfiguredParameters) {
  auto g = make(R"(
nodes:
  clock: {plugin: tick_source, params: {count: 3}}
  fan: {plugin: t_fanout, params: {names: "left,right,up"}}
  l: {plugin: t_stamp_list}
  r: {plugin: t_stamp_list}
  u: {plugin: t_stamp_list}
edges:
  - clock.tick -> fan.in
  - fan.left -> l.in
  - fan.right -> r.in
  - fan.up -> u.in
)");
  ASSERT_TRUE(g);
  EXPECT_EQ(g->nodes[1].spec.outputs().size(), 3u);
  Runtime rt(*g);
  RunOptions o;
  o.deterministic = true;
  ASSERT_TRUE(rt.run(o).ok);  // the run's fresh instance declares the same three outputs
  EXPECT_EQ(dynamic_cast<StampList*>(g->node("u"))->stamps.size(), 3u);

  Diagnostics d;
  auto bad = build_graph(load_graph_string(R"(
nodes:
  clock: {plugin: tick_source}
  fan: {plugin: t_fanout, params: {names: "left"}}
  l: {plugin: t_stamp_list}
edges:
  - clock.tick -> fan.in
  - fan.right -> l.in
)", "fan.yaml", d), PluginRegistry::global(), d);
  EXPECT_FALSE(bad);
  EXPECT_NE(d.format().find("has no output 'right'"), std::string::npos) << d.format();
}

TEST(Declare, TwoPortsOfOneNameAreAnError) {
  Diagnostics d;
  auto g = build_graph(load_graph_string("nodes:\n  x: {plugin: t_twice_port}\n", "twice.yaml", d),
                       PluginRegistry::global(), d);
  EXPECT_FALSE(g);
  EXPECT_NE(d.format().find("twice.yaml:2:3: error: node 'x': plugin 't_twice_port' failed to "
                            "declare itself: input 'in' is declared twice"),
            std::string::npos)
      << d.format();
}

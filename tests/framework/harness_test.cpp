// tether/testing.hpp: one node or a small graph fed and read from a test, with parameters.
#include <gtest/gtest.h>

#include "tether/testing.hpp"
#include "test_nodes.hpp"

using namespace tether;
using tether::testing::Harness;

namespace {

/// sum = a + b for exact pairs; `offset` is dynamic; `hint` is a latest() input.
class Adder : public Node {
 public:
  void declare(Spec& s) override {
    a_ = s.input<tt::Value>("a", "first");
    b_ = s.input<tt::Value>("b", "second");
    hint_ = s.input<tt::Value>("hint", "added when present").latest().optional();
    out_ = s.output<tt::Value>("sum", "a + b + offset (+ hint)");
    s.param("offset", &offset_, 0, "added to every sum").dynamic();
  }
  void start(const Params&) override { ++starts; }
  void process(Context& ctx) override {
    int64_t v = ctx.get(a_)->v + ctx.get(b_)->v + offset_;
    if (auto h = ctx.get(hint_)) v += h->v;
    ctx.send(out_, tt::Value{v});
  }
  void stop() override { ++stops; }
  int starts = 0, stops = 0;

 private:
  Input<tt::Value> a_, b_, hint_;
  Output<tt::Value> out_;
  int64_t offset_ = 0;
};

}  // namespace

TEST(Harness, FeedsTypedMessagesAndCollectsOutputsPerPort) {
  auto h = Harness::node_of<Adder>({{"offset", 100}});
  h.feed("a", tt::Value{1}, 10);
  h.feed("b", tt::Value{2}, 10);
  h.feed("a", tt::Value{3}, 20);  // waits for its b: exact sync, as in a graph
  ASSERT_TRUE(h.run());
  auto out = h.outputs<tt::Value>("sum");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0]->v, 103);
  EXPECT_EQ(out[0].stamp_ns, 10);
  EXPECT_EQ(out[0].seq, 0u);

  h.feed("hint", tt::Value{1000}, 15);
  h.feed("b", tt::Value{4}, 20);
  ASSERT_TRUE(h.run());
  out = h.outputs<tt::Value>("sum");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1]->v, 1107);
  EXPECT_EQ(h.instance<Adder>()->starts, 1);
  RunResult r = h.finish();
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.nodes[0].messages, 2u);
  EXPECT_EQ(h.instance<Adder>()->stops, 1);
}

TEST(Harness, DynamicParametersChangeBetweenMessages) {
  auto h = Harness::node_of<Adder>();
  h.feed("a", tt::Value{1}, 1);
  h.feed("b", tt::Value{1}, 1);
  h.run();
  EXPECT_EQ(h.set_param("offset", 10), "");
  EXPECT_EQ(h.set_param("offset", "ten"),
            "node 'node': parameter 'offset' expects int (a whole number), got 'ten'");
  h.feed("a", tt::Value{1}, 2);
  h.feed("b", tt::Value{1}, 2);
  h.run();
  auto out = h.outputs<tt::Value>("sum");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0]->v, 2);
  EXPECT_EQ(out[1]->v, 12);
  for (const auto& p : h.params()) {
    if (p.spec.name == "offset") {
      EXPECT_EQ(p.value, ParamValue{int64_t{10}});
    }
  }
}

TEST(Harness, BadParametersAndPortsAreClearErrors) {
  try {
    Harness::node_of<Adder>({{"offset", "x"}});
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("parameter 'offset' expects int"), std::string::npos)
        << e.what();
  }
  auto h = Harness::node_of<Adder>();
  EXPECT_THROW(h.feed("c", tt::Value{1}, 0), std::invalid_argument);
  EXPECT_THROW(h.outputs<tt::Value>("out"), std::invalid_argument);
  EXPECT_THROW(h.feed_packet("a", Packet::of<tether::Empty>(std::make_shared<const tether::Empty>(), 0)),
               std::invalid_argument);
}

TEST(Harness, RunsAPluginFromThePluginPathAndSmallGraphs) {
  auto src = Harness::node("tick_source", {{"count", 5}, {"rate_hz", 100}});
  ASSERT_TRUE(src.run());
  auto ticks = src.outputs<tether::Empty>("tick");
  ASSERT_EQ(ticks.size(), 5u);
  EXPECT_EQ(ticks[4].stamp_ns, 40'000'000);  // deterministic stamps: k / rate

  auto g = Harness::graph(R"(
nodes:
  relay: {plugin: pass_through}
  sink: {plugin: null_sink}
edges:
  - relay.out -> sink.in
)");
  g.feed("relay.in", tt::Value{7}, 3);
  ASSERT_TRUE(g.run());
  auto out = g.outputs<tt::Value>("relay.out");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0]->v, 7);
  EXPECT_TRUE(g.finish().ok);
}

TEST(Harness, ANodeThatThrowsIsReported) {
  auto h = Harness::node("t_scale", {{"throw_at", 2}});
  h.feed("in", tt::Value{1}, 0);
  h.feed("in", tt::Value{2}, 1);
  h.feed("in", tt::Value{3}, 2);
  EXPECT_FALSE(h.run());
  EXPECT_FALSE(h.ok());
  EXPECT_NE(h.error().find("node 'node' failed"), std::string::npos) << h.error();
  EXPECT_EQ(h.outputs<tt::Value>("out").size(), 1u);
}

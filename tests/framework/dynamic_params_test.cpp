// Parameters bound to fields, and dynamic parameters changed while a graph runs: checked like
// the graph file, applied between two process() calls, at a round boundary when deterministic.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "tether/runtime.hpp"
#include "test_nodes.hpp"

using namespace tether;

namespace {

/// out = in * gain. `gain` is bound and dynamic; on_change recomputes a derived value, and
/// process() checks that the field never changes while it runs.
class Gain : public Node {
 public:
  void declare(Spec& s) override {
    s.doc("test: multiplies by a dynamic gain");
    in_ = s.input<tt::Value>("in", "values");
    out_ = s.output<tt::Value>("out", "scaled values");
    s.param("gain", &gain_, 1.0, "multiplier").range(0, 10).on_change([this] {
      ++changes;
      derived_ = 2 * gain_;
    });
    s.param("dwell_us", &dwell_us_, 0, "time spent inside process()").min(0);
    s.param("label", &label_, "g", "not dynamic");
  }
  void start(const Params& p) override {
    started_gain = gain_;
    EXPECT_EQ(gain_, p.get<double>("gain"));  // bound fields are written before start()
    derived_ = 2 * gain_;
  }
  void process(Context& ctx) override {
    const double g = gain_;
    if (dwell_us_ > 0) std::this_thread::sleep_for(std::chrono::microseconds(dwell_us_));
    if (g != gain_ || derived_ != 2 * g) throw std::runtime_error("gain changed during process()");
    ctx.send(out_, tt::Value{static_cast<int64_t>(ctx.get(in_)->v * g)});
  }
  double started_gain = 0;
  int changes = 0;

 private:
  Input<tt::Value> in_;
  Output<tt::Value> out_;
  double gain_ = 0, derived_ = 0;
  int dwell_us_ = 0;
  std::string label_;
};

/// Keeps what it receives in the instance.
class ValueList : public Node {
 public:
  void declare(Spec& s) override { in_ = s.input<tt::Value>("in", "values"); }
  void process(Context& ctx) override { values.push_back(ctx.get(in_)->v); }
  std::vector<int64_t> values;

 private:
  Input<tt::Value> in_;
};

}  // namespace

TETHER_PLUGIN(Gain, "t_gain")
TETHER_PLUGIN(ValueList, "t_value_list")

namespace {

std::unique_ptr<Graph> make(const std::string& yaml, Diagnostics& d) {
  PluginRegistry::global().load_default();
  return build_graph(load_graph_string(yaml, "dyn.yaml", d), PluginRegistry::global(), d);
}

std::string chain(int count, double rate_hz, double gain, int dwell_us) {
  return "nodes:\n"
         "  count: {plugin: t_counter, params: {count: " + std::to_string(count) +
         ", rate_hz: " + std::to_string(rate_hz) + "}}\n"
         "  g: {plugin: t_gain, params: {gain: " + std::to_string(gain) +
         ", dwell_us: " + std::to_string(dwell_us) + "}}\n"
         "  list: {plugin: t_value_list}\n"
         "edges:\n  - count.value -> g.in\n  - g.out -> list.in\n";
}

std::vector<int64_t> received(Graph& g) { return dynamic_cast<ValueList*>(g.node("list"))->values; }

}  // namespace

TEST(BoundParams, FieldHoldsTheDefaultAtDeclarationAndTheGraphValueAtStart) {
  Diagnostics d;
  auto g = make(chain(5, 0, 4, 0), d);
  ASSERT_TRUE(g) << d.format();
  Gain fresh;
  Spec s;
  fresh.declare(s);
  EXPECT_EQ(s.find_param("gain")->default_value, ParamValue{1.0});
  EXPECT_TRUE(s.find_param("gain")->dynamic);
  EXPECT_FALSE(s.find_param("label")->dynamic);
  Runtime rt(*g);
  RunOptions o;
  o.deterministic = true;
  ASSERT_TRUE(rt.run(o).ok);
  EXPECT_EQ(dynamic_cast<Gain*>(g->node("g"))->started_gain, 4.0);
  EXPECT_EQ(received(*g), (std::vector<int64_t>{0, 4, 8, 12, 16}));
}

TEST(DynamicParams, ScriptedChangeAtARoundGivesTheSameOutputEveryTime) {
  Diagnostics d;
  auto g = make(chain(10, 0, 1, 0), d);
  ASSERT_TRUE(g) << d.format();
  Runtime rt(*g);
  RunOptions o;
  o.deterministic = true;
  o.param_changes.push_back({4, "g", "gain", ConfigValue("3")});
  RunResult r1 = rt.run(o);
  ASSERT_TRUE(r1.ok) << r1.error;
  const auto first = received(*g);
  EXPECT_EQ(first, (std::vector<int64_t>{0, 1, 2, 3, 12, 15, 18, 21, 24, 27}));
  EXPECT_EQ(dynamic_cast<Gain*>(g->node("g"))->changes, 1);
  ASSERT_TRUE(rt.run(o).ok);
  EXPECT_EQ(received(*g), first);
}

TEST(DynamicParams, ScriptedChangesAreCheckedBeforeTheRun) {
  Diagnostics d;
  auto g = make(chain(3, 0, 1, 0), d);
  ASSERT_TRUE(g);
  Runtime rt(*g);
  RunOptions o;
  o.deterministic = true;
  o.param_changes.push_back({1, "g", "gain", ConfigValue("11")});
  RunResult r = rt.run(o);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("parameter 'gain' value 11 is out of range [0, 10]"), std::string::npos)
      << r.error;
  EXPECT_TRUE(received(*g).empty());
}

TEST(DynamicParams, RejectedValuesGetTheGraphFileErrorAndKeepTheOldValue) {
  Diagnostics bad;
  EXPECT_FALSE(make(chain(3, 0, 12, 0), bad));
  ASSERT_EQ(bad.items().size(), 1u);
  const std::string file_error = bad.items()[0].message;  // without FILE:LINE:COL

  Diagnostics d;
  auto g = make(chain(3, 0, 2, 0), d);
  ASSERT_TRUE(g);
  Runtime rt(*g);
  EXPECT_EQ(rt.set_param("g", "gain", ConfigValue("12")), file_error);
  EXPECT_EQ(rt.set_param("g", "gain", ConfigValue("high")),
            "node 'g': parameter 'gain' expects double (a number), got 'high'");
  EXPECT_NE(rt.set_param("g", "label", ConfigValue("x")).find("cannot change while the graph runs"),
            std::string::npos);
  EXPECT_NE(rt.set_param("g", "gian", ConfigValue("1")).find("did you mean 'gain'"),
            std::string::npos);
  EXPECT_NE(rt.set_param("h", "gain", ConfigValue("1")).find("no node named 'h'"),
            std::string::npos);
  for (const auto& p : rt.get_params("g")) {
    if (p.spec.name == "gain") {
      EXPECT_EQ(p.value, ParamValue{2.0});
    }
  }
  // Not running: an accepted value is what the next run starts with.
  EXPECT_EQ(rt.set_param("g", "gain", ConfigValue(5)), "");
  RunOptions o;
  o.deterministic = true;
  ASSERT_TRUE(rt.run(o).ok);
  EXPECT_EQ(received(*g), (std::vector<int64_t>{0, 5, 10}));
}

TEST(DynamicParams, RealTimeChangeLandsBetweenTwoProcessCalls) {
  Diagnostics d;
  // 600 values at 3 kHz (0.2 s) through a node that dwells 200 us in each call.
  auto g = make(chain(600, 3000, 1, 200), d);
  ASSERT_TRUE(g) << d.format();
  Runtime rt(*g);
  std::atomic<int> notified{0};
  rt.set_param_listener([&](const std::string& n, const std::string& p, const ParamValue& v) {
    if (n == "g" && p == "gain" && v == ParamValue{3.0}) ++notified;
  });
  std::atomic<bool> done{false};
  std::string answer = "not called";
  std::vector<ParamState> seen;
  std::thread tuner([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(60));
    answer = rt.set_param("g", "gain", ConfigValue("3"));
    std::this_thread::sleep_for(std::chrono::milliseconds(40));
    seen = rt.get_params("g");
    done = true;
  });
  RunOptions o;
  o.watchdog_s = 0;
  RunResult r = rt.run(o);
  tuner.join();
  ASSERT_TRUE(r.ok) << r.error;  // Gain throws if the field changed during process()
  EXPECT_EQ(answer, "");
  EXPECT_EQ(notified.load(), 1);
  for (const auto& p : seen) {
    if (p.spec.name == "gain") {
      EXPECT_EQ(p.value, ParamValue{3.0});
    }
  }
  const auto v = received(*g);
  ASSERT_EQ(v.size(), 600u);
  size_t switched = 1;
  while (switched < v.size() && v[switched] == static_cast<int64_t>(switched)) ++switched;
  for (size_t i = switched; i < v.size(); ++i)
    ASSERT_EQ(v[i], 3 * static_cast<int64_t>(i)) << "the switch at " << switched << " did not hold";
  EXPECT_GT(switched, 10u);
  EXPECT_LT(switched, 590u);
  EXPECT_EQ(dynamic_cast<Gain*>(g->node("g"))->changes, 1);
}

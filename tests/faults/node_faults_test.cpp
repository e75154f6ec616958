// Fault injection in a graph: a node that throws in start(), process() or stop(), on both
// schedulers. The run fails naming the node and the phase, every node that started is stopped
// exactly once (none that did not start), and a recorder downstream closes a complete log of
// what reached it.
#include <gtest/gtest.h>

#include <map>

#include "mcap_reader.hpp"
#include "packet_codec.hpp"
#include "scratch.hpp"
#include "tether/plugin.hpp"
#include "tether/registry.hpp"
#include "tether/runtime.hpp"
#include "tether/types.hpp"

using namespace tether;

namespace {

std::map<std::string, int>& starts() {
  static std::map<std::string, int> m;
  return m;
}
std::map<std::string, int>& stops() {
  static std::map<std::string, int> m;
  return m;
}

// Ten Targets with ids 0..9, then the end of the stream.
class TenTargets : public Node {
 public:
  void declare(Spec& s) override { out_ = s.output<Target>("target", "ids 0..9"); }
  void start(const Params&) override { ++starts()["src"]; }
  void process(Context& ctx) override {
    if (n_ == 10) return ctx.finish();
    ctx.set_stamp(1'000'000'000 + n_ * 10'000'000);
    Target t;
    t.id = n_++;
    ctx.send(out_, t);
  }
  void stop() override { ++stops()["src"]; }

 private:
  Output<Target> out_;
  int n_ = 0;
};

// Forwards what it gets; throws in the phase `fail_in` names (at the `at`-th message for
// process).
class Fault : public Node {
 public:
  void declare(Spec& s) override {
    in_ = s.input<Any>("in", "anything");
    out_ = s.output_like(in_, "out", "the same");
    s.param("name", &name_, "", "name for the start/stop counts");
    s.param("fail_in", &fail_in_, "", "start, process, stop, or empty");
    s.param("at", &at_, 5, "process: throw on this message (0-based)");
  }
  void start(const Params&) override {
    if (fail_in_ == "start") throw std::runtime_error("injected start failure");
    ++starts()[name_];
  }
  void process(Context& ctx) override {
    if (fail_in_ == "process" && seen_++ == at_)
      throw std::runtime_error("injected process failure");
    ctx.forward(out_, ctx.packet(in_));
  }
  void stop() override {
    ++stops()[name_];
    if (fail_in_ == "stop") throw std::runtime_error("injected stop failure");
  }

 private:
  Input<Any> in_;
  Output<Any> out_;
  std::string name_, fail_in_;
  int at_ = 5, seen_ = 0;
};

struct Case {
  std::string fail_in;
  bool deterministic;
};

std::string name_of(const ::testing::TestParamInfo<Case>& i) {
  return i.param.fail_in + (i.param.deterministic ? "_deterministic" : "_realtime");
}

}  // namespace

TETHER_PLUGIN(TenTargets, "f_ten_targets")
TETHER_PLUGIN(Fault, "f_fault")

class NodeFaults : public ::testing::TestWithParam<Case> {};

TEST_P(NodeFaults, RunFailsNamingNodeAndPhaseAndStopsWhatStarted) {
  const Case c = GetParam();
  auto& reg = PluginRegistry::global();
  reg.load_default();
  if (!reg.find("mcap_recorder")) reg.load_directory(TETHER_PLUGIN_DIR);
  const std::string log = tether_test::scratch_path(c.fail_in + std::to_string(c.deterministic) +
                                                    ".mcap");
  const std::string yaml = "nodes:\n"
                           "  src: {plugin: f_ten_targets}\n"
                           "  mid: {plugin: f_fault, params: {name: mid, fail_in: " +
                           c.fail_in + "}}\n"
                           "  rec: {plugin: mcap_recorder, params: {path: '" + log +
                           "', topics: /target}}\n"
                           "  tail: {plugin: f_fault, params: {name: tail}}\n"
                           "edges:\n  - src.target -> mid.in\n  - mid.out -> rec.in0\n"
                           "  - mid.out -> tail.in\n";
  Diagnostics d;
  auto g = build_graph(load_graph_string(yaml, "faults.yaml", d), reg, d);
  ASSERT_TRUE(g) << d.format();
  starts().clear();
  stops().clear();
  Runtime rt(*g);
  RunOptions o;
  o.deterministic = c.deterministic;
  o.watchdog_s = 0;
  const RunResult r = rt.run(o);

  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.exit_code(), 1);
  EXPECT_EQ(r.failed_node, "mid");
  // A failure in process() is the message's; start and stop name their phase.
  const std::string phase = c.fail_in == "process" ? "" : c.fail_in + ": ";
  EXPECT_EQ(r.error, "node 'mid' failed: " + phase + "injected " + c.fail_in + " failure");

  if (c.fail_in == "start") {
    // Started in order (src, mid, ...): only src had started, and only it is stopped.
    EXPECT_EQ(starts()["src"], 1);
    EXPECT_EQ(stops()["src"], 1);
    EXPECT_EQ(stops().count("mid"), 0u);
    EXPECT_EQ(starts().count("tail"), 0u);
    EXPECT_EQ(stops().count("tail"), 0u);
    return;
  }
  for (const char* n : {"src", "mid", "tail"}) {
    EXPECT_EQ(starts()[n], 1) << n;
    EXPECT_EQ(stops()[n], 1) << n;
  }
  record::McapReader reader(log);
  EXPECT_TRUE(reader.status().complete) << reader.status().problem;
  const auto& msgs = reader.messages();
  for (size_t i = 0; i < msgs.size(); ++i)
    EXPECT_EQ(record::decode_packet("Target", reader.read_data(msgs[i]), 0).as<Target>()->id,
              static_cast<int>(i));
  if (c.fail_in == "stop") {
    EXPECT_EQ(msgs.size(), 10u);  // the whole stream went through before stop()
  } else {
    // The first five were forwarded before the throw; the failure abandons queued ones.
    EXPECT_LE(msgs.size(), 5u);
    if (c.deterministic) {
      EXPECT_EQ(msgs.size(), 5u);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllPhases, NodeFaults,
                         ::testing::Values(Case{"start", true}, Case{"start", false},
                                           Case{"process", true}, Case{"process", false},
                                           Case{"stop", true}, Case{"stop", false}),
                         name_of);

// p2os_base in a real-time run of a graph (own threads, wall clock) against the simulated
// Pioneer: commands from an upstream source reach the robot, and the base gets zero velocity
// and CLOSE when the graph is asked to stop and when another node fails.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <tether/graph.hpp>
#include <tether/plugin.hpp>
#include <tether/registry.hpp>
#include <tether/runtime.hpp>
#include <tether/types.hpp>
#include <thread>

#include "p2os_device.hpp"

using namespace tether;
using tether::testing::P2osDevice;

namespace {

std::atomic<int64_t> g_failed_at{0};

// Sends {0.3 m/s, 0.2 rad/s} every 50 ms until the run stops.
class CommandSource : public Node {
 public:
  void declare(Spec& s) override { out_ = s.output<VelocityCommand>("command", "test commands"); }
  void process(Context& ctx) override {
    if (next_ == 0) next_ = now_ns();
    ctx.sleep_until(next_ += 50'000'000);
    ctx.set_stamp(now_ns());
    ctx.send(out_, VelocityCommand{0.3, 0.2});
  }

 private:
  Output<VelocityCommand> out_;
  int64_t next_ = 0;
};

// Fails the graph at its `after`-th odometry message.
class OdomFuse : public Node {
 public:
  void declare(Spec& s) override {
    in_ = s.input<OdometryPose>("odom", "odometry");
    s.param("after", &after_, 8, "messages before failing");
  }
  void process(Context&) override {
    if (++n_ >= after_) {
      g_failed_at = now_ns();
      throw std::runtime_error("test fuse blew");
    }
  }

 private:
  Input<OdometryPose> in_;
  int after_ = 8, n_ = 0;
};

void register_test_nodes() {
  static bool done = false;
  if (done) return;
  done = true;
  PluginRegistry::global().load_default();
  static const tether_plugin_record source{
      TETHER_PLUGIN_ABI, "p2os_test_command_source", TETHER_VERSION, __FILE__,
      []() -> void* { return static_cast<Node*>(new CommandSource()); }};
  static const tether_plugin_record fuse{
      TETHER_PLUGIN_ABI, "p2os_test_odom_fuse", TETHER_VERSION, __FILE__,
      []() -> void* { return static_cast<Node*>(new OdomFuse()); }};
  PluginRegistry::global().add(&source);
  PluginRegistry::global().add(&fuse);
}

std::unique_ptr<Graph> graph(const std::string& device, bool with_fuse) {
  register_test_nodes();
  std::string yaml =
      "nodes:\n"
      "  cmd: {plugin: p2os_test_command_source}\n"
      "  base: {plugin: p2os_base, params: {device: " +
      device + "}}\n";
  if (with_fuse) yaml += "  fuse: {plugin: p2os_test_odom_fuse}\n";
  yaml += "edges:\n  - cmd.command -> base.command\n";
  if (with_fuse) yaml += "  - base.odom -> fuse.odom\n";
  Diagnostics d;
  GraphDesc desc = load_graph_string(yaml, "p2os_graph_test", d);
  auto g = build_graph(desc, PluginRegistry::global(), d);
  EXPECT_TRUE(g) << d.format();
  return g;
}

// The robot's last three packets are VEL 0, RVEL 0, CLOSE; returns the CLOSE's time.
int64_t expect_stopped_and_closed(const P2osDevice& dev) {
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto log = dev.commands();
  EXPECT_GE(log.size(), 3u);
  if (log.size() < 3) return 0;
  const auto& close = log[log.size() - 1];
  const auto& rvel = log[log.size() - 2];
  const auto& vel = log[log.size() - 3];
  EXPECT_EQ(close.cmd, 2);
  EXPECT_EQ(rvel.cmd, 21);
  EXPECT_EQ(rvel.arg, 0);
  EXPECT_EQ(vel.cmd, 11);
  EXPECT_EQ(vel.arg, 0);
  EXPECT_EQ(dev.closes(), 1);
  EXPECT_EQ(dev.v_set_mps(), 0);
  return close.t_ns;
}

}  // namespace

TEST(P2osBaseGraph, RealTimeRunDrivesTheRobotAndStopRequestStopsAndClosesIt) {
  P2osDevice dev;
  auto g = graph(dev.device_path(), false);
  ASSERT_TRUE(g);
  Runtime rt(*g);
  std::atomic<int64_t> asked{0};
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    EXPECT_NEAR(dev.v_set_mps(), 0.3, 1e-9);  // ramped up at 0.5 m/s^2 by now
    EXPECT_NEAR(dev.w_set_radps(), 11 * M_PI / 180, 1e-9);
    asked = now_ns();
    rt.request_stop();
  });
  RunOptions o;
  const RunResult r = rt.run(o);
  stopper.join();
  EXPECT_TRUE(r.ok) << r.error;
  const int64_t closed = expect_stopped_and_closed(dev);
  EXPECT_LT((closed - asked) / 1e9, 0.25);
  EXPECT_EQ(dev.watchdog_stops(), 0);
}

TEST(P2osBaseGraph, AnotherNodeFailingStopsAndClosesTheRobot) {
  P2osDevice dev;
  auto g = graph(dev.device_path(), true);
  ASSERT_TRUE(g);
  Runtime rt(*g);
  RunOptions o;
  const RunResult r = rt.run(o);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("test fuse blew"), std::string::npos) << r.error;
  const int64_t closed = expect_stopped_and_closed(dev);
  EXPECT_LT((closed - g_failed_at.load()) / 1e9, 0.25);
  // It had been moving.
  bool moved = false;
  for (const auto& c : dev.commands()) moved |= c.cmd == 11 && c.arg > 0;
  EXPECT_TRUE(moved);
}

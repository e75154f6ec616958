// Child process for the fault tests: a real-time graph that records what a paced source sends
// with every file sink at once, until the parent kills it, interrupts it, or a write fails.
//   fault_child sinks DIR   targets at 100 Hz -> mcap_recorder (DIR/run.mcap),
//                           target_csv_writer (DIR/targets.csv), and a velocity per target ->
//                           command_log (DIR/commands.csv)
//   fault_child hang DIR    the same, but the source stops returning from process() after
//                           20 messages and ignores stop requests (a driver stuck in a read)
// Environment: FSIZE=BYTES limits every file the child writes (RLIMIT_FSIZE, so a write past it
// fails with EFBIG as on a full disk); BUFFERED=1 sets the CSV sinks' `buffered` param and
// leaves the recorder chunked (its default), else the recorder has `flush: true` (every message
// handed to the OS as it comes, as the CSV sinks' rows).
// Exit status: the run's (0, 1 failed, 130/143 interrupted); the run's error goes to stderr,
// and the log (spdlog: stdout) there too.
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include <tether/plugin.hpp>
#include <tether/types.hpp>

#include "graph_run.hpp"

namespace {

bool g_hang = false;

// Targets at 100 Hz with ids 0, 1, 2..., stamped with the clock, until the run stops.
class PacedTargets : public tether::Node {
 public:
  void declare(tether::Spec& s) override {
    s.doc("fault test: Targets at 100 Hz until stopped");
    out_ = s.output<tether::Target>("target", "");
  }
  void process(tether::Context& ctx) override {
    if (g_hang && n_ == 20)
      for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));  // never looks at stopping
    if (ctx.stopping()) return ctx.finish();
    if (next_ns_ == 0) next_ns_ = tether::now_ns();
    ctx.sleep_until(next_ns_);
    next_ns_ += 10'000'000;
    ctx.set_stamp(tether::now_ns());
    tether::Target t;
    t.present = true;
    t.id = static_cast<int>(n_);
    t.center = {static_cast<double>(n_), 0.5};
    t.area = 100.0 + static_cast<double>(n_++);
    ctx.send(out_, t);
  }

 private:
  tether::Output<tether::Target> out_;
  int64_t next_ns_ = 0;
  int n_ = 0;
};

// A base command per target (linear = the target's id), for command_log.
class TargetToVelocity : public tether::Node {
 public:
  void declare(tether::Spec& s) override {
    s.doc("fault test: one VelocityCommand per Target");
    in_ = s.input<tether::Target>("target", "");
    out_ = s.output<tether::VelocityCommand>("velocity", "");
  }
  void process(tether::Context& ctx) override {
    tether::VelocityCommand v;
    v.linear = ctx.get(in_)->id;
    ctx.send(out_, v);
  }

 private:
  tether::Input<tether::Target> in_;
  tether::Output<tether::VelocityCommand> out_;
};

}  // namespace

TETHER_PLUGIN(PacedTargets, "f_paced_targets")
TETHER_PLUGIN(TargetToVelocity, "f_target_to_velocity")

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s sinks|hang DIR\n", argv[0]);
    return 2;
  }
  const std::string mode = argv[1], dir = argv[2];
  ::dup2(2, 1);  // one stream for the parent to read: the log and the error in order
  g_hang = mode == "hang";
  if (const char* fsize = std::getenv("FSIZE")) {
    const rlim_t n = std::strtoull(fsize, nullptr, 10);
    const rlimit lim{n, n};
    ::signal(SIGXFSZ, SIG_IGN);  // a write past the limit fails with EFBIG instead of killing
    if (::setrlimit(RLIMIT_FSIZE, &lim) != 0) return 3;
  }
  const bool buffered = std::getenv("BUFFERED") && std::string(std::getenv("BUFFERED")) == "1";

  tether::GraphDesc g;
  g.add_node("src", "f_paced_targets");
  g.add_node("rec", "mcap_recorder").params["path"] = tether::ConfigValue(dir + "/run.mcap");
  g.nodes.back().params["topics"] = tether::ConfigValue("/target");
  g.nodes.back().params["flush"] = tether::ConfigValue(!buffered);
  g.add_node("csv", "target_csv_writer").params["path"] = tether::ConfigValue(dir + "/targets.csv");
  g.nodes.back().params["buffered"] = tether::ConfigValue(buffered);
  g.add_node("cmd", "f_target_to_velocity");
  g.add_node("log", "command_log").params["path"] = tether::ConfigValue(dir + "/commands.csv");
  g.nodes.back().params["buffered"] = tether::ConfigValue(buffered);
  g.add_edge("src.target", "rec.in0");
  g.add_edge("src.target", "csv.target");
  g.add_edge("src.target", "cmd.target");
  g.add_edge("cmd.velocity", "log.command");
  tether::RunOptions o;
  o.watchdog_s = 0.5;
  return tether_test::run_interruptible(g, o, TETHER_PLUGIN_DIR);
}

// Fault injection: a run that cannot start all its threads (memory limit) fails cleanly: an
// error naming the limit, every started node stopped, no abort; on the worker pool the same
// graph needs few threads and runs.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "scratch.hpp"
#include "tether/plugin.hpp"
#include "tether/runtime.hpp"

using namespace tether;

namespace {

int stopped = 0;  // per process: the child counts its own

class Link : public Node {
 public:
  void declare(Spec& s) override {
    in_ = s.input<Any>("in", "anything");
    out_ = s.output_like(in_, "out", "the same");
  }
  void process(Context& ctx) override { ctx.forward(out_, ctx.packet(in_)); }
  void stop() override { ++stopped; }

 private:
  Input<Any> in_;
  Output<Any> out_;
};

size_t vm_size_bytes() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmSize:", 0) == 0) return std::stoull(line.substr(7)) * 1024;
  return 0;
}

// The graph of 60 links behind a 1 kHz clock (`count` ticks, 0: endless), run in a child
// process under an address-space limit that leaves room for a few thread stacks only.
struct Outcome {
  int status = 0;
  std::string error, stopped;
};

Outcome run_limited(int workers, int count) {
  PluginRegistry::global().load_default();
  const int links = 60;  // a thread each: 60 stacks of 8 MB, far past the limit set below
  std::string yaml = "nodes:\n  clock: {plugin: tick_source, params: {rate_hz: 1000, count: " +
                     std::to_string(count) + "}}\n";
  for (int i = 0; i < links; ++i) yaml += "  l" + std::to_string(i) + ": {plugin: t_fault_link}\n";
  yaml += "edges:\n  - clock.tick -> l0.in\n";
  for (int i = 1; i < links; ++i)
    yaml += "  - l" + std::to_string(i - 1) + ".out -> l" + std::to_string(i) + ".in\n";
  Diagnostics d;
  auto g = build_graph(load_graph_string(yaml, "threads.yaml", d), PluginRegistry::global(), d);
  EXPECT_TRUE(g) << d.format();
  const std::string report = tether_test::scratch_path("out_of_threads.txt");
  Outcome out;
  if (!g) return out;
  pid_t pid = fork();
  EXPECT_GE(pid, 0);
  if (pid == 0) {
    rlimit lim{};
    lim.rlim_cur = lim.rlim_max = vm_size_bytes() + (48u << 20);
    setrlimit(RLIMIT_AS, &lim);
    Runtime rt(*g);
    RunOptions o;
    o.watchdog_s = 0;
    o.workers = workers;
    RunResult r = rt.run(o);
    std::ofstream(report) << r.error << "\n" << stopped << "\n";
    _exit(r.exit_code());
  }
  EXPECT_EQ(waitpid(pid, &out.status, 0), pid);
  std::ifstream in(report);
  std::getline(in, out.error);
  std::getline(in, out.stopped);
  return out;
}

}  // namespace

TETHER_PLUGIN(Link, "t_fault_link")

// A thread per node (--workers -1): the run fails cleanly, naming the limit.
TEST(OutOfThreads, RunFailsCleanlyNamingTheLimit) {
  const Outcome o = run_limited(-1, 0);
  ASSERT_TRUE(WIFEXITED(o.status)) << "the child died of signal " << WTERMSIG(o.status);
  EXPECT_EQ(WEXITSTATUS(o.status), 1) << "a failed run, not a crash or a success";
  EXPECT_NE(o.error.find("cannot start thread"), std::string::npos) << o.error;
  EXPECT_NE(o.error.find("limit on threads or memory"), std::string::npos) << o.error;
  EXPECT_EQ(o.stopped, "60") << "every started node gets stop()";
}

// The worker pool (the default; two workers here, as on a two-core machine): the same 60 nodes
// need the source's thread and the workers', and run to the end under the same limit.
TEST(OutOfThreads, ThePoolRunsTheSameGraphUnderTheSameLimit) {
  const Outcome o = run_limited(2, 200);
  ASSERT_TRUE(WIFEXITED(o.status)) << "the child died of signal " << WTERMSIG(o.status);
  EXPECT_EQ(WEXITSTATUS(o.status), 0) << o.error;
  EXPECT_EQ(o.stopped, "60");
}

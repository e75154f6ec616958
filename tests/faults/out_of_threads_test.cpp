// Fault injection: a run that cannot start all its threads (memory limit) fails cleanly: an
// error naming the limit, every started node stopped, no abort.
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

}  // namespace

TETHER_PLUGIN(Link, "t_fault_link")

TEST(OutOfThreads, RunFailsCleanlyNamingTheLimit) {
  PluginRegistry::global().load_default();
  const int links = 60;  // one thread each: 60 stacks of 8 MB, far past the limit set below
  std::string yaml = "nodes:\n  clock: {plugin: tick_source, params: {rate_hz: 1000}}\n";
  for (int i = 0; i < links; ++i) yaml += "  l" + std::to_string(i) + ": {plugin: t_fault_link}\n";
  yaml += "edges:\n  - clock.tick -> l0.in\n";
  for (int i = 1; i < links; ++i)
    yaml += "  - l" + std::to_string(i - 1) + ".out -> l" + std::to_string(i) + ".in\n";
  Diagnostics d;
  auto g = build_graph(load_graph_string(yaml, "threads.yaml", d), PluginRegistry::global(), d);
  ASSERT_TRUE(g) << d.format();
  const std::string report = tether_test::scratch_path("out_of_threads.txt");

  pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    rlimit lim{};
    lim.rlim_cur = lim.rlim_max = vm_size_bytes() + (48u << 20);
    setrlimit(RLIMIT_AS, &lim);
    Runtime rt(*g);
    RunOptions o;
    o.watchdog_s = 0;
    RunResult r = rt.run(o);
    std::ofstream(report) << r.error << "\n" << stopped << "\n";
    _exit(r.ok ? 3 : r.exit_code());
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "the child died of signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 1) << "a failed run, not a crash or a success";
  std::ifstream in(report);
  std::string error, count;
  std::getline(in, error);
  std::getline(in, count);
  EXPECT_NE(error.find("cannot start thread"), std::string::npos) << error;
  EXPECT_NE(error.find("limit on threads or memory"), std::string::npos) << error;
  EXPECT_EQ(count, std::to_string(links)) << "every started node gets stop()";
}

// The real-time scheduler's worker pool: nodes without a thread of their own share one worker
// per core (RunOptions::workers). A node never runs on two workers at once, long chains of
// depth-1 blocking edges do not deadlock the few workers, a consumer that ends does not hold
// its producer forever, and the run needs sources + workers threads, not one per node.
// Nodes that can fire go on a ready queue, nearest the sinks first; a node that cannot fire
// is never looked at, and no wake-up is lost.
#include <gtest/gtest.h>
#include <dirent.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include "../../framework/core/ready_queue.hpp"
#include "../../framework/core/schedulers.hpp"
#include "test_nodes.hpp"
#include "tether/runtime.hpp"

using namespace tether;

namespace {

std::atomic<int> g_peak_threads{0};

int threads_now() {
  int n = 0;
  if (DIR* d = opendir("/proc/self/task")) {
    while (dirent* e = readdir(d))
      if (e->d_name[0] != '.') ++n;
    closedir(d);
  }
  return n;
}

// Forwards its input; fails the run if process() is entered while another call is inside,
// and notes the process's thread count.
class Exclusive : public Node {
 public:
  void declare(Spec& s) override {
    in_ = s.input<tt::Value>("in", "a value");
    out_ = s.output<tt::Value>("out", "the same value");
    s.param("busy_us", &busy_us_, 0, "time spent in each call").min(0);
  }
  void process(Context& ctx) override {
    if (inside_.fetch_add(1) != 0) throw std::runtime_error("process() entered twice at once");
    int n = threads_now(), peak = g_peak_threads.load();
    while (n > peak && !g_peak_threads.compare_exchange_weak(peak, n)) {
    }
    if (busy_us_ > 0) std::this_thread::sleep_for(std::chrono::microseconds(busy_us_));
    ctx.send(out_, *ctx.get(in_));
    inside_.fetch_sub(1);
  }

 private:
  Input<tt::Value> in_;
  Output<tt::Value> out_;
  int busy_us_ = 0;
  std::atomic<int> inside_{0};
};

std::unique_ptr<Graph> make(const std::string& yaml) {
  PluginRegistry::global().load_default();
  Diagnostics d;
  auto g = build_graph(load_graph_string(yaml, "pool.yaml", d), PluginRegistry::global(), d);
  EXPECT_TRUE(g) << d.format();
  return g;
}

RunResult run(Graph& g, int workers, const std::string& trace = "") {
  Runtime rt(g);
  RunOptions o;
  o.watchdog_s = 0;
  o.workers = workers;
  o.trace_path = trace;
  return rt.run(o);
}

std::vector<int64_t> values(const Graph& g, const std::string& node = "rec") {
  std::vector<int64_t> v;
  for (const auto& s : dynamic_cast<tt::Recorder*>(g.node(node))->seen) v.push_back(s.v);
  return v;
}

// count -> n exclusive nodes in a chain, every edge blocking with depth 1 -> rec.
std::string chain(int n, int count, int busy_us = 0) {
  std::string y = "nodes:\n  count: {plugin: t_counter, params: {count: " + std::to_string(count) +
                  "}}\n";
  for (int i = 0; i < n; ++i)
    y += "  x" + std::to_string(i) + ": {plugin: t_exclusive, params: {busy_us: " +
         std::to_string(busy_us) + "}}\n";
  y += "  rec: {plugin: t_recorder}\nedges:\n  - {from: count.value, to: x0.in, depth: 1}\n";
  for (int i = 1; i < n; ++i)
    y += "  - {from: x" + std::to_string(i - 1) + ".out, to: x" + std::to_string(i) +
         ".in, depth: 1}\n";
  y += "  - {from: x" + std::to_string(n - 1) + ".out, to: rec.value, depth: 1}\n";
  return y;
}

}  // namespace

TETHER_PLUGIN(Exclusive, "t_exclusive")

// Two workers for forty nodes on depth-1 blocking edges: a worker that waited in a push for
// room would hold the consumer's only chance to run; pool nodes fire only with room.
TEST(WorkerPool, ALongChainOfDepthOneEdgesOnTwoWorkersDeliversEverythingInOrder) {
  auto g = make(chain(40, 2000));
  g_peak_threads = 0;
  const int before = threads_now();
  const RunResult r = run(*g, 2);
  ASSERT_TRUE(r.ok) << r.error;
  const auto v = values(*g);
  ASSERT_EQ(v.size(), 2000u);
  for (size_t i = 0; i < v.size(); ++i) ASSERT_EQ(v[i], static_cast<int64_t>(i));
  // The supervisor, the source and two workers (the test's own threads besides).
  EXPECT_LE(g_peak_threads.load(), before + 4);
  for (const auto& e : r.edges) EXPECT_EQ(e.dropped, 0u) << e.from << " -> " << e.to;
}

TEST(WorkerPool, ANodeNeverRunsOnTwoWorkersAtOnce) {
  // Fan-out to four busy nodes and a join-free fan-in through a recorder each, on 4 workers.
  std::string y = "nodes:\n  count: {plugin: t_counter, params: {count: 300}}\n";
  for (int i = 0; i < 4; ++i)
    y += "  x" + std::to_string(i) + ": {plugin: t_exclusive, params: {busy_us: 50}}\n  rec" +
         std::to_string(i) + ": {plugin: t_recorder}\n";
  y += "edges:\n";
  for (int i = 0; i < 4; ++i)
    y += "  - count.value -> x" + std::to_string(i) + ".in\n  - x" + std::to_string(i) +
         ".out -> rec" + std::to_string(i) + ".value\n";
  auto g = make(y);
  const RunResult r = run(*g, 4);
  ASSERT_TRUE(r.ok) << r.error;
  for (int i = 0; i < 4; ++i) EXPECT_EQ(values(*g, "rec" + std::to_string(i)).size(), 300u);
}

TEST(WorkerPool, AThreadPerNodeIsStillThereOnRequest) {
  auto g = make(chain(12, 500));
  g_peak_threads = 0;
  const int before = threads_now();
  const RunResult r = run(*g, -1);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(values(*g).size(), 500u);
  EXPECT_GE(g_peak_threads.load(), before + 13);  // 12 + rec + source + supervisor, mostly alive
}

// An exact join ends when one input ends; its other producer, blocked on a full queue, used to
// wait for room forever. Now the ended consumer drops what comes, counted as drops.
TEST(WorkerPool, AConsumerThatEndsDoesNotHoldItsProducer) {
  for (int workers : {0, -1}) {
    auto g = make(R"(
nodes:
  few: {plugin: t_counter, params: {count: 5}}
  many: {plugin: t_counter, params: {count: 5000, offset_ms: 1000}}
  join: {plugin: t_join_exact}
  rec: {plugin: t_recorder}
edges:
  - {from: few.value, to: join.a, depth: 2}
  - {from: many.value, to: join.b, depth: 2}
  - join.sum -> rec.value
)");
    const auto t0 = std::chrono::steady_clock::now();
    const RunResult r = run(*g, workers);
    EXPECT_TRUE(r.ok) << r.error;
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(20)) << workers;
    uint64_t dropped = 0;
    for (const auto& e : r.edges) dropped += e.dropped;
    EXPECT_GT(dropped, 0u) << workers;
  }
}

TEST(WorkerPool, TracesNameThePoolWorkers) {
  auto g = make(chain(3, 200));
  const std::string path = ::testing::TempDir() + "/pool_trace.json";
  ASSERT_TRUE(run(*g, 2, path).ok);
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  // Which of the two workers fires the nodes is the scheduler's choice (on a loaded machine one
  // may do it all): a worker that ran something is named as a pool worker.
  EXPECT_NE(s.str().find("\"args\":{\"name\":\"pool "), std::string::npos) << s.str().substr(0, 400);
  EXPECT_NE(s.str().find("\"args\":{\"name\":\"count\"}"), std::string::npos);
}

namespace {

std::atomic<int64_t> g_delivered{0};

// A source that sends nothing: it ends once `until` messages reached t_tally, which ends the
// idle nodes it feeds.
class IdleUntil : public Node {
 public:
  void declare(Spec& s) override {
    out_ = s.output<tt::Value>("out", "nothing, ever");
    s.param("until", &until_, 1, "end when t_tally has seen this many").min(1);
  }
  void process(Context& ctx) override {
    if (g_delivered.load() >= until_) ctx.finish();
    else ctx.sleep_until(now_ns() + 1'000'000);
  }

 private:
  Output<tt::Value> out_;
  int64_t until_ = 1;
};

// A recorder that also counts into g_delivered.
class Tally : public tt::Recorder {
 public:
  void process(Context& ctx) override {
    tt::Recorder::process(ctx);
    g_delivered.fetch_add(1);
  }
};

// Runs `g` on a thread; a run that has not ended after `limit` is a lost wake-up (the pool's
// safety timeout is off in these tests): it is reported and stopped.
RunResult run_or_hang(Graph& g, int workers, std::chrono::seconds limit, bool& hung) {
  Runtime rt(g);
  RunOptions o;
  o.watchdog_s = 0;
  o.workers = workers;
  RunResult r;
  std::atomic<bool> finished{false};
  std::thread t([&] {
    r = rt.run(o);
    finished = true;
  });
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!finished && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  hung = !finished;
  while (!finished) {  // each request goes further: drain, then abandon
    rt.request_stop();
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  t.join();
  return r;
}

// The safety net (an idle worker looks again after 100 ms) would hide a lost wake-up as a
// slow run: these tests turn it off, so a lost one is a run that never ends.
struct NoSafetyNet {
  NoSafetyNet() { detail::set_pool_idle_timeout_ns(0); }
  ~NoSafetyNet() { detail::set_pool_idle_timeout_ns(100'000'000); }
};

}  // namespace

TETHER_PLUGIN(IdleUntil, "t_idle_until")
TETHER_PLUGIN(Tally, "t_tally")

TEST(WorkerPool, AChainOnThePoolDeliversEveryMessageInOrderWithOneTwoOrThreeWorkers) {
  NoSafetyNet guard;
  for (int workers : {1, 2, 3}) {
    auto g = make(chain(4, 3000));
    bool hung = false;
    const RunResult r = run_or_hang(*g, workers, std::chrono::seconds(60), hung);
    ASSERT_FALSE(hung) << workers << " workers: the run never ended (a lost wake-up)";
    ASSERT_TRUE(r.ok) << r.error;
    const auto v = values(*g);
    ASSERT_EQ(v.size(), 3000u) << workers;
    for (size_t i = 0; i < v.size(); ++i) ASSERT_EQ(v[i], static_cast<int64_t>(i)) << workers;
  }
}

// A thousand pool nodes that never receive anything beside a busy chain: the chain delivers
// everything, and the workers never look at an idle node until its input ends (each is taken
// off the ready queue once, to end). A pool that scanned every node on each wake-up would take
// them off millions of times.
TEST(WorkerPool, AThousandIdleNodesBesideABusyChainAreNeverLookedAtUntilTheyEnd) {
  NoSafetyNet guard;
  const int idle = 1000, messages = 3000, chain_nodes = 4;
  std::string y = "nodes:\n  count: {plugin: t_counter, params: {count: " +
                  std::to_string(messages) + "}}\n";
  for (int i = 0; i < chain_nodes; ++i) y += "  x" + std::to_string(i) + ": {plugin: t_exclusive}\n";
  y += "  rec: {plugin: t_tally}\n  quiet: {plugin: t_idle_until, params: {until: " +
       std::to_string(messages) + "}}\n";
  for (int i = 0; i < idle; ++i) y += "  idle" + std::to_string(i) + ": {plugin: t_exclusive}\n";
  y += "edges:\n  - {from: count.value, to: x0.in, depth: 4}\n";
  for (int i = 1; i < chain_nodes; ++i)
    y += "  - {from: x" + std::to_string(i - 1) + ".out, to: x" + std::to_string(i) +
         ".in, depth: 4}\n";
  y += "  - {from: x" + std::to_string(chain_nodes - 1) + ".out, to: rec.value, depth: 4}\n";
  for (int i = 0; i < idle; ++i) y += "  - quiet.out -> idle" + std::to_string(i) + ".in\n";
  auto g = make(y);
  g_delivered = 0;
  detail::pool_counters().reset();
  bool hung = false;
  const RunResult r = run_or_hang(*g, 2, std::chrono::seconds(60), hung);
  ASSERT_FALSE(hung) << "the run never ended (a lost wake-up)";
  ASSERT_TRUE(r.ok) << r.error;
  const auto v = values(*g);
  ASSERT_EQ(v.size(), static_cast<size_t>(messages));
  for (size_t i = 0; i < v.size(); ++i) ASSERT_EQ(v[i], static_cast<int64_t>(i));
  auto& c = detail::pool_counters();
  // Every pop fires a chain node at least once or ends a node: at most one per message and
  // chain node, plus one end per node.
  const uint64_t bound = static_cast<uint64_t>(chain_nodes + 1) * messages + chain_nodes + 1 + idle;
  EXPECT_LE(c.pops.load(), bound);
  EXPECT_GE(c.pops.load(), static_cast<uint64_t>(idle));  // each idle node ended once
  EXPECT_EQ(c.pushes.load(), c.pops.load());  // everything queued was fired, once
}

// The kernel's own count of the workers a push took out of their sleep: with three asleep, one.
// (A push that woke every worker, as the pool did before the ready queue, counts three.)
TEST(ReadyQueue, APushWakesOneSleepingWorker) {
  detail::ReadyQueue q;
  std::atomic<bool> done{false};
  std::atomic<int> returns{0};
  std::vector<std::thread> workers;
  for (int i = 0; i < 3; ++i)
    workers.emplace_back([&] {
      q.wait(q.epoch(), 0, 0);  // one sleep each: a worker woken does not sleep again
      ++returns;
      while (!done) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    });
  for (int i = 0; i < 2000 && q.sleepers() < 3; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const int asleep = q.sleepers();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // all three inside futex_wait
  if (asleep == 3) q.push({0, 1});
  for (int i = 0; i < 2000 && returns.load() < 1; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const uint64_t wakes = q.wakes(), woken = q.woken();
  const int returned = returns.load();
  done = true;
  q.wake_all();
  for (auto& t : workers) t.join();
  ASSERT_EQ(asleep, 3) << "the three workers never all slept";
  EXPECT_EQ(wakes, 1u);
  EXPECT_EQ(woken, 1u);
  EXPECT_EQ(returned, 1);
}

// Many short messages through joins, merges and depth-1 edges on few workers, for a few
// seconds: every message arrives, and no run waits for a wake-up that was lost (the safety
// timeout is off, so a lost one would stall the run for good).
TEST(WorkerPool, NoWakeUpIsLostUnderManyShortMessagesOnFewWorkers) {
  NoSafetyNet guard;
  const int n = 10000;
  const std::string y = R"(
nodes:
  a: {plugin: t_counter, params: {count: )" + std::to_string(n) + R"(}}
  b: {plugin: t_counter, params: {count: )" + std::to_string(n) + R"(}}
  a1: {plugin: t_exclusive}
  b1: {plugin: t_exclusive}
  join: {plugin: t_join_exact}
  j1: {plugin: t_exclusive}
  any: {plugin: t_join_any}
  rec: {plugin: t_recorder}
  rec_any: {plugin: t_recorder}
edges:
  - {from: a.value, to: a1.in, depth: 1}
  - {from: b.value, to: b1.in, depth: 1}
  - {from: a1.out, to: join.a, depth: 1}
  - {from: b1.out, to: join.b, depth: 2}
  - {from: join.sum, to: j1.in, depth: 1}
  - {from: j1.out, to: rec.value, depth: 1}
  - {from: a1.out, to: any.a, depth: 3}
  - {from: b1.out, to: any.b, depth: 3}
  - {from: any.sum, to: rec_any.value, depth: 1}
)";
  const auto t0 = std::chrono::steady_clock::now();
  int runs = 0;
  // At least three runs, and on for about three seconds (more runs on a faster machine).
  while (runs < 3 || std::chrono::steady_clock::now() - t0 < std::chrono::seconds(3)) {
    const int workers = 1 + runs % 3;
    auto g = make(y);
    bool hung = false;
    const RunResult r = run_or_hang(*g, workers, std::chrono::seconds(60), hung);
    ASSERT_FALSE(hung) << "run " << runs << " on " << workers << " workers never ended";
    ASSERT_TRUE(r.ok) << r.error;
    const auto v = values(*g);
    ASSERT_EQ(v.size(), static_cast<size_t>(n)) << "run " << runs;
    for (size_t i = 0; i < v.size(); ++i) ASSERT_EQ(v[i], static_cast<int64_t>(i * 1000 + i));
    EXPECT_EQ(values(*g, "rec_any").size(), static_cast<size_t>(2 * n)) << "run " << runs;
    for (const auto& e : r.edges) ASSERT_EQ(e.dropped, 0u) << e.from << " -> " << e.to;
    if (++runs >= 50) break;
  }
}

// The ready queue's order, without threads: lower rank (nearer the sinks) first, on equal ranks
// the node later in topological order, on equal both the lower pool index.
TEST(ReadyQueue, NodesNearerTheSinksArePoppedFirst) {
  detail::ReadyQueue q;
  q.push({3, 0, 0});  // the head of a chain
  q.push({0, 5, 1});  // a sink
  q.push({2, 1, 2});
  q.push({1, 3, 3});
  q.push({1, 4, 4});  // same rank as 3, later in topological order
  q.push({0, 5, 0});  // a tie in both: the lower index
  std::vector<int> ids;
  detail::ReadyQueue::Item it;
  while (q.try_pop(it)) ids.push_back(it.id);
  EXPECT_EQ(ids, (std::vector<int>{0, 1, 4, 3, 2, 0}));
  EXPECT_EQ(q.size(), 0u);
  EXPECT_FALSE(q.try_pop(it));
}

// The ranks the pool gives a graph: the longest path down to a node that feeds no other, so a
// consumer always ranks below its producer; a delayed (feedback) edge does not count.
TEST(ReadyQueue, RanksAreTheDistanceToTheSinks) {
  auto g = make(R"(
nodes:
  count: {plugin: t_counter}
  x: {plugin: t_exclusive}
  y: {plugin: t_exclusive}
  z: {plugin: t_exclusive}
  rec: {plugin: t_recorder}
  side: {plugin: t_recorder}
  plant: {plugin: t_plant}
  ctl: {plugin: t_scale}
edges:
  - count.value -> x.in
  - x.out -> y.in
  - y.out -> z.in
  - z.out -> rec.value
  - x.out -> side.value
  - plant.value -> ctl.in
  - {from: ctl.out, to: plant.u, delayed: true}
)");
  ASSERT_TRUE(g);
  const std::vector<int> rank = detail::sink_distance(*g);
  auto at = [&](const char* name) { return rank[g->find(name)]; };
  EXPECT_EQ(at("rec"), 0);
  EXPECT_EQ(at("side"), 0);
  EXPECT_EQ(at("z"), 1);
  EXPECT_EQ(at("y"), 2);
  EXPECT_EQ(at("x"), 3);  // the longer way, through y and z, not the one hop to side
  EXPECT_EQ(at("count"), 4);
  EXPECT_EQ(at("ctl"), 0);  // its only edge is the delayed one back to the plant
  EXPECT_EQ(at("plant"), 1);
  // So when y and z are both ready, the queue hands out z first.
  detail::ReadyQueue q;
  q.push({at("y"), 0, 0});
  q.push({at("z"), 0, 1});
  detail::ReadyQueue::Item it;
  ASSERT_TRUE(q.try_pop(it));
  EXPECT_EQ(it.id, 1);
}

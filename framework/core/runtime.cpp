// Runtime::run: wires queues and runners, starts the nodes, runs a scheduler under a
// supervisor (stop requests, stall watchdog), stops every node and gathers statistics.
#include "tether/runtime.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <fmt/format.h>
#include <unistd.h>

#include <condition_variable>
#include <csignal>
#include <mutex>
#include <map>
#include <set>
#include <thread>

#include "schedulers.hpp"

namespace tether {

using detail::EdgeQueue;
using detail::NodeRunner;
using detail::RunShared;

namespace {

std::string endpoint(const EdgeDesc& d, bool from) {
  return from ? d.from_node + "." + d.from_port : d.to_node + "." + d.to_port;
}

/// Watches a run from its own thread: turns stop requests into stop/abort and reports stalls.
class Supervisor {
 public:
  Supervisor(RunShared& shared, detail::Runners& runners, const Graph& graph,
             std::vector<std::unique_ptr<EdgeQueue>>& queues, std::atomic<int>& requests,
             double watchdog_s)
      : shared_(shared), runners_(runners), graph_(graph), queues_(queues), requests_(requests),
        watchdog_ns_(static_cast<int64_t>(watchdog_s * 1e9)) {
    thread_ = std::thread([this] { loop(); });
  }
  ~Supervisor() {
    {
      std::lock_guard<std::mutex> lock(m_);
      done_ = true;
    }
    wake_.notify_one();  // the run is over: do not wait out the polling period
    thread_.join();
  }
  bool interrupted() const { return interrupted_; }

 private:
  void loop() {
    int handled = 0;
    std::unique_lock<std::mutex> lock(m_);
    while (!done_) {
      int r = requests_.load();
      if (r > handled) {
        handled = r;
        interrupted_ = true;
        if (r == 1) {
          spdlog::info("stop requested: ending sources, draining queues (again to abandon them)");
          shared_.stopping.store(true);
        } else {
          spdlog::warn("second stop request: abandoning queued messages");
          shared_.stopping.store(true);
          shared_.abort.store(true);
        }
        shared_.wake_all();
      }
      if (watchdog_ns_ > 0) check_stalls();
      wake_.wait_for(lock, std::chrono::milliseconds(20));
    }
  }

  void check_stalls() {
    int64_t now = now_ns();
    for (auto& r : runners_) {
      int64_t since = r->busy_since.load(std::memory_order_relaxed);
      if (since == 0 || now - since < watchdog_ns_ || reported_.count({r.get(), since})) continue;
      reported_.insert({r.get(), since});
      std::string depths;
      for (size_t e = 0; e < graph_.edges.size(); ++e) {
        const auto& ge = graph_.edges[e];
        EdgeQueue& q = *queues_[e];
        depths += fmt::format("\n  {} -> {}: {}/{}", endpoint(ge.desc, true), endpoint(ge.desc, false),
                              q.size(), q.capacity());
        int64_t blocked = q.blocked_since.load();
        if (blocked) depths += fmt::format(" (full: '{}' blocked for {:.1f} s)", ge.desc.from_node,
                                           (now - blocked) / 1e9);
      }
      spdlog::error("watchdog: node '{}' (plugin '{}') has not returned from process() for "
                    "{:.1f} s; queue depths:{}",
                    r->gn.desc.name, r->gn.desc.plugin, (now - since) / 1e9, depths);
    }
  }

  RunShared& shared_;
  detail::Runners& runners_;
  const Graph& graph_;
  std::vector<std::unique_ptr<EdgeQueue>>& queues_;
  std::atomic<int>& requests_;
  int64_t watchdog_ns_;
  std::mutex m_;
  std::condition_variable wake_;
  bool done_ = false;
  bool interrupted_ = false;
  std::set<std::pair<NodeRunner*, int64_t>> reported_;
  std::thread thread_;
};

NodeStats node_stats(const NodeRunner& r) {
  NodeStats s;
  s.name = r.gn.desc.name;
  std::vector<int64_t> d = r.durations_ns;
  s.messages = d.size();
  if (d.empty()) return s;
  double sum = 0;
  for (auto x : d) sum += static_cast<double>(x);
  s.mean_us = sum / d.size() / 1e3;
  auto pct = [&](double q) {
    size_t k = std::min(d.size() - 1, static_cast<size_t>(q * (d.size() - 1) + 0.5));
    std::nth_element(d.begin(), d.begin() + k, d.end());
    return d[k] / 1e3;
  };
  s.p50_us = pct(0.5);
  s.p99_us = pct(0.99);
  s.max_us = *std::max_element(d.begin(), d.end()) / 1e3;
  return s;
}

}  // namespace

void Runtime::request_stop() { stop_requests_.fetch_add(1); }

RunResult Runtime::run(const RunOptions& options) {
  RunResult result;
  int64_t t_start = now_ns();
  RunShared shared;
  shared.deterministic = options.deterministic;
  shared.tracing = !options.trace_path.empty();
  shared.trace_limit = options.trace_limit;
  shared.spin_ns = static_cast<int64_t>(options.spin_us) * 1000;

  detail::Runners runners;
  for (auto& gn : graph_.nodes) runners.push_back(std::make_unique<NodeRunner>(gn, shared));
  std::vector<std::unique_ptr<EdgeQueue>> queues;
  for (const auto& e : graph_.edges) {
    // An edge into a latest() input carries a value, not a stream: it never blocks.
    bool latest = graph_.nodes[e.to].spec.inputs()[e.to_port].mode == InputMode::Latest;
    QueuePolicy policy = latest ? QueuePolicy::KeepLatest : e.desc.policy;
    queues.push_back(std::make_unique<EdgeQueue>(policy, e.desc.depth, !options.deterministic));
    runners[e.to]->inputs[e.to_port] = queues.back().get();
    runners[e.from]->outputs[e.from_port].push_back(queues.back().get());
    shared.queues.push_back(queues.back().get());
  }

  // Start in topological order; a failure stops the nodes already started.
  std::vector<int> started;
  for (int i : graph_.topo_order) {
    GraphNode& gn = graph_.nodes[i];
    try {
      gn.node->start(gn.params);
      started.push_back(i);
    } catch (const std::exception& e) {
      shared.fail(gn.desc.name, std::string("start: ") + e.what());
      break;
    }
  }

  if (started.size() == graph_.nodes.size()) {
    Supervisor supervisor(shared, runners, graph_, queues, stop_requests_, options.watchdog_s);
    if (options.deterministic) detail::run_deterministic(runners, graph_.topo_order, shared);
    else detail::run_realtime(runners, shared);
    result.interrupted = supervisor.interrupted();
  }
  result.wall_s = (now_ns() - t_start) / 1e9;  // the run itself, not the statistics below

  for (int i : started) {
    GraphNode& gn = graph_.nodes[i];
    try {
      gn.node->stop();
    } catch (const std::exception& e) {
      shared.fail(gn.desc.name, std::string("stop: ") + e.what());
    }
  }

  result.ok = shared.error.empty();
  result.error = shared.error;
  result.failed_node = shared.failed_node;
  for (auto& r : runners) result.nodes.push_back(node_stats(*r));
  for (size_t e = 0; e < graph_.edges.size(); ++e) {
    EdgeStats s;
    s.from = endpoint(graph_.edges[e].desc, true);
    s.to = endpoint(graph_.edges[e].desc, false);
    s.delivered = queues[e]->delivered.load();
    s.dropped = queues[e]->dropped.load();
    s.max_depth = queues[e]->max_depth;
    result.edges.push_back(s);
  }
  if (!options.trace_path.empty()) {
    try {
      detail::write_trace(options.trace_path, runners);
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
    }
  }
  return result;
}

static std::atomic<Runtime*> g_signal_runtime{nullptr};
static std::atomic<int> g_signal_count{0};

static void on_signal(int) {
  // Third signal: the graph does not stop; leave now.
  if (g_signal_count.fetch_add(1) >= 2) _exit(130);
  if (Runtime* rt = g_signal_runtime.load()) rt->request_stop();
}

void install_signal_handlers(Runtime* rt) {
  g_signal_runtime.store(rt);
  g_signal_count.store(0);
  struct sigaction sa {};
  sa.sa_handler = rt ? on_signal : SIG_DFL;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace tether

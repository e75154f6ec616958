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
#include <system_error>
#include <thread>

#include "run_session.hpp"
#include "schedulers.hpp"

namespace tether {

using detail::EdgeQueue;
using detail::NodeRunner;
using detail::RunShared;
using detail::LatencyHistogram;
using detail::ParamApplied;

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
  std::lock_guard<std::mutex> lock(r.stats_mutex);
  const LatencyHistogram& d = r.durations;
  s.messages = d.count();
  if (d.count() > 0) {
    s.mean_us = d.mean() / 1e3;
    s.p50_us = d.quantile(0.5) / 1e3;
    s.p99_us = d.quantile(0.99) / 1e3;
    s.max_us = d.max() / 1e3;
  }
  if (r.latency.count() > 0) {
    s.latency_samples = r.latency.count();
    s.latency_p50_us = r.latency.quantile(0.5) / 1e3;
    s.latency_p99_us = r.latency.quantile(0.99) / 1e3;
    s.latency_max_us = r.latency.max() / 1e3;
  }
  s.counters = r.counters;
  return s;
}

/// The ports of a declaration, for comparing two declarations of one node.
std::string shape(const Spec& s) {
  std::string out;
  for (const auto& p : s.inputs())
    out += "in " + p.name + ":" + p.type + (p.mode == InputMode::Latest ? " latest" : "") + "; ";
  for (const auto& p : s.outputs()) out += "out " + p.name + ":" + p.type + "; ";
  for (const auto& p : s.params()) out += "param " + p.name + "; ";
  return out;
}

}  // namespace

namespace detail {

std::string check_param_change(const GraphNode& gn, const std::string& param,
                               const ConfigValue& value, ParamValue& out) {
  const std::string who = "node '" + gn.desc.name + "': ";
  const ParamSpec* ps = gn.spec.find_param(param);
  if (!ps) {
    std::vector<std::string> names;
    for (const auto& p : gn.spec.params()) names.push_back(p.name);
    return who + "unknown parameter '" + param + "'" + did_you_mean(param, names) +
           " (`tether inspect " + gn.desc.plugin + "` lists its parameters)";
  }
  if (!ps->dynamic)
    return who + "parameter '" + param + "' is read once at start and cannot change while " +
           "the graph runs; set it in the graph file or with --set";
  std::string err = ps->parse(value, out);
  return err.empty() ? "" : who + "parameter '" + param + "' " + err;
}

RunSession::RunSession(Graph& graph, const RunOptions& options, std::atomic<int>& stop_requests)
    : graph_(graph), options_(options), stop_requests_(stop_requests) {
  shared_.deterministic = options.deterministic;
  shared_.tracing = !options.trace_path.empty();
  shared_.trace_limit = options.trace_limit;
  shared_.spin_ns = static_cast<int64_t>(options.spin_us) * 1000;
  shared_.workers = options.workers;
}

RunSession::~RunSession() { stop(); }

bool RunSession::prepare() {
  // A node lives for one run: every run declares fresh instances, made as validation made them.
  for (auto& gn : graph_.nodes) {
    std::unique_ptr<Node> node;
    Spec spec(&gn.desc.params);
    try {
      if (!gn.create) throw std::logic_error("the graph has no way to create its nodes");
      node = gn.create();
      node->declare(spec);
    } catch (const std::exception& e) {
      shared_.fail(gn.desc.name, std::string("declare: ") + e.what());
      return false;
    }
    if (shape(spec) != shape(gn.spec)) {
      shared_.fail(gn.desc.name, "plugin '" + gn.desc.plugin + "' declared other ports or " +
                                     "parameters for this run than when the graph was checked; " +
                                     "declare() may depend only on the node's parameters");
      return false;
    }
    spec.clear_config();
    gn.spec = std::move(spec);
    gn.node = std::move(node);
  }
  for (auto& gn : graph_.nodes) {
    runners_.push_back(std::make_unique<NodeRunner>(gn, gn.spec, shared_));
    runners_.back()->index = static_cast<int>(runners_.size()) - 1;
  }
  for (const auto& e : graph_.edges) {
    // An edge into a latest() input carries a value, not a stream: it never blocks.
    bool latest = graph_.nodes[e.to].spec.inputs()[e.to_port].mode == InputMode::Latest;
    QueuePolicy policy = latest ? QueuePolicy::KeepLatest : e.desc.policy;
    queues_.push_back(std::make_unique<EdgeQueue>(policy, e.desc.depth, !options_.deterministic));
    runners_[e.to]->inputs[e.to_port] = queues_.back().get();
    runners_[e.from]->outputs[e.from_port].push_back(queues_.back().get());
    shared_.queues.push_back(queues_.back().get());
  }
  for (auto& r : runners_)  // sources in the graph file's order
    if (r->is_source) sources_.push_back(r.get());
  for (int i : graph_.topo_order)
    if (!runners_[i]->is_source) others_.push_back(runners_[i].get());

  if (!options_.param_changes.empty() && !options_.deterministic) {
    shared_.fail(options_.param_changes[0].node,
                 "scripted parameter changes need the deterministic scheduler; in real-time "
                 "runs change parameters with Runtime::set_param while the graph runs");
    return false;
  }
  for (const auto& c : options_.param_changes) {
    int n = graph_.find(c.node);
    ParamValue v;
    std::string err = n < 0 ? "no node named '" + c.node + "'"
                            : check_param_change(graph_.nodes[n], c.param, c.value, v);
    if (!err.empty()) {
      shared_.fail(c.node, "scripted change at round " + std::to_string(c.round) + ": " + err);
      return false;
    }
  }
  return true;
}

EdgeQueue* RunSession::add_feed(int node, int input) {
  queues_.push_back(std::make_unique<EdgeQueue>(QueuePolicy::Block, 8, false));
  runners_[node]->inputs[input] = queues_.back().get();
  shared_.queues.push_back(queues_.back().get());
  return queues_.back().get();
}

EdgeQueue* RunSession::add_tap(int node, int output) {
  queues_.push_back(std::make_unique<EdgeQueue>(QueuePolicy::Block, 8, false));
  runners_[node]->outputs[output].push_back(queues_.back().get());
  return queues_.back().get();
}

bool RunSession::start() {
  for (int i : graph_.topo_order) {
    GraphNode& gn = graph_.nodes[i];
    try {
      for (const auto& ps : gn.spec.params())
        if (ps.bind) ps.bind(gn.params.raw(ps.name));
      gn.node->start(gn.params);
      started_.push_back(i);
    } catch (const std::exception& e) {
      shared_.fail(gn.desc.name, std::string("start: ") + e.what());
      return false;
    }
  }
  return true;
}

void RunSession::apply_scripted(uint64_t round) {
  for (const auto& c : options_.param_changes) {
    if (c.round != round) continue;
    int n = graph_.find(c.node);
    ParamValue v;
    if (check_param_change(graph_.nodes[n], c.param, c.value, v).empty())
      runners_[n]->queue_change(c.param, std::move(v));
  }
}

bool RunSession::round() {
  if (shared_.abort.load()) return false;
  apply_scripted(round_);
  ++round_;
  for (auto& r : runners_)
    if (r->has_pending()) r->apply_pending();
  if (shared_.abort.load()) return false;
  return deterministic_round(sources_, others_, shared_);
}

void RunSession::run() {
  std::unique_ptr<Supervisor> supervisor;
  try {
    supervisor = std::make_unique<Supervisor>(shared_, runners_, graph_, queues_, stop_requests_,
                                              options_.watchdog_s);
  } catch (const std::system_error& e) {
    shared_.fail(graph_.nodes.empty() ? "(runtime)" : graph_.nodes[0].desc.name,
                 std::string("cannot start the supervisor thread (") + e.what() +
                     "): the system's limit on threads or memory is reached");
    return;
  }
  started_ns_ = now_ns();
  if (options_.deterministic) {
    while (round()) {
    }
  } else {
    run_realtime(runners_, shared_, graph_);
  }
  interrupted_ = supervisor->interrupted();
}

void RunSession::stop() {
  if (stopped_) return;
  stopped_ = true;
  for (int i : started_) {
    GraphNode& gn = graph_.nodes[i];
    try {
      gn.node->stop();
    } catch (const std::exception& e) {
      shared_.fail(gn.desc.name, std::string("stop: ") + e.what());
    }
  }
}

RunResult RunSession::live() const {
  RunResult result;
  const int64_t t0 = started_ns_.load();
  result.wall_s = t0 ? (now_ns() - t0) / 1e9 : 0;
  for (const auto& r : runners_) result.nodes.push_back(node_stats(*r));
  for (size_t e = 0; e < graph_.edges.size(); ++e) {
    EdgeStats s;
    s.from = endpoint(graph_.edges[e].desc, true);
    s.to = endpoint(graph_.edges[e].desc, false);
    s.delivered = queues_[e]->delivered.load();
    s.dropped = queues_[e]->dropped.load();
    s.depth = queues_[e]->size();
    result.edges.push_back(s);
  }
  return result;
}

void RunSession::set_taps(const Runtime::OutputTap* tap,
                          const std::vector<std::unique_ptr<std::atomic<bool>[]>>& tapped) {
  for (size_t i = 0; i < runners_.size(); ++i) {
    runners_[i]->tap = tap;
    runners_[i]->tapped = tap ? tapped[i].get() : nullptr;
  }
}

RunResult RunSession::result(double wall_s) {
  RunResult result;
  result.wall_s = wall_s;
  result.interrupted = interrupted_;
  result.ok = shared_.error.empty();
  result.error = shared_.error;
  result.failed_node = shared_.failed_node;
  for (auto& r : runners_) result.nodes.push_back(node_stats(*r));
  for (size_t e = 0; e < graph_.edges.size(); ++e) {
    EdgeStats s;
    s.from = endpoint(graph_.edges[e].desc, true);
    s.to = endpoint(graph_.edges[e].desc, false);
    s.delivered = queues_[e]->delivered.load();
    s.dropped = queues_[e]->dropped.load();
    s.max_depth = queues_[e]->max_depth;
    result.edges.push_back(s);
  }
  if (!options_.trace_path.empty()) {
    try {
      write_trace(options_.trace_path, runners_, shared_.thread_names);
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
    }
  }
  return result;
}

std::string RunSession::set_param(int node, const std::string& param, const ConfigValue& value) {
  ParamValue v;
  std::string err = check_param_change(graph_.nodes[node], param, value, v);
  if (err.empty()) runners_[node]->queue_change(param, std::move(v));
  return err;
}

std::vector<ParamState> RunSession::params(int node) const {
  return runners_[node]->current_params();
}

void RunSession::set_listener(ParamApplied listener) {
  for (auto& r : runners_) r->on_applied = listener;
}

}  // namespace detail

static std::atomic<Runtime*> g_signal_runtime{nullptr};
static std::atomic<int> g_signal_count{0};
static std::atomic<int> g_first_signal{0};

Runtime::Runtime(Graph& graph) : graph_(graph) {
  for (const auto& gn : graph_.nodes) {
    const size_t n = gn.spec.outputs().size();
    tapped_.push_back(std::make_unique<std::atomic<bool>[]>(n));
    for (size_t o = 0; o < n; ++o) tapped_.back()[o].store(false);
  }
}
Runtime::~Runtime() = default;

void Runtime::request_stop() { stop_requests_.fetch_add(1); }

RunResult Runtime::run(const RunOptions& options) {
  int64_t t_start = now_ns();
  detail::RunSession session(graph_, options, stop_requests_);
  std::shared_ptr<const OutputTap> tap;  // kept for the run even if set_output_tap changes it
  bool ready;
  {
    std::lock_guard<std::mutex> lock(session_mutex_);
    ready = session.prepare();
    if (ready) {
      if (listener_) {
        auto l = listener_;
        session.set_listener([l](const std::string& n, const std::string& p,
                                 const ParamValue& v) { (*l)(n, p, v); });
      }
      tap = tap_;
      session.set_taps(tap.get(), tapped_);
      session_ = &session;
    }
  }
  if (ready && session.start()) session.run();
  double wall_s = (now_ns() - t_start) / 1e9;  // the run itself, not the statistics below
  {
    std::lock_guard<std::mutex> lock(session_mutex_);
    session_ = nullptr;
  }
  session.stop();
  RunResult r = session.result(wall_s);
  if (r.interrupted) r.signal = g_first_signal.load();
  return r;
}

std::string Runtime::set_param(const std::string& node, const std::string& param,
                               const ConfigValue& value) {
  std::lock_guard<std::mutex> lock(session_mutex_);
  int n = graph_.find(node);
  if (n < 0) {
    std::vector<std::string> names;
    for (const auto& gn : graph_.nodes) names.push_back(gn.desc.name);
    return "no node named '" + node + "' in the graph" + did_you_mean(node, names);
  }
  if (session_) return session_->set_param(n, param, value);
  ParamValue v;
  std::string err = detail::check_param_change(graph_.nodes[n], param, value, v);
  if (err.empty()) graph_.nodes[n].params.set(param, std::move(v));
  return err;
}

std::vector<ParamState> Runtime::get_params(const std::string& node) const {
  std::lock_guard<std::mutex> lock(session_mutex_);
  int n = graph_.find(node);
  if (n < 0) throw std::out_of_range("no node named '" + node + "' in the graph");
  if (session_) return session_->params(n);
  std::vector<ParamState> out;
  const GraphNode& gn = graph_.nodes[n];
  for (const auto& ps : gn.spec.params()) out.push_back({ps, gn.params.raw(ps.name)});
  return out;
}

void Runtime::set_param_listener(ParamListener listener) {
  std::lock_guard<std::mutex> lock(session_mutex_);
  listener_ = listener ? std::make_shared<ParamListener>(std::move(listener)) : nullptr;
}

RunResult Runtime::live_stats() const {
  std::lock_guard<std::mutex> lock(session_mutex_);
  return session_ ? session_->live() : RunResult{};
}

void Runtime::set_output_tap(OutputTap tap) {
  std::lock_guard<std::mutex> lock(session_mutex_);
  tap_ = tap ? std::make_shared<const OutputTap>(std::move(tap)) : nullptr;
}

void Runtime::tap_output(int node, int output, bool on) {
  if (node < 0 || static_cast<size_t>(node) >= tapped_.size() || output < 0 ||
      static_cast<size_t>(output) >= graph_.nodes[node].spec.outputs().size())
    throw std::out_of_range("tap_output: no output " + std::to_string(output) + " on node " +
                            std::to_string(node));
  tapped_[node][output].store(on, std::memory_order_relaxed);
}

static void on_signal(int sig) {
  int expected = 0;
  g_first_signal.compare_exchange_strong(expected, sig);
  // Third signal: the graph does not stop; leave now.
  if (g_signal_count.fetch_add(1) >= 2) _exit(128 + sig);
  if (Runtime* rt = g_signal_runtime.load()) rt->request_stop();
}

void install_signal_handlers(Runtime* rt) {
  g_signal_runtime.store(rt);
  g_signal_count.store(0);
  g_first_signal.store(0);
  struct sigaction sa {};
  sa.sa_handler = rt ? on_signal : SIG_DFL;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace tether

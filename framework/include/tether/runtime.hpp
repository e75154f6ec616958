// Runtime: runs a validated graph with one of the two schedulers.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "tether/graph.hpp"
#include "tether/packet.hpp"

namespace tether {

/// A parameter change scripted for a deterministic run: applied before round `round` (0: before
/// the first), so the same script gives the same output every time.
struct ScriptedParamChange {
  uint64_t round = 0;
  std::string node, param;
  ConfigValue value;
};

struct RunOptions {
  bool deterministic = false;  ///< one thread, lossless, topological order
  double watchdog_s = 5.0;     ///< report a node stuck in process() this long; 0: off
  std::string trace_path;      ///< Chrome trace-event JSON, when set
  size_t trace_limit = 2'000'000;
  int spin_us = 50;  ///< real-time: how long an idle worker spins before sleeping
  /// Real-time: threads of the pool that runs every node without a thread of its own (not a
  /// source, no `thread:` in the graph file, no Spec::own_thread()). 0: one per core; -1: no
  /// pool, a thread for every node.
  int workers = 0;
  std::vector<ScriptedParamChange> param_changes;  ///< deterministic runs only
};

struct NodeStats {
  std::string name;
  uint64_t messages = 0;  ///< process() calls
  double mean_us = 0, p50_us = 0, p99_us = 0, max_us = 0;
  /// Nodes that send nothing (sinks, drivers), real-time runs: end-to-end latency of what they
  /// receive, on the steady clock: from the time the source sent the message it descends from
  /// (Packet::origin_ns) to the start of process(). The packets' stamps play no part, so it
  /// holds in simulated and replayed runs too. `latency_samples` 0: not measured.
  uint64_t latency_samples = 0;
  double latency_p50_us = 0, latency_p99_us = 0, latency_max_us = 0;
  /// What the node counted with Context::count (samples dropped, ...), by name.
  std::map<std::string, uint64_t> counters;
};

struct EdgeStats {
  std::string from, to;  ///< "node.port"
  uint64_t delivered = 0, dropped = 0;
  size_t max_depth = 0;  ///< deepest the queue got (end of run; 0 in Runtime::live_stats)
  size_t depth = 0;      ///< messages queued now (Runtime::live_stats)
};

struct RunResult {
  bool ok = true;
  bool interrupted = false;  ///< stopped by request (SIGINT/SIGTERM)
  int signal = 0;            ///< the signal that asked for the stop (0: a call)
  std::string failed_node;
  std::string error;  ///< "node 'x' failed: what()"
  double wall_s = 0;
  std::vector<NodeStats> nodes;
  std::vector<EdgeStats> edges;

  /// 0 done, 1 failed, 128 + signal when a signal stopped it (SIGINT 130, SIGTERM 143).
  int exit_code() const { return !ok ? 1 : interrupted ? 128 + (signal ? signal : 2) : 0; }
  std::string stats_table() const;
};

/// One parameter of a node as it stands now.
struct ParamState {
  ParamSpec spec;
  ParamValue value;
};

namespace detail {
class RunSession;
}

class Runtime {
 public:
  explicit Runtime(Graph& graph);
  ~Runtime();
  /// Creates a fresh instance of every node, starts them, runs until the sources end, a stop
  /// is requested or a node fails, then stops every node. May be called again: each run
  /// starts from the graph description, as the first did.
  RunResult run(const RunOptions& options);
  /// Asks a running graph to end: sources stop, queued messages drain. Thread and
  /// signal safe (only sets a flag). A second request abandons queued messages.
  void request_stop();
  Graph& graph() { return graph_; }

  /// Changes a dynamic() parameter, from any thread. The value is typed and checked against
  /// the declaration at once; "" when accepted, else the error a graph file would get
  /// ("node 'kf': parameter 'q' ..."), and the old value stays. While a run is going, the node
  /// gets the value between two process() calls (deterministic runs: at the next round);
  /// otherwise the next run starts with it.
  std::string set_param(const std::string& node, const std::string& param,
                        const ConfigValue& value);
  /// Every parameter of `node` with the value it runs with now (pending changes not yet
  /// applied are not shown). Throws std::out_of_range for an unknown node.
  std::vector<ParamState> get_params(const std::string& node) const;
  /// Called (on the node's thread) after a changed value has been applied.
  using ParamListener =
      std::function<void(const std::string& node, const std::string& param, const ParamValue&)>;
  void set_param_listener(ParamListener listener);

  /// Statistics of the run in progress, for tools that watch it (the live view): per node the
  /// process() calls and times so far, per edge deliveries, drops and the depth now; `wall_s`
  /// since the run started. Empty `nodes` when no run is going. Any thread.
  RunResult live_stats() const;

  /// Sees the messages nodes send, for tools beside the graph (the live view): called on the
  /// sending node's thread with each packet of an output switched on by tap_output(), before
  /// it goes downstream. It must return quickly and never block: keep the packet (a pointer
  /// copy) and do the work on a thread of your own. Set it before run().
  using OutputTap = std::function<void(int node, int output, const Packet& packet)>;
  void set_output_tap(OutputTap tap);
  /// Switches the tap on or off for output `output` of node `node` (indices into
  /// graph().nodes and its spec's outputs); any thread, also while a run is going.
  void tap_output(int node, int output, bool on);

 private:
  Graph& graph_;
  std::atomic<int> stop_requests_{0};
  mutable std::mutex session_mutex_;
  detail::RunSession* session_ = nullptr;  ///< the run in progress, under session_mutex_
  std::shared_ptr<ParamListener> listener_;
  std::shared_ptr<const OutputTap> tap_;
  std::vector<std::unique_ptr<std::atomic<bool>[]>> tapped_;  ///< per node, per output
};

/// Installs SIGINT/SIGTERM handlers that call request_stop on `rt` (nullptr to remove).
void install_signal_handlers(Runtime* rt);

}  // namespace tether

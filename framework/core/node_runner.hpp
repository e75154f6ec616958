// NodeRunner: one node during a run: its input queues, the synchronisation of its trigger
// inputs, its outputs, and what it measured. Both schedulers drive runners.
#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "edge_queue.hpp"
#include "histogram.hpp"
#include "notifier.hpp"
#include "tether/graph.hpp"
#include "tether/node.hpp"
#include "tether/runtime.hpp"

namespace tether::detail {

struct TraceEvent {
  int64_t start_ns, dur_ns;
  int thread;
};

/// State every runner of one run shares.
struct RunShared {
  bool deterministic = false;
  bool tracing = false;
  size_t trace_limit = 0;
  int64_t spin_ns = 50'000;
  std::atomic<bool> stopping{false};  ///< sources end; queued messages drain
  std::atomic<bool> abort{false};     ///< everything ends now (failure, second stop request)
  std::atomic<size_t> trace_count{0};
  Notifier stop_wake;                 ///< wakes sources sleeping in sleep_until
  int workers = 0;                    ///< RunOptions::workers
  std::vector<std::string> thread_names;  ///< real-time: per worker index, for traces
  std::mutex wakers_mutex;
  std::vector<Wake*> wakers;  ///< every thread group's notifier and the pool, woken on stop and abort
  std::vector<EdgeQueue*> queues;     ///< woken on abort, so that blocked producers give up

  std::mutex error_mutex;
  std::string error, failed_node;

  void fail(const std::string& node, const std::string& what);
  void wake_all();
};

/// What a run-time parameter change notifies (the runtime's listener).
using ParamApplied = std::function<void(const std::string& node, const std::string& param,
                                        const ParamValue& value)>;

class NodeRunner {
 public:
  /// `gn.node` is the fresh instance of this run, declared into `spec`.
  NodeRunner(GraphNode& node, Spec& spec, RunShared& shared);

  GraphNode& gn;
  RunShared& shared;
  std::vector<EdgeQueue*> inputs;                ///< per input port; null when unconnected
  std::vector<std::vector<EdgeQueue*>> outputs;  ///< per output port
  bool is_source = false;
  std::atomic<bool> done{false};  ///< will never run again; outputs closed
  int thread = 0;     ///< worker index, for traces (a pool node: the worker of its last call)
  /// Pool nodes' pushes never wait: the pool fires a node only when outputs_have_room().
  bool may_block = true;
  bool outputs_have_room() const;
  /// Sorts the connected inputs into trigger and latest() ports; once the queues are connected
  /// and before the threads start (collect() does it when nobody did).
  void init_ports();
  /// From any thread, without locks: false only when try_fire() would find nothing to do (no
  /// message, no complete set, no end of stream). The pool queues a node when this is true.
  bool may_fire() const;

  Spec& spec;      ///< this run's declaration (its bound fields point into gn.node)
  LatencyHistogram durations;  ///< process() times, under stats_mutex
  LatencyHistogram latency;    ///< sinks, real-time: source's send to process(), under stats_mutex
  mutable std::mutex stats_mutex;  ///< Runtime::live_stats reads the histograms during a run
  std::map<std::string, uint64_t> counters;  ///< Context::count, under stats_mutex
  bool measure_latency = false;
  std::vector<TraceEvent> trace;
  std::atomic<int64_t> busy_since{0};  ///< inside process() since (0: not)

  /// Dynamic parameters. queue_change takes a checked value from any thread; apply_pending
  /// writes what is queued (bound fields, then on_change callbacks) on the node's thread.
  void queue_change(const std::string& param, ParamValue value);
  void apply_pending();
  bool has_pending() const { return has_pending_.load(std::memory_order_acquire); }
  std::vector<ParamState> current_params() const;
  ParamApplied on_applied;

  /// Non-sources: runs process() once if the inputs allow it; false when nothing to do.
  bool try_fire();
  /// Sources: one process() call; ends the stream on ctx.finish() or a stop request.
  void fire_source();
  void finish();  ///< marks done and closes every output

  void emit(int output, Packet p);
  /// Runtime::set_output_tap: called for outputs whose flag is on (`tapped[output]`).
  int index = -1;  ///< in graph.nodes
  const Runtime::OutputTap* tap = nullptr;
  const std::atomic<bool>* tapped = nullptr;
  bool stopping() const { return shared.stopping.load(std::memory_order_relaxed); }
  void sleep_until(int64_t steady_ns);

 private:
  enum class Inputs { Ready, Waiting, Ended };
  Inputs collect();
  void run_process();

  Context ctx_;
  mutable std::mutex param_mutex_;
  Params current_;  ///< values the node runs with now, under param_mutex_
  std::vector<std::pair<std::string, ParamValue>> pending_;
  std::atomic<bool> has_pending_{false};
  bool ports_ready_ = false;
  std::vector<int> trigger_ports_, latest_ports_;
  std::vector<Packet> latest_;
  std::vector<Packet> heads_;
  int64_t origin_ns_ = 0;  ///< Packet::origin_ns of this firing's trigger (oldest of a set)
};

}  // namespace tether::detail

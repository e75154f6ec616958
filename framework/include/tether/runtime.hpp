// Runtime: runs a validated graph with one of the two schedulers.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "tether/graph.hpp"

namespace tether {

struct RunOptions {
  bool deterministic = false;  ///< one thread, lossless, topological order
  double watchdog_s = 5.0;     ///< report a node stuck in process() this long; 0: off
  std::string trace_path;      ///< Chrome trace-event JSON, when set
  size_t trace_limit = 2'000'000;
  int spin_us = 50;  ///< real-time: how long an idle worker spins before sleeping
};

struct NodeStats {
  std::string name;
  uint64_t messages = 0;  ///< process() calls
  double mean_us = 0, p50_us = 0, p99_us = 0, max_us = 0;
};

struct EdgeStats {
  std::string from, to;  ///< "node.port"
  uint64_t delivered = 0, dropped = 0;
  size_t max_depth = 0;
};

struct RunResult {
  bool ok = true;
  bool interrupted = false;  ///< stopped by request (SIGINT/SIGTERM)
  std::string failed_node;
  std::string error;  ///< "node 'x' failed: what()"
  double wall_s = 0;
  std::vector<NodeStats> nodes;
  std::vector<EdgeStats> edges;

  int exit_code() const { return !ok ? 1 : interrupted ? 130 : 0; }
  std::string stats_table() const;
};

class Runtime {
 public:
  explicit Runtime(Graph& graph) : graph_(graph) {}
  /// Starts every node, runs until the sources end, a stop is requested or a node fails,
  /// then stops every node.
  RunResult run(const RunOptions& options);
  /// Asks a running graph to end: sources stop, queued messages drain. Thread and
  /// signal safe (only sets a flag). A second request abandons queued messages.
  void request_stop();
  Graph& graph() { return graph_; }

 private:
  Graph& graph_;
  std::atomic<int> stop_requests_{0};
};

/// Installs SIGINT/SIGTERM handlers that call request_stop on `rt` (nullptr to remove).
void install_signal_handlers(Runtime* rt);

}  // namespace tether

// RunSession: one run of a graph: fresh node instances, their queues and runners, start, the
// scheduler, stop and statistics. Runtime::run drives a whole session; tether/testing.hpp
// drives one round at a time and adds its own input feeds and output taps.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "schedulers.hpp"
#include "tether/runtime.hpp"

namespace tether::detail {

class RunSession {
 public:
  RunSession(Graph& graph, const RunOptions& options, std::atomic<int>& stop_requests);
  ~RunSession();

  /// Fresh instances declared and checked against the validated graph, queues and runners.
  /// False (with error()) when a plugin declares itself differently or a scripted change is bad.
  bool prepare();
  /// Harness: a queue feeding an input no edge feeds, and a queue receiving an output's
  /// messages. Only between prepare() and start().
  EdgeQueue* add_feed(int node, int input);
  EdgeQueue* add_tap(int node, int output);
  /// Writes bound fields and starts every node in topological order; false when one failed.
  bool start();
  /// The whole run with the scheduler of the options, under the supervisor.
  void run();
  /// Deterministic: applies the changes due and runs one round; false when nothing ran.
  bool round();
  /// Stops every started node (once).
  void stop();
  RunResult result(double wall_s);
  /// Statistics so far (Runtime::live_stats), from any thread while the run goes.
  RunResult live() const;
  /// Runtime::set_output_tap: every runner calls `tap` for its outputs flagged in `tapped`.
  void set_taps(const Runtime::OutputTap* tap,
                const std::vector<std::unique_ptr<std::atomic<bool>[]>>& tapped);

  /// Checked change from any thread; "" when accepted.
  std::string set_param(int node, const std::string& param, const ConfigValue& value);
  std::vector<ParamState> params(int node) const;
  void set_listener(ParamApplied listener);

  const std::string& error() const { return shared_.error; }
  bool interrupted() const { return interrupted_; }
  RunShared& shared() { return shared_; }
  Graph& graph() { return graph_; }

 private:
  void apply_scripted(uint64_t round);

  Graph& graph_;
  RunOptions options_;
  std::atomic<int>& stop_requests_;
  RunShared shared_;
  Runners runners_;
  std::vector<std::unique_ptr<EdgeQueue>> queues_;  ///< one per graph edge, then feeds and taps
  std::vector<int> started_;
  std::vector<NodeRunner*> sources_, others_;
  uint64_t round_ = 0;
  std::atomic<int64_t> started_ns_{0};
  bool stopped_ = false;
  bool interrupted_ = false;
};

/// "node 'n': parameter 'p' ..." for a value `Runtime::set_param` refuses; "" when acceptable.
std::string check_param_change(const GraphNode& gn, const std::string& param,
                               const ConfigValue& value, ParamValue& out);

}  // namespace tether::detail

// The two ways of driving the runners of one run.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "node_runner.hpp"

namespace tether::detail {

using Runners = std::vector<std::unique_ptr<NodeRunner>>;

/// One round of the deterministic scheduler (one thread, unbounded queues): every source that
/// has not ended fires once (in the graph file's order), then every other node in topological
/// order until it cannot run. False when nothing ran: the graph is done or waits for input.
bool deterministic_round(const std::vector<NodeRunner*>& sources,
                         const std::vector<NodeRunner*>& others, RunShared& shared);

/// Sources, nodes that ask for it (Spec::own_thread()) and nodes that name a `thread:` on threads
/// of their own (one per source or node, one per name); every other node on a pool of
/// `shared.workers` threads (one per core by default; -1: a thread per node instead). Bounded
/// queues with each edge's policy. `graph` gives the pool its priorities (sink_distance).
void run_realtime(Runners& runners, RunShared& shared, const Graph& graph);

/// Per node of `graph`: the edges on the longest path from it down to a node that feeds no
/// other (0 for a sink), delayed edges left out. Every edge's consumer ranks below its
/// producer, so the pool, which fires the lowest rank first, drains a chain from its end.
std::vector<int> sink_distance(const Graph& graph);

/// What the worker pools of this process did (for tests: nodes that are not ready are never
/// looked at; a push wakes one worker).
struct PoolCounters {
  std::atomic<uint64_t> pushes{0};  ///< nodes put on a ready queue
  std::atomic<uint64_t> pops{0};    ///< nodes taken off one by a worker, each fired
  std::atomic<uint64_t> wakes{0};   ///< futex wake-ups of one sleeping worker by a push
  void reset() { pushes = 0, pops = 0, wakes = 0; }
};
PoolCounters& pool_counters();

/// How long an idle pool worker sleeps before it looks at the queue again though nobody woke
/// it (a safety net; 100 ms by default). 0: until woken, so that a test finds a lost wake-up
/// as a run that never ends instead of a run that is 100 ms late.
void set_pool_idle_timeout_ns(int64_t ns);

void write_trace(const std::string& path, const Runners& runners,
                 const std::vector<std::string>& thread_names);

}  // namespace tether::detail

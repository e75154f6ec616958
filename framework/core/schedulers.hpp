// The two ways of driving the runners of one run.
#pragma once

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

/// Sources on threads of their own, other nodes on worker threads (one per node, or shared by
/// nodes that name the same `thread:`), bounded queues with each edge's policy.
void run_realtime(Runners& runners, RunShared& shared);

void write_trace(const std::string& path, const Runners& runners);

}  // namespace tether::detail

// The two ways of driving the runners of one run.
#pragma once

#include <memory>
#include <vector>

#include "node_runner.hpp"

namespace tether::detail {

using Runners = std::vector<std::unique_ptr<NodeRunner>>;

/// One thread, unbounded queues, sources fired in turn, then every node in topological order
/// until nothing can run: identical outputs for identical inputs.
void run_deterministic(Runners& runners, const std::vector<int>& topo_order, RunShared& shared);

/// Sources on threads of their own, other nodes on worker threads (one per node, or shared by
/// nodes that name the same `thread:`), bounded queues with each edge's policy.
void run_realtime(Runners& runners, RunShared& shared);

void write_trace(const std::string& path, const Runners& runners);

}  // namespace tether::detail

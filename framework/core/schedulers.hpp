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

/// Sources, nodes that ask for it (Spec::own_thread()) and nodes that name a `thread:` on threads
/// of their own (one per source or node, one per name); every other node on a pool of
/// `shared.workers` threads (one per core by default; -1: a thread per node instead). Bounded
/// queues with each edge's policy.
void run_realtime(Runners& runners, RunShared& shared);

void write_trace(const std::string& path, const Runners& runners,
                 const std::vector<std::string>& thread_names);

}  // namespace tether::detail

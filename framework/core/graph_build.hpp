// build_graph with the options only the runtime's own tools use.
#pragma once

#include "tether/graph.hpp"

namespace tether::detail {
/// `allow_unconnected`: required inputs may be left without an edge (the test harness feeds them).
std::unique_ptr<Graph> build_graph(const GraphDesc& desc, const PluginRegistry& registry,
                                   Diagnostics& diags, bool allow_unconnected);
/// Machines (graph_machines.cpp): every node placed, cross-machine edges carried by DDS.
void check_machines(const GraphDesc& desc, Graph& g, Diagnostics& diags);
}

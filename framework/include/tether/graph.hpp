// Graphs: the description read from YAML (or built in code) and the validated, resolved graph.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "tether/config_value.hpp"
#include "tether/diagnostics.hpp"
#include "tether/node.hpp"
#include "tether/registry.hpp"

namespace tether {

/// What a full queue does with the next message.
enum class QueuePolicy {
  Block,       ///< the producer waits (lossless)
  DropOldest,  ///< the oldest queued message is dropped (bounded FIFO)
  KeepLatest,  ///< the queue holds only the newest message (depth is 1)
};
const char* to_string(QueuePolicy p);

struct NodeDesc {
  std::string name;
  std::string plugin;
  std::map<std::string, ConfigValue> params;  ///< as written; typed during validation
  std::map<std::string, Location> param_locations;
  std::string thread;  ///< real-time scheduler: nodes naming one thread share it
  Location where;
};

struct EdgeDesc {
  std::string from_node, from_port, to_node, to_port;
  QueuePolicy policy = QueuePolicy::Block;
  size_t depth = 8;
  bool delayed = false;  ///< feedback edge: allowed to close a cycle
  Location where;
};

/// A graph as written: nodes and edges, not yet checked against the plugins.
struct GraphDesc {
  std::vector<NodeDesc> nodes;
  std::vector<EdgeDesc> edges;
  std::string file;  ///< top-level file, for messages

  /// Builder helpers for graphs made in code (tests, benchmarks).
  NodeDesc& add_node(const std::string& name, const std::string& plugin);
  EdgeDesc& add_edge(const std::string& from, const std::string& to);  // "node.port"
};

/// Reads a graph file with its includes. Problems go to `diags`; the result holds what could
/// be read.
GraphDesc load_graph_file(const std::string& path, Diagnostics& diags);
GraphDesc load_graph_string(const std::string& yaml, const std::string& name, Diagnostics& diags);

/// Applies a `node.param=value` override (value parsed as YAML).
void apply_override(GraphDesc& g, const std::string& assignment, Diagnostics& diags);

/// A node of a validated graph. Each run creates a fresh instance with `create` (a node lives
/// for one run); `node` is the instance of the latest run (before any run: the one that was
/// declared during validation, which never runs).
struct GraphNode {
  NodeDesc desc;
  std::function<std::unique_ptr<Node>()> create;
  std::unique_ptr<Node> node;
  Spec spec;
  Params params;  ///< checked values the next run starts with
  std::vector<std::string> output_types;  ///< resolved (Any outputs take their input's type)
  std::vector<std::string> input_types;   ///< type arriving on each input ("" unconnected)
};

struct GraphEdge {
  EdgeDesc desc;
  int from = -1, from_port = -1, to = -1, to_port = -1;
  std::string type;
};

/// A graph whose plugins exist, whose ports and types match and whose parameters are valid.
class Graph {
 public:
  std::vector<GraphNode> nodes;
  std::vector<GraphEdge> edges;
  std::vector<int> topo_order;  ///< every node once, upstream first (delayed edges ignored)

  int find(const std::string& name) const;  ///< index of node `name`, -1 when none
  Node* node(const std::string& name) const;
  std::string to_dot() const;

 private:
  mutable std::unordered_map<std::string, int> index_;
  mutable size_t indexed_ = 0;
};

/// What `tether check` does: reads the file, applies the `node.param=value` overrides and
/// builds the graph. Returns null when anything is wrong; `diags` holds every problem.
std::unique_ptr<Graph> load_graph(const std::string& path, const std::vector<std::string>& overrides,
                                  const PluginRegistry& registry, Diagnostics& diags);

/// Checks a description against the registry and builds it. Every problem is reported at once;
/// returns null when there was any.
std::unique_ptr<Graph> build_graph(const GraphDesc& desc, const PluginRegistry& registry,
                                   Diagnostics& diags);

}  // namespace tether

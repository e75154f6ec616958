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
  /// The machine it runs on when the graph is split across machines (`machine: robot`, or the
  /// file's `default_machine`); "" when the graph names no machines.
  std::string machine;
  Location machine_where;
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
  /// `name:` of the top-level file, else its file name without extension: the <graph> of the
  /// DDS topics of cross-machine edges (rt/tether/<graph>/<node>/<port>).
  std::string name;
  Location name_where;
  /// Machines listed under `machines:` (optional); nodes may then name only these.
  std::vector<std::pair<std::string, Location>> machines;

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

  std::string name;  ///< GraphDesc::name
  /// The machines the nodes run on, in order of first mention (empty: one machine, unnamed).
  std::vector<std::string> machines;
  /// `machine` when this is one machine's part of a graph split across machines (--machine).
  std::string machine;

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

/// One output port read on other machines than its node's: a DDS topic, written by a
/// ros2_publisher on the node's machine and read by a ros2_subscriber on each reading machine.
struct MachineLink {
  int node = -1, port = -1;  ///< the sending node and output (indices into Graph::nodes)
  std::string from_machine;
  std::vector<std::string> to_machines;
  std::vector<int> edges;      ///< indices into Graph::edges: the edges that cross
  std::string topic;           ///< ROS name: /tether/<graph>/<node>/<port> (DDS: rt/...)
  std::string tether_type;     ///< what the edge carries
  std::string ros_type;        ///< its ROS 2 form on the wire ("" when it has none)
  std::string qos;             ///< "reliable" or "best_effort" (ros2_publisher/_subscriber)
  size_t depth = 1;            ///< keep-last depth
  QueuePolicy policy = QueuePolicy::Block;  ///< of the local edge into the publisher
};

/// The links of a graph whose nodes name machines (none when they don't). Edge types must be
/// resolved (a built graph). A link whose type has no ROS 2 form keeps ros_type "".
std::vector<MachineLink> machine_links(const Graph& g);

/// The part of a built whole graph that runs on `machine`: its nodes, their edges among them,
/// and for each cross-machine edge a ros2_publisher (sending side) or ros2_subscriber
/// (receiving side) node in its place. Problems (an unknown machine, the ros2 plugins not
/// loaded) go to `diags`; null then.
std::unique_ptr<Graph> build_machine_graph(const GraphDesc& desc, const Graph& whole,
                                           const std::string& machine,
                                           const PluginRegistry& registry, Diagnostics& diags);

/// load_graph, then the part of `machine` (empty: the whole graph, in one process).
std::unique_ptr<Graph> load_graph_for_machine(const std::string& path,
                                              const std::vector<std::string>& overrides,
                                              const std::string& machine,
                                              const PluginRegistry& registry, Diagnostics& diags);

/// Checks a description against the registry and builds it. Every problem is reported at once;
/// returns null when there was any.
std::unique_ptr<Graph> build_graph(const GraphDesc& desc, const PluginRegistry& registry,
                                   Diagnostics& diags);

}  // namespace tether

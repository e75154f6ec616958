// Graphs split across machines: which edges cross, what each becomes on the wire (a DDS topic
// per output port, its ROS 2 type and QoS), and the part of the graph one machine runs, with
// ros2_publisher / ros2_subscriber nodes standing in for the other machines' ends.
#include <algorithm>
#include <map>
#include <set>

#include "graph_build.hpp"
#include "tether/graph.hpp"
#include "tether/message_registry.hpp"

namespace tether {

namespace {

/// How long a machine's publishers wait at start for the other machines' subscribers.
constexpr double kWaitForReaders = 60.0;

/// A ROS form whose root message starts with a std_msgs/Header carries the capture stamp.
bool has_header(const std::string& definition) {
  const std::string root = definition.substr(0, definition.find("\n====="));
  size_t at = 0;
  while (at < root.size()) {
    size_t end = root.find('\n', at);
    std::string line = root.substr(at, end == std::string::npos ? std::string::npos : end - at);
    at = end == std::string::npos ? root.size() : end + 1;
    auto b = line.find_first_not_of(" \t");
    if (b == std::string::npos || line[b] == '#') continue;
    line = line.substr(b);
    return line.rfind("std_msgs/Header ", 0) == 0 || line.rfind("Header ", 0) == 0 ||
           line.rfind("std_msgs/msg/Header ", 0) == 0;
  }
  return false;
}

/// The ROS form a cross-machine edge of this type goes as: one that both encodes and decodes
/// (the other end turns it back into the same tether type), with a header where one has it
/// (TwistStamped before Twist), so the stamp crosses too.
const Ros2Codec* link_form(const MessageType& t) {
  const Ros2Codec* best = nullptr;
  for (const auto& c : t.ros2) {
    if (!c.encode || !c.decode) continue;
    if (!best || (has_header(c.definition) && !has_header(best->definition))) best = &c;
  }
  return best;
}

std::string where_str(const Location& l) {
  return l.file + ":" + std::to_string(l.line) + ":" + std::to_string(l.column);
}

/// "" when `s` can be a token of a ROS topic name, else what is wrong with it (ROS 2 names
/// hold letters, digits and '_', start with a letter or '_', and have no "__").
std::string ros_token_problem(const std::string& s) {
  if (s.empty()) return "is empty";
  if (std::isdigit(static_cast<unsigned char>(s[0]))) return "starts with a digit";
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
      return std::string("has '") + c + "' (a ROS name holds only letters, digits and '_')";
  if (s.find("__") != std::string::npos) return "has '__', which ROS 2 names may not contain";
  return "";
}

}  // namespace

std::vector<MachineLink> machine_links(const Graph& g) {
  std::vector<MachineLink> links;
  if (g.machines.empty()) return links;
  std::map<std::pair<int, int>, size_t> by_port;
  for (size_t i = 0; i < g.edges.size(); ++i) {
    const GraphEdge& e = g.edges[i];
    const std::string& from_m = g.nodes[e.from].desc.machine;
    const std::string& to_m = g.nodes[e.to].desc.machine;
    if (from_m == to_m) continue;
    auto [it, fresh] = by_port.emplace(std::make_pair(e.from, e.from_port), links.size());
    if (fresh) {
      MachineLink l;
      l.node = e.from;
      l.port = e.from_port;
      l.from_machine = from_m;
      const GraphNode& n = g.nodes[e.from];
      l.topic = "/tether/" + g.name + "/" + n.desc.name + "/" +
                n.spec.outputs()[e.from_port].name;
      l.tether_type = n.output_types[e.from_port];
      if (const MessageType* t = MessageRegistry::global().find(l.tether_type))
        if (const Ros2Codec* c = link_form(*t)) l.ros_type = c->ros_type;
      l.qos = "best_effort";
      l.policy = QueuePolicy::KeepLatest;
      l.depth = 1;
      links.push_back(l);
    }
    MachineLink& l = links[it->second];
    l.edges.push_back(static_cast<int>(i));
    if (std::find(l.to_machines.begin(), l.to_machines.end(), to_m) == l.to_machines.end())
      l.to_machines.push_back(to_m);
    // The strictest of the edges decides: block -> reliable keep-all holding at most depth
    // (nothing dropped on the way; a slow reader makes the writer wait),
    // drop-oldest -> reliable keep-last N (a late reader loses the oldest, as the queue
    // would), keep-latest -> best effort keep-last 1 (only the newest matters).
    if (e.desc.policy == QueuePolicy::Block) l.policy = QueuePolicy::Block;
    else if (e.desc.policy == QueuePolicy::DropOldest && l.policy == QueuePolicy::KeepLatest)
      l.policy = QueuePolicy::DropOldest;
    if (e.desc.policy != QueuePolicy::KeepLatest) {
      l.qos = "reliable";
      l.depth = std::max(l.depth, e.desc.depth);
    }
  }
  return links;
}

namespace detail {

/// The machine checks of a built whole graph: every node on a machine, the machines known,
/// and every cross-machine edge one that DDS can carry.
void check_machines(const GraphDesc& desc, Graph& g, Diagnostics& diags) {
  const size_t errors_before = diags.items().size();
  g.name = desc.name;
  for (const auto& [m, where] : desc.machines) g.machines.push_back(m);
  const GraphNode* placed = nullptr;
  for (const auto& n : g.nodes)
    if (!n.desc.machine.empty()) {
      if (!placed) placed = &n;
      if (std::find(g.machines.begin(), g.machines.end(), n.desc.machine) != g.machines.end())
        continue;
      if (!desc.machines.empty()) {
        std::vector<std::string> known;
        for (const auto& [m, where] : desc.machines) known.push_back(m);
        diags.error(n.desc.machine_where,
                    "node '" + n.desc.name + "': unknown machine '" + n.desc.machine + "'" +
                        did_you_mean(n.desc.machine, known) + " (the graph's machines, at " +
                        where_str(desc.machines.front().second) + ": " + [&] {
                          std::string s;
                          for (const auto& m : known) s += (s.empty() ? "" : ", ") + m;
                          return s;
                        }() + "); add it there or name one of them");
        continue;
      }
      g.machines.push_back(n.desc.machine);
    }
  if (g.machines.empty()) return;
  if (!placed) {
    diags.error(desc.machines.front().second,
                "the graph lists machines but no node runs on one; add machine: NAME to the "
                "nodes or default_machine: NAME to the file");
    return;
  }
  for (const auto& n : g.nodes)
    if (n.desc.machine.empty())
      diags.error(n.desc.where, "node '" + n.desc.name + "' has no machine, but the graph is " +
                                    "split across machines (node '" + placed->desc.name +
                                    "' runs on '" + placed->desc.machine + "' at " +
                                    where_str(placed->desc.machine_where) +
                                    "); add machine: NAME to it, or default_machine: NAME to " +
                                    "its file for the nodes without one");
  if (diags.items().size() != errors_before) return;
  for (const MachineLink& l : machine_links(g)) {
    const GraphNode& a = g.nodes[l.node];
    const std::string& port = a.spec.outputs()[l.port].name;
    for (int ei : l.edges) {
      const GraphEdge& e = g.edges[ei];
      const GraphNode& b = g.nodes[e.to];
      const std::string label = "edge '" + e.desc.from_node + "." + e.desc.from_port + " -> " +
                                e.desc.to_node + "." + e.desc.to_port + "' crosses machines " +
                                "(node '" + a.desc.name + "' on '" + a.desc.machine +
                                "', node '" + b.desc.name + "' on '" + b.desc.machine + "')";
      // The topic is /tether/<graph>/<node>/<port>: each piece must be a ROS name token.
      std::string bad;
      for (const auto& [what, token] :
           {std::make_pair(std::string("graph name '") + g.name + "'", g.name),
            std::make_pair("node name '" + a.desc.name + "'", a.desc.name),
            std::make_pair("port name '" + port + "' (of node '" + a.desc.name + "')", port)}) {
        const std::string why = ros_token_problem(token);
        if (!why.empty() && bad.empty()) bad = "its " + what + " " + why;
      }
      if (!bad.empty()) {
        diags.error(e.desc.where, label + ", so it goes over DDS as topic " + l.topic +
                                      ", but " + bad + "; rename it (graph: the file's " +
                                      "name: key)");
      } else if (l.tether_type == "*" || l.tether_type.empty()) {
        diags.error(e.desc.where, label + ", but what it carries is not known before the run " +
                                      "(an output of type *); put a node of a concrete output " +
                                      "type before it or keep both nodes on one machine");
      } else if (l.ros_type.empty()) {
        diags.error(e.desc.where,
                    label + ", but its type " + l.tether_type + " has no ROS 2 form to go " +
                        "over DDS as (docs/ros2.md lists the mapped types); put both nodes " +
                        "on one machine, or register a ROS 2 form of " + l.tether_type +
                        " (MessageRegistry::add_ros2)");
      }
    }
  }
}

}  // namespace detail

std::unique_ptr<Graph> build_machine_graph(const GraphDesc& desc, const Graph& whole,
                                           const std::string& machine,
                                           const PluginRegistry& registry, Diagnostics& diags) {
  const Location graph_at = desc.machines.empty() ? Location{desc.file, 1, 1}
                                                  : desc.machines.front().second;
  if (whole.machines.empty()) {
    diags.error({desc.file, 1, 1},
                "--machine " + machine + ": the graph names no machines, so it all runs in " +
                    "one process; run it without --machine, or give its nodes machine: NAME");
    return nullptr;
  }
  if (std::find(whole.machines.begin(), whole.machines.end(), machine) == whole.machines.end()) {
    std::string known;
    for (const auto& m : whole.machines) known += (known.empty() ? "" : ", ") + m;
    diags.error(graph_at, "--machine " + machine + ": no node of the graph runs on '" + machine +
                              "'" + did_you_mean(machine, whole.machines) +
                              " (its machines: " + known + ")");
    return nullptr;
  }
  const auto links = machine_links(whole);
  for (const char* plugin : {"ros2_publisher", "ros2_subscriber"})
    if (!links.empty() && !registry.find(plugin)) {
      diags.error(graph_at, std::string("the graph's cross-machine edges go over DDS through ") +
                                "the " + plugin + " node, which is not loaded (tether built " +
                                "without Cyclone DDS? `tether plugins` lists what is)");
      return nullptr;
    }

  GraphDesc part;
  part.file = desc.file;
  part.name = desc.name;
  part.name_where = desc.name_where;
  part.machines = desc.machines;
  std::set<std::string> names;
  for (const auto& n : desc.nodes) names.insert(n.name);
  auto fresh_name = [&](std::string base) {
    std::string name = base;
    for (int i = 2; names.count(name); ++i) name = base + "_" + std::to_string(i);
    names.insert(name);
    return name;
  };
  auto bridge = [&](const MachineLink& l, const char* plugin, const std::string& name) {
    NodeDesc n;
    n.name = name;
    n.plugin = plugin;
    n.machine = machine;
    n.where = whole.edges[l.edges.front()].desc.where;
    n.machine_where = n.where;
    n.params["topic"] = ConfigValue(l.topic);
    n.params["type"] = ConfigValue(l.ros_type);
    n.params["qos"] = ConfigValue(l.qos);
    n.params["depth"] = ConfigValue(std::to_string(l.depth));
    // block: reliable KEEP_ALL holding at most `depth`, so a slow reader makes the
    // publisher's write wait (keep-last would overwrite what is not read yet).
    if (l.policy == QueuePolicy::Block) n.params["history"] = ConfigValue(std::string("keep_all"));
    // Each machine's process is a ROS node of its own in `ros2 node list`.
    n.params["ros_node"] = ConfigValue("tether_" + whole.name + "_" + machine);
    for (const auto& [k, v] : n.params) n.param_locations[k] = n.where;
    return n;
  };
  // Subscribers first: they are sources and start first, so each process has its readers
  // before any of its writers waits for the other side's (no two processes wait on each other).
  for (const MachineLink& l : links) {
    if (std::find(l.to_machines.begin(), l.to_machines.end(), machine) == l.to_machines.end())
      continue;
    const GraphNode& a = whole.nodes[l.node];
    const std::string rx = fresh_name("rx_" + a.desc.name + "_" + a.spec.outputs()[l.port].name);
    NodeDesc n = bridge(l, "ros2_subscriber", rx);
    n.params["as"] = ConfigValue(l.tether_type);
    // The receiving side ends when the sending process's writer goes away.
    n.params["end_with_publisher"] = ConfigValue(true);
    for (const char* k : {"as", "end_with_publisher"}) n.param_locations[k] = n.where;
    part.nodes.push_back(std::move(n));
    for (int ei : l.edges) {
      const GraphEdge& e = whole.edges[ei];
      if (whole.nodes[e.to].desc.machine != machine) continue;
      EdgeDesc ed = e.desc;
      ed.from_node = rx;
      ed.from_port = "out";
      part.edges.push_back(ed);
    }
  }
  for (const auto& n : desc.nodes)
    if (n.machine == machine) part.nodes.push_back(n);
  for (const auto& e : whole.edges)
    if (whole.nodes[e.from].desc.machine == machine && whole.nodes[e.to].desc.machine == machine)
      part.edges.push_back(e.desc);
  for (const MachineLink& l : links) {
    if (l.from_machine != machine) continue;
    const GraphNode& a = whole.nodes[l.node];
    const std::string& port = a.spec.outputs()[l.port].name;
    const std::string tx = fresh_name("tx_" + a.desc.name + "_" + port);
    NodeDesc n = bridge(l, "ros2_publisher", tx);
    // The sources start once the other side reads: its first frame is not lost to discovery.
    n.params["wait_for_subscriber"] = ConfigValue(kWaitForReaders);
    n.param_locations["wait_for_subscriber"] = n.where;
    part.nodes.push_back(std::move(n));
    EdgeDesc ed;
    ed.from_node = a.desc.name;
    ed.from_port = port;
    ed.to_node = tx;
    ed.to_port = "in";
    ed.policy = l.policy;
    ed.depth = l.depth;
    ed.where = whole.edges[l.edges.front()].desc.where;
    part.edges.push_back(ed);
  }
  auto g = detail::build_graph(part, registry, diags, false);
  if (!g) return nullptr;
  g->name = whole.name;
  g->machines = whole.machines;
  g->machine = machine;
  return g;
}

std::unique_ptr<Graph> load_graph_for_machine(const std::string& path,
                                              const std::vector<std::string>& overrides,
                                              const std::string& machine,
                                              const PluginRegistry& registry, Diagnostics& diags) {
  GraphDesc desc = load_graph_file(path, diags);
  for (const auto& s : overrides) apply_override(desc, s, diags);
  if (!diags.ok() && desc.nodes.empty()) return nullptr;
  auto whole = build_graph(desc, registry, diags);
  if (!whole || !diags.ok()) return nullptr;
  if (machine.empty()) return whole;
  auto part = build_machine_graph(desc, *whole, machine, registry, diags);
  return diags.ok() ? std::move(part) : nullptr;
}

}  // namespace tether

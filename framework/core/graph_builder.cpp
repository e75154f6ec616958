// Validation: turns a GraphDesc into a Graph, reporting every problem at once.
#include <algorithm>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <unordered_set>

#include "graph_build.hpp"
#include "tether/graph.hpp"

namespace tether {

int Graph::find(const std::string& name) const {
  if (indexed_ > nodes.size()) {  // nodes were removed: index them again
    index_.clear();
    indexed_ = 0;
  }
  for (; indexed_ < nodes.size(); ++indexed_)  // nodes are appended: index the new ones
    index_.emplace(nodes[indexed_].desc.name, static_cast<int>(indexed_));
  auto it = index_.find(name);
  return it == index_.end() ? -1 : it->second;
}

Node* Graph::node(const std::string& name) const {
  int i = find(name);
  return i < 0 ? nullptr : nodes[i].node.get();
}

namespace {

std::string where_str(const Location& l) {
  return l.file + ":" + std::to_string(l.line) + ":" + std::to_string(l.column);
}

std::string ports_list(const std::deque<PortSpec>& ports) {
  std::string s;
  for (const auto& p : ports) s += (s.empty() ? "" : ", ") + p.name + " (" + p.type + ")";
  return s.empty() ? "none" : s;
}

std::vector<std::string> port_names(const std::deque<PortSpec>& ports) {
  std::vector<std::string> out;
  for (const auto& p : ports) out.push_back(p.name);
  return out;
}

}  // namespace

namespace detail {

std::unique_ptr<Graph> build_graph(const GraphDesc& desc, const PluginRegistry& registry,
                                   Diagnostics& diags, bool allow_unconnected) {
  auto g = std::make_unique<Graph>();
  size_t errors_before = diags.items().size();
  std::vector<int> desc_to_node(desc.nodes.size(), -1);

  // Nodes: plugin, declaration, parameters.
  for (size_t di = 0; di < desc.nodes.size(); ++di) {
    const NodeDesc& nd = desc.nodes[di];
    if (g->find(nd.name) >= 0) {
      diags.error(nd.where, "node '" + nd.name + "' is defined twice");
      continue;
    }
    if (!registry.find(nd.plugin)) {
      diags.error(nd.where, "node '" + nd.name + "': unknown plugin '" + nd.plugin + "'" +
                                did_you_mean(nd.plugin, registry.names()) +
                                " (`tether plugins` lists the loaded plugins; set "
                                "TETHER_PLUGIN_PATH to add a folder)");
      continue;
    }
    GraphNode gn;
    gn.desc = nd;
    const PluginInfo* info = registry.find(nd.plugin);
    auto create = info->create;
    gn.create = [create] { return std::unique_ptr<Node>(static_cast<Node*>(create())); };
    gn.spec = Spec(&gn.desc.params);
    try {
      gn.node = gn.create();
      gn.node->declare(gn.spec);
      gn.spec.clear_config();  // the configuration moves with gn below
    } catch (const std::exception& e) {
      diags.error(nd.where, "node '" + nd.name + "': plugin '" + nd.plugin +
                                "' failed to declare itself: " + e.what());
      continue;
    }
    for (const auto& ps : gn.spec.params()) gn.params.set(ps.name, ps.default_value);
    std::vector<std::string> declared;
    for (const auto& ps : gn.spec.params()) declared.push_back(ps.name);
    for (const auto& [pname, value] : nd.params) {
      Location loc = nd.param_locations.count(pname) ? nd.param_locations.at(pname) : nd.where;
      const ParamSpec* ps = gn.spec.find_param(pname);
      if (!ps) {
        diags.error(loc, "node '" + nd.name + "' (plugin '" + nd.plugin +
                             "'): unknown parameter '" + pname + "'" +
                             did_you_mean(pname, declared) + " (`tether inspect " + nd.plugin +
                             "` lists its parameters)");
        continue;
      }
      ParamValue v;
      std::string err = ps->parse(value, v);
      if (!err.empty()) {
        diags.error(loc, "node '" + nd.name + "': parameter '" + pname + "' " + err);
        continue;
      }
      gn.params.set(pname, v);
    }
    for (const auto& ps : gn.spec.params()) {
      if (ps.required && !nd.params.count(ps.name))
        diags.error(nd.where, "node '" + nd.name + "': parameter '" + ps.name +
                                  "' is required (" + ps.doc + "); add it under params");
    }
    gn.input_types.assign(gn.spec.inputs().size(), "");
    gn.output_types.clear();
    for (const auto& o : gn.spec.outputs()) gn.output_types.push_back(o.type);
    desc_to_node[di] = static_cast<int>(g->nodes.size());
    g->nodes.push_back(std::move(gn));
  }

  // Edges: endpoints and ports.
  std::vector<int> input_edge_count;
  std::map<std::pair<int, int>, const EdgeDesc*> input_taken;
  std::vector<std::string> node_names;
  std::unordered_set<std::string> known_names;
  for (const auto& n : desc.nodes) {
    node_names.push_back(n.name);
    known_names.insert(n.name);
  }
  // Inputs that some edge names, even one that failed: not also reported as unconnected.
  std::set<std::pair<std::string, std::string>> named_inputs;
  for (const auto& ed : desc.edges) named_inputs.insert({ed.to_node, ed.to_port});
  for (const auto& ed : desc.edges) {
    std::string label = "edge '" + ed.from_node + "." + ed.from_port + " -> " + ed.to_node + "." +
                        ed.to_port + "'";
    int from = g->find(ed.from_node), to = g->find(ed.to_node);
    bool known_from = known_names.count(ed.from_node) != 0;
    bool known_to = known_names.count(ed.to_node) != 0;
    if (!known_from)
      diags.error(ed.where, label + ": no node named '" + ed.from_node + "'" +
                                did_you_mean(ed.from_node, node_names));
    if (!known_to)
      diags.error(ed.where, label + ": no node named '" + ed.to_node + "'" +
                                did_you_mean(ed.to_node, node_names));
    if (from < 0 || to < 0) continue;  // unknown plugin already reported
    const GraphNode& a = g->nodes[from];
    const GraphNode& b = g->nodes[to];
    int fp = a.spec.find_output(ed.from_port);
    int tp = b.spec.find_input(ed.to_port);
    if (fp < 0) {
      std::string hint = a.spec.find_input(ed.from_port) >= 0
                             ? "; '" + ed.from_port + "' is an input: edges go from outputs to inputs"
                             : did_you_mean(ed.from_port, port_names(a.spec.outputs()));
      diags.error(ed.where, label + ": node '" + a.desc.name + "' (plugin '" + a.desc.plugin +
                                "') has no output '" + ed.from_port + "'" + hint +
                                "; outputs: " + ports_list(a.spec.outputs()));
    }
    if (tp < 0) {
      std::string hint = b.spec.find_output(ed.to_port) >= 0
                             ? "; '" + ed.to_port + "' is an output: edges go from outputs to inputs"
                             : did_you_mean(ed.to_port, port_names(b.spec.inputs()));
      diags.error(ed.where, label + ": node '" + b.desc.name + "' (plugin '" + b.desc.plugin +
                                "') has no input '" + ed.to_port + "'" + hint +
                                "; inputs: " + ports_list(b.spec.inputs()));
    }
    if (fp < 0 || tp < 0) continue;
    auto key = std::make_pair(to, tp);
    if (input_taken.count(key)) {
      diags.error(ed.where, label + ": input '" + ed.to_node + "." + ed.to_port +
                                "' is already fed by the edge at " +
                                where_str(input_taken[key]->where) +
                                "; an input takes one edge (merge streams with a node)");
      continue;
    }
    input_taken[key] = &ed;
    if (ed.delayed && b.spec.inputs()[tp].mode != InputMode::Latest) {
      diags.error(ed.where, label + " is delayed, but input '" + ed.to_port + "' of plugin '" +
                                b.desc.plugin + "' triggers processing; a feedback edge must end "
                                "on an input declared latest() (a value read when the node runs)");
    }
    GraphEdge ge;
    ge.desc = ed;
    ge.from = from;
    ge.from_port = fp;
    ge.to = to;
    ge.to_port = tp;
    g->edges.push_back(ge);
  }

  // Required inputs, and nodes that could never run.
  for (size_t n = 0; n < g->nodes.size(); ++n) {
    const auto& gn = g->nodes[n];
    for (size_t p = 0; p < gn.spec.inputs().size(); ++p) {
      const auto& port = gn.spec.inputs()[p];
      bool connected = input_taken.count({static_cast<int>(n), static_cast<int>(p)}) != 0 ||
                       named_inputs.count({gn.desc.name, port.name}) != 0;
      if (port.required && !connected && !allow_unconnected)
        diags.error(gn.desc.where, "node '" + gn.desc.name + "': required input '" + port.name +
                                       "' (" + port.type + ") is not connected; add an edge " +
                                       "'SOMENODE.OUTPUT -> " + gn.desc.name + "." + port.name + "'");
    }
    // A node with only latest() inputs is a source (node_runner.cpp): it runs on its own.
  }

  // Cycles: Kahn's algorithm over the non-delayed edges.
  size_t N = g->nodes.size();
  std::vector<std::vector<int>> succ(N);
  std::vector<int> indegree(N, 0);
  for (const auto& e : g->edges) {
    if (e.desc.delayed) continue;
    succ[e.from].push_back(e.to);
    indegree[e.to]++;
  }
  std::vector<int> ready;
  for (size_t i = 0; i < N; ++i)
    if (indegree[i] == 0) ready.push_back(static_cast<int>(i));
  for (size_t k = 0; k < ready.size(); ++k) {
    for (int s : succ[ready[k]])
      if (--indegree[s] == 0) ready.push_back(s);
  }
  g->topo_order = ready;
  if (ready.size() < N) {
    // Report one cycle path through the nodes left over.
    std::vector<int> color(N, 0), stack;
    std::vector<int> cycle;
    std::function<bool(int)> dfs = [&](int u) {
      color[u] = 1;
      stack.push_back(u);
      for (int v : succ[u]) {
        if (indegree[v] == 0 && color[v] == 0) continue;
        if (color[v] == 1) {
          auto it = std::find(stack.begin(), stack.end(), v);
          cycle.assign(it, stack.end());
          cycle.push_back(v);
          return true;
        }
        if (color[v] == 0 && dfs(v)) return true;
      }
      stack.pop_back();
      color[u] = 2;
      return false;
    };
    for (size_t i = 0; i < N && cycle.empty(); ++i)
      if (indegree[i] > 0 && color[i] == 0) dfs(static_cast<int>(i));
    std::string path;
    for (int c : cycle) path += (path.empty() ? "" : " -> ") + g->nodes[c].desc.name;
    const GraphEdge* first = nullptr;
    for (const auto& e : g->edges)
      if (!e.desc.delayed && cycle.size() > 1 && e.from == cycle[0] && e.to == cycle[1]) first = &e;
    diags.error(first ? first->desc.where : g->nodes[cycle.empty() ? 0 : cycle[0]].desc.where,
                "cycle " + path + " is not declared; if it is feedback, mark one of its edges " +
                    "'delayed: true' (it must end on a latest() input)");
  }

  // Types, in topological order so that forwarding outputs know what they carry.
  if (ready.size() == N) {
    std::vector<std::vector<const GraphEdge*>> into(N);
    for (const auto& e : g->edges) into[e.to].push_back(&e);
    auto resolve_outputs = [&](GraphNode& gn) {
      for (size_t o = 0; o < gn.spec.outputs().size(); ++o) {
        int same = gn.spec.outputs()[o].same_as;
        if (same >= 0 && !gn.input_types[same].empty()) gn.output_types[o] = gn.input_types[same];
      }
    };
    for (int n : g->topo_order) {
      GraphNode& gn = g->nodes[n];
      for (const GraphEdge* e : into[n])
        if (!e->desc.delayed) gn.input_types[e->to_port] = g->nodes[e->from].output_types[e->from_port];
      resolve_outputs(gn);
    }
    for (int n : g->topo_order) {  // delayed edges: their sources are resolved by now
      GraphNode& gn = g->nodes[n];
      for (const GraphEdge* e : into[n])
        if (e->desc.delayed) gn.input_types[e->to_port] = g->nodes[e->from].output_types[e->from_port];
    }
    for (auto& e : g->edges) {
      const GraphNode& a = g->nodes[e.from];
      const GraphNode& b = g->nodes[e.to];
      e.type = a.output_types[e.from_port];
      const std::string& want = b.spec.inputs()[e.to_port].type;
      if (want == "*" || e.type == "*" || want == e.type) continue;
      diags.error(e.desc.where,
                  "edge '" + e.desc.from_node + "." + e.desc.from_port + " -> " + e.desc.to_node +
                      "." + e.desc.to_port + "': input '" + e.desc.to_port + "' of node '" +
                      b.desc.name + "' (plugin '" + b.desc.plugin + "') expects " + want +
                      ", got " + e.type + " from output '" + e.desc.from_port + "' of node '" +
                      a.desc.name + "' (plugin '" + a.desc.plugin + "'); connect an output of " +
                      "type " + want + " or put a converting node between them");
    }
    for (const auto& gn : g->nodes) {
      const auto& check = gn.spec.input_types_check();
      if (!check) continue;
      std::string err;
      try {
        err = check(gn.input_types);
      } catch (const std::exception& e) {
        err = e.what();
      }
      if (!err.empty()) diags.error(gn.desc.where, "node '" + gn.desc.name + "': " + err);
    }
  }

  if (diags.items().size() == errors_before) check_machines(desc, *g, diags);

  if (diags.items().size() != errors_before) return nullptr;
  return g;
}

}  // namespace detail

std::unique_ptr<Graph> build_graph(const GraphDesc& desc, const PluginRegistry& registry,
                                   Diagnostics& diags) {
  return detail::build_graph(desc, registry, diags, false);
}

std::unique_ptr<Graph> load_graph(const std::string& path, const std::vector<std::string>& overrides,
                                  const PluginRegistry& registry, Diagnostics& diags) {
  GraphDesc desc = load_graph_file(path, diags);
  for (const auto& s : overrides) apply_override(desc, s, diags);
  // A file that could not be read at all has nothing more to check.
  if (!diags.ok() && desc.nodes.empty()) return nullptr;
  auto g = build_graph(desc, registry, diags);
  return diags.ok() ? std::move(g) : nullptr;
}

}  // namespace tether

#include <map>
#include <sstream>

#include "tether/graph.hpp"

namespace tether {

namespace {

void node_record(std::ostringstream& s, const GraphNode& n, const char* indent) {
  s << indent << "\"" << n.desc.name << "\" [label=\"{";
  std::string ins, outs;
  for (const auto& p : n.spec.inputs()) ins += (ins.empty() ? "" : "|") + ("<i_" + p.name + "> " + p.name);
  for (const auto& p : n.spec.outputs()) outs += (outs.empty() ? "" : "|") + ("<o_" + p.name + "> " + p.name);
  if (!ins.empty()) s << "{" << ins << "}|";
  s << n.desc.name << "\\n(" << n.desc.plugin << ")";
  if (!outs.empty()) s << "|{" << outs << "}";
  s << "}\"];\n";
}

}  // namespace

std::string Graph::to_dot() const {
  std::ostringstream s;
  s << "digraph tether {\n  rankdir=LR;\n  node [shape=record, fontname=\"Helvetica\"];\n";
  if (machines.empty()) {
    for (const auto& n : nodes) node_record(s, n, "  ");
  } else {
    // A cluster per machine; the edges between them are DDS topics.
    s << "  compound=true;\n";
    for (size_t m = 0; m < machines.size(); ++m) {
      s << "  subgraph \"cluster_" << machines[m] << "\" {\n    label=\"" << machines[m]
        << (machine == machines[m] ? " (this process)" : "")
        << "\";\n    style=rounded;\n    fontname=\"Helvetica\";\n";
      for (const auto& n : nodes)
        if (n.desc.machine == machines[m]) node_record(s, n, "    ");
      s << "  }\n";
    }
  }
  std::map<int, const MachineLink*> crossing;
  const auto links = machine_links(*this);
  for (const auto& l : links)
    for (int e : l.edges) crossing[e] = &l;
  for (size_t i = 0; i < edges.size(); ++i) {
    const auto& e = edges[i];
    s << "  \"" << e.desc.from_node << "\":o_" << e.desc.from_port << " -> \"" << e.desc.to_node
      << "\":i_" << e.desc.to_port << " [label=\"" << e.type;
    if (e.desc.policy != QueuePolicy::Block) s << "\\n" << to_string(e.desc.policy);
    auto c = crossing.find(static_cast<int>(i));
    if (c != crossing.end())
      s << "\\n" << c->second->topic << "\\n" << c->second->ros_type << " (" << c->second->qos
        << ")";
    s << "\"";
    if (e.desc.delayed) s << ", style=dashed, constraint=false";
    if (c != crossing.end()) s << ", penwidth=2, color=\"#1f5fa8\"";
    s << "];\n";
  }
  s << "}\n";
  return s.str();
}

}  // namespace tether

#include <sstream>

#include "tether/graph.hpp"

namespace tether {

std::string Graph::to_dot() const {
  std::ostringstream s;
  s << "digraph tether {\n  rankdir=LR;\n  node [shape=record, fontname=\"Helvetica\"];\n";
  for (const auto& n : nodes) {
    s << "  \"" << n.desc.name << "\" [label=\"{";
    std::string ins, outs;
    for (const auto& p : n.spec.inputs()) ins += (ins.empty() ? "" : "|") + ("<i_" + p.name + "> " + p.name);
    for (const auto& p : n.spec.outputs()) outs += (outs.empty() ? "" : "|") + ("<o_" + p.name + "> " + p.name);
    if (!ins.empty()) s << "{" << ins << "}|";
    s << n.desc.name << "\\n(" << n.desc.plugin << ")";
    if (!outs.empty()) s << "|{" << outs << "}";
    s << "}\"];\n";
  }
  for (const auto& e : edges) {
    s << "  \"" << e.desc.from_node << "\":o_" << e.desc.from_port << " -> \"" << e.desc.to_node
      << "\":i_" << e.desc.to_port << " [label=\"" << e.type;
    if (e.desc.policy != QueuePolicy::Block) s << "\\n" << to_string(e.desc.policy);
    s << "\"";
    if (e.desc.delayed) s << ", style=dashed, constraint=false";
    s << "];\n";
  }
  s << "}\n";
  return s.str();
}

}  // namespace tether

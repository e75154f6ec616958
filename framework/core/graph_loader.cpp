// Reads YAML graph files (with includes and overrides) into a GraphDesc, keeping the file,
// line and column of every node, edge and parameter for error messages.
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <cctype>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>

#include "tether/graph.hpp"
#include "yaml_value.hpp"

namespace fs = std::filesystem;

namespace tether {

const char* to_string(QueuePolicy p) {
  switch (p) {
    case QueuePolicy::Block: return "block";
    case QueuePolicy::DropOldest: return "drop-oldest";
    case QueuePolicy::KeepLatest: return "keep-latest";
  }
  return "?";
}

NodeDesc& GraphDesc::add_node(const std::string& name, const std::string& plugin) {
  nodes.push_back(NodeDesc{name, plugin, {}, {}, "", {}});
  return nodes.back();
}

static bool split_endpoint(const std::string& s, std::string& node, std::string& port) {
  auto dot = s.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == s.size()) return false;
  node = s.substr(0, dot);
  port = s.substr(dot + 1);
  return port.find('.') == std::string::npos;
}

EdgeDesc& GraphDesc::add_edge(const std::string& from, const std::string& to) {
  EdgeDesc e;
  if (!split_endpoint(from, e.from_node, e.from_port) || !split_endpoint(to, e.to_node, e.to_port))
    throw std::invalid_argument("edge endpoints are 'node.port': got '" + from + "' -> '" + to +
                                "'");
  edges.push_back(e);
  return edges.back();
}

namespace {

Location at(const std::string& file, const YAML::Node& n) {
  YAML::Mark m = n.Mark();
  if (m.line < 0) return {file, 0, 0};
  return {file, m.line + 1, m.column + 1};
}

/// `${graph_dir}` in a parameter names the folder of the file that sets it.
ConfigValue expand_graph_dir(const ConfigValue& v, const std::string& dir) {
  static const std::string key = "${graph_dir}";
  if (v.is_scalar()) {
    std::string t = v.text();
    for (size_t at = t.find(key); at != std::string::npos; at = t.find(key, at + dir.size()))
      t.replace(at, key.size(), dir);
    return ConfigValue(t);
  }
  if (v.is_list()) {
    std::vector<ConfigValue> items;
    for (const auto& e : v.items()) items.push_back(expand_graph_dir(e, dir));
    return ConfigValue::list(std::move(items));
  }
  if (v.is_map()) {
    std::vector<std::pair<std::string, ConfigValue>> entries;
    for (const auto& [k, e] : v.entries()) entries.emplace_back(k, expand_graph_dir(e, dir));
    return ConfigValue::map(std::move(entries));
  }
  return v;
}

std::string folder_of(const std::string& file) {
  std::error_code ec;
  fs::path dir = fs::absolute(fs::path(file).parent_path(), ec);
  return (ec ? fs::path(file).parent_path() : dir.lexically_normal()).string();
}

std::string trim(std::string s) {
  auto b = s.find_first_not_of(" \t");
  auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

/// Where each document of a YAML stream starts, and where its first node is.
struct DocumentMarks : YAML::EventHandler {
  std::vector<YAML::Mark> starts, nodes;

  void OnDocumentStart(const YAML::Mark& m) override { starts.push_back(m); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                const std::string&) override {
    node(m);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    node(m);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    node(m);
  }
  void OnMapEnd() override {}

 private:
  void node(const YAML::Mark& m) {
    if (nodes.size() < starts.size()) nodes.push_back(m);
  }
};

class Loader {
 public:
  explicit Loader(Diagnostics& d) : diags_(d) {}

  void load_file(const std::string& path, const Location& included_from, GraphDesc& out,
                 const std::string& default_machine = "") {
    std::error_code ec;
    fs::path canonical = fs::weakly_canonical(path, ec);
    std::string key = ec ? path : canonical.string();
    if (active_.count(key)) {
      diags_.error(included_from, "include cycle: '" + path + "' includes itself (directly or " +
                                      "through other files); remove one of the includes");
      return;
    }
    const std::string what = included_from.file.empty() ? "graph file" : "included graph file";
    fs::file_status st = fs::status(path, ec);
    if (!fs::is_regular_file(st)) {
      std::string why = !fs::exists(st)          ? "no such file"
                        : fs::is_directory(st)   ? "it is a directory, not a file"
                        : fs::is_fifo(st)        ? "it is a FIFO, not a regular file"
                        : fs::is_character_file(st) || fs::is_block_file(st)
                            ? "it is a device, not a regular file"
                            : "it is not a regular file";
      diags_.error(included_from,
                   "cannot open " + what + " '" + path + "': " + why +
                       (included_from.file.empty() ? ""
                                                   : " (paths are relative to the including file)"));
      return;
    }
    std::ifstream in(path, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.good() && !in.eof()) {
      diags_.error(included_from, "cannot read " + what + " '" + path + "'");
      return;
    }
    YAML::Node root;
    if (!parse(text, path, root)) return;
    active_.insert(key);
    read_root(root, path, out, default_machine);
    active_.erase(key);
  }

  /// One YAML document, with the syntax errors placed.
  bool parse(const std::string& text, const std::string& file, YAML::Node& root) {
    DocumentMarks docs;
    try {
      // yaml-cpp 0.7's LoadAll never ends on some bad input (a lone ',': jbeder/yaml-cpp#1040,
      // each turn a new empty document at the same place), so documents are counted first, up
      // to three, by events; a document starting where the last one did is that syntax error.
      std::istringstream in(text);
      YAML::Parser parser(in);
      while (docs.starts.size() < 3 && parser.HandleNextDocument(docs)) {
        const size_t n = docs.starts.size();
        if (n >= 2 && docs.starts[n - 1].pos == docs.starts[n - 2].pos) {
          const YAML::Mark& m = docs.starts[n - 1];
          diags_.error({file, m.line + 1, m.column + 1},
                       "YAML syntax: unexpected '" +
                           (static_cast<size_t>(m.pos) < text.size() ? text.substr(m.pos, 1) : "") +
                           "' (a ',' belongs inside [ ] or { })");
          return false;
        }
      }
      if (docs.nodes.size() > 1) {
        const YAML::Mark& m = docs.nodes[1];
        diags_.error({file, m.line + 1, m.column + 1},
                     "a graph file holds one YAML document, but a second one starts here (after "
                     "'---'), which would be ignored; merge it into the first or put it in a file "
                     "of its own");
        return false;
      }
      root = YAML::Load(text);
    } catch (const YAML::DeepRecursion& e) {
      diags_.error({file, e.mark.line + 1, e.mark.column + 1},
                   "the YAML is nested too deeply (more than " + std::to_string(e.depth()) +
                       " levels); a graph file needs a few");
      return false;
    } catch (const YAML::ParserException& e) {
      diags_.error({file, e.mark.line + 1, e.mark.column + 1}, "YAML syntax: " + e.msg);
      return false;
    } catch (const YAML::Exception& e) {
      diags_.error({file, 0, 0}, std::string("cannot read graph file: ") + e.what());
      return false;
    }
    return true;
  }

  /// YAML readers keep only one value of a repeated key: each repetition is an error.
  /// Returns the places of the repeated keys, which readers then skip (the first one counts).
  std::set<std::pair<int, int>> unique_keys(const YAML::Node& map, const std::string& file,
                                            const std::string& where) {
    std::set<std::pair<int, int>> repeated;
    std::map<std::string, Location> seen;
    for (const auto& kv : map) {
      if (!kv.first.IsScalar()) continue;
      Location l = at(file, kv.first);
      auto [it, fresh] = seen.emplace(kv.first.Scalar(), l);
      if (fresh) continue;
      repeated.insert({l.line, l.column});
      diags_.error(l, "key '" + kv.first.Scalar() + "' " + where + " is given twice (first at " +
                          it->second.file + ":" + std::to_string(it->second.line) + ":" +
                          std::to_string(it->second.column) +
                          "); only one would be read: merge them into one");
    }
    return repeated;
  }
  static bool skipped(const std::set<std::pair<int, int>>& repeated, const std::string& file,
                      const YAML::Node& key) {
    Location l = at(file, key);
    return repeated.count({l.line, l.column}) != 0;
  }

  /// A map key as text. A key that is a list or a map (`? [a, b]`) or empty (`~`) is an error
  /// here, and the entry is skipped: keys are names.
  bool key_text(const YAML::Node& key, const std::string& file, const std::string& where,
                std::string& out) {
    if (key.IsScalar()) {
      out = key.Scalar();
      return true;
    }
    diags_.error(at(file, key), std::string("a key ") + where + " is " +
                                    (key.IsNull() ? "empty" : key.IsSequence() ? "a list" : "a map") +
                                    "; keys are names");
    return false;
  }

  /// Node and thread names: letters, digits, '_' and '-', starting with a letter or '_'.
  static bool is_identifier(const std::string& s) {
    if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
    for (char c : s)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
    return s.find("->") == std::string::npos;
  }

  /// Machine names: as node names, but no '-' (they go into DDS topic names).
  static bool is_machine_name(const std::string& s) {
    return is_identifier(s) && s.find('-') == std::string::npos;
  }

  bool read_machine(const YAML::Node& v, const std::string& file, const std::string& what,
                    std::string& out) {
    std::string m = v.IsScalar() ? v.Scalar() : "";
    if (!is_machine_name(m)) {
      diags_.error(at(file, v), what + " must be a machine name (letters, digits and '_', " +
                                    "starting with a letter or '_'), e.g. robot or laptop");
      return false;
    }
    out = m;
    return true;
  }

  /// `default_machine` applies to the nodes of its file and of the files it includes that set
  /// none of their own; the top-level file's `name` and `machines` apply to the whole graph.
  void read_root(const YAML::Node& root, const std::string& file, GraphDesc& out,
                 std::string default_machine = "") {
    if (root.IsNull()) return;
    if (!root.IsMap()) {
      diags_.error(at(file, root), "a graph file is a map with 'nodes' and 'edges' keys");
      return;
    }
    unique_keys(root, file, "at the top level");
    static const std::vector<std::string> keys = {"include",  "nodes",           "edges",
                                                  "defaults", "description",     "name",
                                                  "machines", "default_machine"};
    for (const auto& kv : root) {
      std::string k;
      if (!key_text(kv.first, file, "at the top level", k)) continue;
      if (std::find(keys.begin(), keys.end(), k) == keys.end())
        diags_.error(at(file, kv.first),
                     "unknown top-level key '" + k + "'" + did_you_mean(k, keys) +
                         " (allowed: include, nodes, edges, defaults, description, name, " +
                         "machines, default_machine)");
    }
    const bool top = file == out.file;
    if (auto n = root["name"]) {
      std::string v = n.IsScalar() ? n.Scalar() : "";
      if (!is_machine_name(v))
        diags_.error(at(file, n), "'name' names the graph in DDS topics (/tether/NAME/...): " +
                                      std::string("letters, digits and '_', starting with a ") +
                                      "letter or '_', e.g. name: corridor_colour");
      else if (top) {
        out.name = v;
        out.name_where = at(file, n);
      }
    }
    if (auto ms = root["machines"]) {
      if (!ms.IsSequence()) {
        diags_.error(at(file, ms), "'machines' is a list of machine names, e.g. "
                                   "machines: [robot, laptop]");
      } else {
        for (const auto& m : ms) {
          std::string name;
          if (!read_machine(m, file, "an entry of 'machines'", name)) continue;
          bool seen = false;
          for (const auto& [known, where] : out.machines) seen |= known == name;
          if (!seen) out.machines.emplace_back(name, at(file, m));
        }
      }
    }
    if (auto dm = root["default_machine"]) {
      std::string m;
      if (read_machine(dm, file, "'default_machine'", m)) {
        default_machine = m;
        default_where_[m] = at(file, dm);
      }
    }
    if (auto inc = root["include"]) {
      std::vector<YAML::Node> items;
      if (inc.IsScalar()) items.push_back(inc);
      else if (inc.IsSequence()) for (const auto& i : inc) items.push_back(i);
      else diags_.error(at(file, inc), "'include' takes a file name or a list of file names");
      for (const auto& i : items) {
        if (!i.IsScalar()) {
          diags_.error(at(file, i), "an include entry is a file name");
          continue;
        }
        fs::path p = i.as<std::string>();
        if (p.is_relative()) p = fs::path(file).parent_path() / p;
        load_file(p.string(), at(file, i), out, default_machine);
      }
    }
    QueuePolicy policy = QueuePolicy::Block;
    size_t depth = 8;
    if (auto d = root["defaults"]) {
      if (!d.IsMap()) {
        diags_.error(at(file, d), "'defaults' is a map, e.g. {policy: drop-oldest, depth: 4}");
      } else {
        unique_keys(d, file, "in defaults");
        for (const auto& kv : d) {
          std::string k;
          if (!key_text(kv.first, file, "in defaults", k)) continue;
          if (k == "policy") read_policy(kv.second, file, policy);
          else if (k == "depth") read_depth(kv.second, file, depth);
          else diags_.error(at(file, kv.first), "unknown key '" + k + "' in defaults (allowed: "
                                                "policy, depth)");
        }
      }
    }
    if (auto nodes = root["nodes"]) read_nodes(nodes, file, out, default_machine);
    if (auto edges = root["edges"]) read_edges(edges, file, policy, depth, out);
  }

  void read_nodes(const YAML::Node& nodes, const std::string& file, GraphDesc& out,
                  const std::string& default_machine) {
    if (!nodes.IsMap()) {
      diags_.error(at(file, nodes), "'nodes' is a map from node name to {plugin, params}");
      return;
    }
    for (const auto& kv : nodes) {
      NodeDesc n;
      if (!key_text(kv.first, file, "in 'nodes'", n.name)) continue;
      n.where = at(file, kv.first);
      if (!is_identifier(n.name)) {
        diags_.error(n.where, "node name '" + n.name + "' is not a name: use letters, digits, "
                              "'_' and '-', starting with a letter or '_' (no '.', spaces or "
                              "quotes)");
        continue;
      }
      const YAML::Node& body = kv.second;
      if (!body.IsMap()) {
        diags_.error(at(file, body), "node '" + n.name + "' needs a map: {plugin: NAME, params: {...}}");
        continue;
      }
      const auto repeated = unique_keys(body, file, "of node '" + n.name + "'");
      for (const auto& f : body) {
        if (skipped(repeated, file, f.first)) continue;
        std::string k;
        if (!key_text(f.first, file, "of node '" + n.name + "'", k)) continue;
        if (k == "plugin") {
          n.plugin = f.second.IsScalar() ? f.second.as<std::string>() : "";
        } else if (k == "thread") {
          n.thread = f.second.IsScalar() ? f.second.as<std::string>() : "";
          if (!is_identifier(n.thread))
            diags_.error(at(file, f.second), "thread of node '" + n.name + "' must be a name " +
                                                 "(letters, digits, '_' and '-'), e.g. " +
                                                 "thread: vision");
        } else if (k == "machine") {
          if (read_machine(f.second, file, "machine of node '" + n.name + "'", n.machine))
            n.machine_where = at(file, f.second);
        } else if (k == "params") {
          if (!f.second.IsMap() && !f.second.IsNull()) {
            diags_.error(at(file, f.second), "'params' of node '" + n.name + "' is a map");
            continue;
          }
          const auto dup = unique_keys(f.second, file, "in the params of node '" + n.name + "'");
          const std::string dir = folder_of(file);
          for (const auto& p : f.second) {
            if (skipped(dup, file, p.first)) continue;
            std::string pname;
            if (!key_text(p.first, file, "in the params of node '" + n.name + "'", pname))
              continue;
            try {
              n.params[pname] = expand_graph_dir(detail::from_yaml(p.second), dir);
            } catch (const detail::YamlValueTooLarge& e) {
              diags_.error(at(file, p.second), "parameter '" + pname + "' of node '" + n.name +
                                                   "' is " + e.what() + "; write it out");
              continue;
            }
            n.param_locations[pname] = at(file, p.first);
          }
        } else {
          diags_.error(at(file, f.first), "unknown key '" + k + "' in node '" + n.name +
                                              "' (allowed: plugin, params, thread, machine)");
        }
      }
      if (n.machine.empty() && !default_machine.empty()) {
        n.machine = default_machine;
        n.machine_where = default_where_[default_machine];
      }
      if (n.plugin.empty()) {
        diags_.error(n.where, "node '" + n.name + "' has no 'plugin'; add plugin: NAME " +
                                  "(`tether plugins` lists them)");
        continue;
      }
      auto [first, fresh] = node_index_.emplace(n.name, out.nodes.size());
      if (!fresh) {
        const Location& w = out.nodes[first->second].where;
        diags_.error(n.where, "node '" + n.name + "' is defined twice; first at " + w.file + ":" +
                                  std::to_string(w.line) + ":" + std::to_string(w.column));
        continue;
      }
      out.nodes.push_back(std::move(n));
    }
  }

  void read_policy(const YAML::Node& v, const std::string& file, QueuePolicy& p) {
    std::string s = v.IsScalar() ? v.as<std::string>() : "";
    if (s == "block") p = QueuePolicy::Block;
    else if (s == "drop-oldest") p = QueuePolicy::DropOldest;
    else if (s == "keep-latest") p = QueuePolicy::KeepLatest;
    else
      diags_.error(at(file, v), "unknown queue policy '" + s + "'" +
                                    did_you_mean(s, {"block", "drop-oldest", "keep-latest"}) +
                                    " (allowed: block, drop-oldest, keep-latest)");
  }

  void read_depth(const YAML::Node& v, const std::string& file, size_t& depth) {
    long long d = 0;
    if (!v.IsScalar() || !YAML::convert<long long>::decode(v, d) || d < 1 || d > 1000000) {
      diags_.error(at(file, v), "queue depth must be a whole number from 1 to 1000000");
      return;
    }
    depth = static_cast<size_t>(d);
  }

  void read_edges(const YAML::Node& edges, const std::string& file, QueuePolicy policy,
                  size_t depth, GraphDesc& out) {
    if (edges.IsNull()) return;  // `edges:` with nothing under it
    if (!edges.IsSequence()) {
      diags_.error(at(file, edges), "'edges' is a list of 'a.out -> b.in' or {from, to}");
      return;
    }
    for (const auto& e : edges) {
      EdgeDesc d;
      d.policy = policy;
      d.depth = depth;
      d.where = at(file, e);
      std::string from, to;
      if (e.IsScalar()) {
        auto s = e.as<std::string>();
        auto arrow = s.find("->");
        if (arrow == std::string::npos) {
          diags_.error(d.where, "edge '" + s + "' must read 'node.port -> node.port'");
          continue;
        }
        from = trim(s.substr(0, arrow));
        to = trim(s.substr(arrow + 2));
      } else if (e.IsMap()) {
        const auto repeated = unique_keys(e, file, "in an edge");
        for (const auto& kv : e) {
          if (skipped(repeated, file, kv.first)) continue;
          std::string k;
          if (!key_text(kv.first, file, "in an edge", k)) continue;
          if (k == "from") from = kv.second.as<std::string>("");
          else if (k == "to") to = kv.second.as<std::string>("");
          else if (k == "policy") read_policy(kv.second, file, d.policy);
          else if (k == "depth") read_depth(kv.second, file, d.depth);
          else if (k == "delayed") {
            bool b = false;
            if (!YAML::convert<bool>::decode(kv.second, b))
              diags_.error(at(file, kv.second), "'delayed' is true or false");
            d.delayed = b;
          } else {
            diags_.error(at(file, kv.first), "unknown key '" + k + "' in edge (allowed: from, " +
                                                 "to, policy, depth, delayed)");
          }
        }
      } else {
        diags_.error(d.where, "an edge is 'a.out -> b.in' or {from: a.out, to: b.in}");
        continue;
      }
      if (!split_endpoint(from, d.from_node, d.from_port)) {
        diags_.error(d.where, "edge source '" + from + "' must be 'node.port'");
        continue;
      }
      if (!split_endpoint(to, d.to_node, d.to_port)) {
        diags_.error(d.where, "edge target '" + to + "' must be 'node.port'");
        continue;
      }
      if (d.policy == QueuePolicy::KeepLatest) d.depth = 1;
      out.edges.push_back(d);
    }
  }

 private:
  Diagnostics& diags_;
  std::set<std::string> active_;
  std::unordered_map<std::string, size_t> node_index_;
  std::map<std::string, Location> default_where_;
};

}  // namespace

namespace {
void require_nodes(const GraphDesc& g, size_t errors_before, Diagnostics& diags) {
  if (g.nodes.empty() && diags.items().size() == errors_before)
    diags.error({g.file, 1, 1}, "the graph has no nodes; add a 'nodes:' map of "
                                "name: {plugin: NAME, params: {...}}");
}

/// The graph's name when the file gives none: its file name without the extension, with
/// what a ROS name cannot hold turned into '_' and runs of '_' made one (ROS 2 names have no
/// "__": a--b.yaml is a_b).
void default_name(GraphDesc& g) {
  if (!g.name.empty()) return;
  std::string stem;
  for (char c : fs::path(g.file).stem().string()) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    if (c == '_' && !stem.empty() && stem.back() == '_') continue;
    stem += c;
  }
  if (stem.empty() || std::isdigit(static_cast<unsigned char>(stem[0]))) stem = "g" + stem;
  g.name = stem;
  g.name_where = {g.file, 1, 1};
}
}  // namespace

GraphDesc load_graph_file(const std::string& path, Diagnostics& diags) {
  GraphDesc g;
  g.file = path;
  size_t before = diags.items().size();
  Loader(diags).load_file(path, Location{}, g);
  require_nodes(g, before, diags);
  default_name(g);
  return g;
}

GraphDesc load_graph_string(const std::string& yaml, const std::string& name, Diagnostics& diags) {
  GraphDesc g;
  g.file = name;
  size_t before = diags.items().size();
  Loader loader(diags);
  YAML::Node root;
  if (loader.parse(yaml, name, root)) loader.read_root(root, name, g);
  require_nodes(g, before, diags);
  default_name(g);
  return g;
}

void apply_override(GraphDesc& g, const std::string& assignment, Diagnostics& diags) {
  Location where{"--set " + assignment, 0, 0};
  auto eq = assignment.find('=');
  auto dot = assignment.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq) {
    diags.error(where, "an override reads node.param=value");
    return;
  }
  std::string node = assignment.substr(0, dot);
  std::string param = assignment.substr(dot + 1, eq - dot - 1);
  std::string value = assignment.substr(eq + 1);
  for (auto& n : g.nodes) {
    if (n.name != node) continue;
    n.params[param] = expand_graph_dir(ConfigValue::parse_yaml(value), folder_of(g.file));
    n.param_locations[param] = where;
    return;
  }
  std::vector<std::string> names;
  for (const auto& n : g.nodes) names.push_back(n.name);
  diags.error(where, "no node named '" + node + "' in the graph" + did_you_mean(node, names));
}

}  // namespace tether

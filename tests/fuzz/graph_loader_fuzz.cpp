// Fuzz target: the graph loader (framework/core/graph_loader.cpp) and the graph builder, as
// `tether check` runs them, against built-in plugins (the core nodes and the framework's test
// nodes, linked in). Problems in the graph are diagnostics, never exceptions: anything that
// escapes load_graph is a finding.
//
// Input: the main graph file. A line `#file NAME` starts another file, NAME, in the same
// folder (for `include:`); a line `#set node.param=value` is an override. Both are YAML
// comments, so every input is also a graph file as written.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "tether/graph.hpp"
#include "tether/registry.hpp"

namespace {

namespace fs = std::filesystem;

struct File {
  std::string name, text;
};

// A name made of [A-Za-z0-9_.-], not starting with '.', at most 32 characters; "" if none.
std::string file_name(const std::string& s) {
  std::string n;
  for (char c : s)
    if ((std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.') &&
        n.size() < 32)
      n += c;
  return n.empty() || n[0] == '.' ? "" : n;
}

// Aliases make a small text a tree of exponential size (nested anchors), so the walk has a
// budget of nodes; when it runs out the input counts as reaching /proc and is skipped.
bool any_scalar_contains(const YAML::Node& n, const std::string& what, long& budget,
                         int depth = 0) {
  if (--budget < 0 || depth > 64) return true;
  if (n.IsScalar()) return n.Scalar().find(what) != std::string::npos;
  for (const auto& e : n) {
    if (n.IsMap()) {
      if (any_scalar_contains(e.first, what, budget, depth + 1) ||
          any_scalar_contains(e.second, what, budget, depth + 1))
        return true;
    } else if (any_scalar_contains(e, what, budget, depth + 1)) {
      return true;
    }
  }
  return false;
}

// Includes may name any file: keep the fuzzer away from /proc (as root, /proc/kcore reads
// without end). A literal "proc" is skipped; escapes could spell it, so then each file is
// parsed first and skipped when a scalar holds it.
bool may_reach_proc(const std::vector<File>& files) {
  for (const File& f : files) {
    if (f.text.find("proc") != std::string::npos) return true;
    if (f.text.find('\\') == std::string::npos) continue;
    try {
      // Load, not LoadAll: the loader reads one document, and LoadAll can loop for ever.
      long budget = 100000;
      if (any_scalar_contains(YAML::Load(f.text), "proc", budget)) return true;
    } catch (...) {
    }
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::vector<File> files{{"main.yaml", ""}};
  std::vector<std::string> overrides;
  for (size_t pos = 0; pos < input.size();) {
    size_t end = input.find('\n', pos);
    if (end == std::string::npos) end = input.size();
    const std::string line = input.substr(pos, end - pos);
    if (line.rfind("#file ", 0) == 0) {
      files.push_back({file_name(line.substr(6)), ""});
    } else {
      if (line.rfind("#set ", 0) == 0) overrides.push_back(line.substr(5));
      files.back().text += input.substr(pos, end - pos + (end < input.size() ? 1 : 0));
    }
    pos = end + 1;
  }
  if (may_reach_proc(files)) return -1;  // not added to the corpus

  static const fs::path dir = tether_fuzz::scratch_dir() / "graph";
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir);
  for (const File& f : files)
    if (!f.name.empty())
      tether_fuzz::write_file(dir / f.name, reinterpret_cast<const uint8_t*>(f.text.data()),
                              f.text.size());

  tether::Diagnostics diags;
  auto graph = tether::load_graph((dir / "main.yaml").string(), overrides,
                                  tether::PluginRegistry::global(), diags);
  if (graph) {
    (void)graph->to_dot();
  } else if (diags.ok()) {
    __builtin_trap();  // no graph must come with a reason
  }
  for (const auto& d : diags.items()) (void)d.format();

  // The same text as a string, as tests and tools load graphs made in memory (named as the
  // file, so includes resolve in the scratch folder too).
  tether::Diagnostics string_diags;
  tether::GraphDesc desc =
      tether::load_graph_string(files[0].text, (dir / "main.yaml").string(), string_diags);
  for (const std::string& o : overrides) tether::apply_override(desc, o, string_diags);
  return 0;
}

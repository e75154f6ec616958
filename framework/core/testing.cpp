#include "tether/testing.hpp"

#include <map>
#include <set>

#include "graph_build.hpp"
#include "run_session.hpp"
#include "tether/registry.hpp"

namespace tether::testing {

struct Harness::Impl {
  PluginRegistry own_registry;  ///< node_of<N>: the class, registered here only
  std::unique_ptr<Graph> graph;
  std::atomic<int> stop_requests{0};
  std::unique_ptr<detail::RunSession> session;
  bool single = false;  ///< one node: ports may be named without the node
  bool started = false, finished = false;
  std::map<std::pair<int, int>, detail::EdgeQueue*> feeds;  ///< (node, input)
  std::map<std::string, uint64_t> seqs;
  struct Tap {
    detail::EdgeQueue* queue;
    std::vector<Packet> received;
  };
  std::map<std::pair<int, int>, Tap> taps;  ///< (node, output)
  std::string error;

  /// "node.port" or, for one node, "port".
  std::pair<int, std::string> split(const std::string& name) const {
    auto dot = name.find('.');
    if (dot == std::string::npos) {
      if (!single)
        throw std::invalid_argument("'" + name + "': name ports of a graph as node.port");
      return {0, name};
    }
    int n = graph->find(name.substr(0, dot));
    if (n < 0) throw std::invalid_argument("no node named '" + name.substr(0, dot) + "'");
    return {n, name.substr(dot + 1)};
  }

  std::pair<int, int> input(const std::string& name) const {
    auto [n, port] = split(name);
    int p = graph->nodes[n].spec.find_input(port);
    if (p < 0)
      throw std::invalid_argument("node '" + graph->nodes[n].desc.name + "' has no input '" +
                                  port + "'");
    return {n, p};
  }

  detail::EdgeQueue* feed(const std::string& name) {
    auto key = input(name);
    auto it = feeds.find(key);
    if (it != feeds.end()) return it->second;
    for (const auto& e : graph->edges)
      if (e.to == key.first && e.to_port == key.second)
        throw std::invalid_argument("input '" + name + "' is fed by an edge of the graph");
    if (started)
      throw std::logic_error("input '" + name + "' was not connected when the run started; "
                             "feed it (or connect() it) before the first run()");
    return feeds[key] = session->add_feed(key.first, key.second);
  }

  void drain_taps() {
    for (auto& [key, tap] : taps) {
      Packet p;
      while (tap.queue->pop(p)) tap.received.push_back(std::move(p));
    }
  }

  bool ensure_started() {
    if (!started) {
      started = true;
      if (!session->start()) error = session->error();
    }
    return error.empty();
  }

  bool round() {
    if (!ensure_started() || finished) return false;
    bool progressed = session->round();
    drain_taps();
    if (!session->error().empty()) error = session->error();
    return progressed && error.empty();
  }
};

Harness::Harness(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Harness::Harness(Harness&&) noexcept = default;
Harness& Harness::operator=(Harness&&) noexcept = default;
Harness::~Harness() {
  if (impl_ && impl_->session) impl_->session->stop();
}

namespace {

std::unique_ptr<Graph> build(const GraphDesc& desc, const PluginRegistry& registry) {
  Diagnostics diags;
  auto g = detail::build_graph(desc, registry, diags, true);
  if (!g || !diags.ok()) throw std::invalid_argument(diags.format());
  return g;
}

void open_session(Harness::Impl& impl);

}  // namespace

Harness Harness::node(const std::string& plugin, const ParamMap& params) {
  auto impl = std::make_unique<Impl>();
  PluginRegistry::global().load_default();
  GraphDesc desc;
  desc.file = "(harness)";
  desc.add_node("node", plugin).params = params;
  impl->graph = build(desc, PluginRegistry::global());
  impl->single = true;
  open_session(*impl);
  return Harness(std::move(impl));
}

Harness Harness::of_record(const tether_plugin_record* record, const ParamMap& params) {
  auto impl = std::make_unique<Impl>();
  impl->own_registry.add(record);
  GraphDesc desc;
  desc.file = "(harness)";
  desc.add_node("node", record->name).params = params;
  impl->graph = build(desc, impl->own_registry);
  impl->single = true;
  open_session(*impl);
  return Harness(std::move(impl));
}

Harness Harness::graph(const std::string& yaml) {
  auto impl = std::make_unique<Impl>();
  PluginRegistry::global().load_default();
  Diagnostics diags;
  GraphDesc desc = load_graph_string(yaml, "(harness graph)", diags);
  if (!diags.ok()) throw std::invalid_argument(diags.format());
  impl->graph = build(desc, PluginRegistry::global());
  open_session(*impl);
  return Harness(std::move(impl));
}

namespace {

void open_session(Harness::Impl& impl) {
  RunOptions options;
  options.deterministic = true;
  options.watchdog_s = 0;
  impl.session = std::make_unique<detail::RunSession>(*impl.graph, options, impl.stop_requests);
  if (!impl.session->prepare()) throw std::invalid_argument(impl.session->error());
  Graph& g = *impl.graph;
  std::set<std::pair<int, int>> fed;
  for (const auto& e : g.edges) fed.insert({e.to, e.to_port});
  for (size_t n = 0; n < g.nodes.size(); ++n) {
    const Spec& s = g.nodes[n].spec;
    for (size_t p = 0; p < s.inputs().size(); ++p) {
      const auto& port = s.inputs()[p];
      std::pair<int, int> key{static_cast<int>(n), static_cast<int>(p)};
      if (!fed.count(key) && (port.required || port.mode == InputMode::Latest))
        impl.feeds[key] = impl.session->add_feed(key.first, key.second);
    }
    for (size_t o = 0; o < s.outputs().size(); ++o)
      impl.taps[{static_cast<int>(n), static_cast<int>(o)}] =
          Harness::Impl::Tap{impl.session->add_tap(static_cast<int>(n), static_cast<int>(o)), {}};
  }
}

}  // namespace

uint64_t Harness::next_seq(const std::string& input) { return impl_->seqs[input]++; }

void Harness::feed_packet(const std::string& input, Packet p) {
  static const std::atomic<bool> never{false};
  auto key = impl_->input(input);
  const std::string& want = impl_->graph->nodes[key.first].spec.inputs()[key.second].type;
  if (want != "*" && want != p.type())
    throw std::invalid_argument("input '" + input + "' takes " + want + ", fed " + p.type());
  impl_->feed(input)->push(std::move(p), never);
}

void Harness::connect(const std::string& input) { impl_->feed(input); }

void Harness::close(const std::string& input) { impl_->feed(input)->close(); }

bool Harness::run(size_t max_rounds) {
  for (size_t k = 0; k < max_rounds && impl_->round(); ++k) {
  }
  return impl_->error.empty();
}

bool Harness::step() { return impl_->round(); }

RunResult Harness::finish() {
  for (auto& [key, q] : impl_->feeds) q->close();
  run();
  impl_->drain_taps();
  impl_->finished = true;
  impl_->session->stop();
  RunResult r = impl_->session->result(0);
  impl_->error = r.error;
  return r;
}

std::string Harness::set_param(const std::string& param, const ConfigValue& value) {
  auto [n, name] = impl_->split(param);
  return impl_->session->set_param(n, name, value);
}

std::vector<ParamState> Harness::params(const std::string& node) const {
  int n = node.empty() ? 0 : impl_->graph->find(node);
  if (n < 0) throw std::invalid_argument("no node named '" + node + "'");
  return impl_->session->params(n);
}

std::vector<Packet> Harness::packets(const std::string& output) const {
  auto [n, port] = impl_->split(output);
  int o = impl_->graph->nodes[n].spec.find_output(port);
  if (o < 0)
    throw std::invalid_argument("node '" + impl_->graph->nodes[n].desc.name + "' has no output '" +
                                port + "'");
  impl_->drain_taps();
  return impl_->taps.at({n, o}).received;
}

void Harness::clear_outputs() {
  impl_->drain_taps();
  for (auto& [key, tap] : impl_->taps) tap.received.clear();
}

bool Harness::ok() const { return impl_->error.empty(); }
const std::string& Harness::error() const { return impl_->error; }

Node* Harness::raw_instance(const std::string& node) const {
  int n = node.empty() ? 0 : impl_->graph->find(node);
  return n < 0 ? nullptr : impl_->graph->nodes[n].node.get();
}

}  // namespace tether::testing

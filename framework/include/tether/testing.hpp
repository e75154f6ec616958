// Node test harness: runs one node, or a small graph, deterministically inside a test. Feed
// typed messages with stamps into inputs, run, read what each output sent, and change
// parameters between messages. The node runs in the runtime's own runner (same
// synchronisation, same parameter checks, same lifecycle) on the deterministic scheduler.
//
//   auto h = tether::testing::Harness::node("kalman_cv", {{"q", "[10, 10]"}});
//   h.feed("measurement", target, 0);
//   h.run();
//   auto out = h.outputs<tether::Target>("target");
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "tether/config_value.hpp"
#include "tether/plugin.hpp"
#include "tether/runtime.hpp"

namespace tether::testing {

/// One message an output sent.
template <class T>
struct Received {
  int64_t stamp_ns = 0;
  uint64_t seq = 0;
  std::shared_ptr<const T> value;
  const T& operator*() const { return *value; }
  const T* operator->() const { return value.get(); }
};

using ParamMap = std::map<std::string, ConfigValue>;

class Harness {
 public:
  /// One node of a loaded plugin (from the default plugin path), with parameters as a graph
  /// file would give them. Ports are named "port" (or "node.port"). Throws
  /// std::invalid_argument with the graph's diagnostics when the parameters are invalid.
  static Harness node(const std::string& plugin, const ParamMap& params = {});
  /// One node of class N, which need not be registered (a test's own class).
  template <class N>
  static Harness node_of(const ParamMap& params = {}) {
    static const tether_plugin_record record{
        TETHER_PLUGIN_ABI, "test_node", TETHER_VERSION, __FILE__,
        []() -> void* { return static_cast<Node*>(new N()); }};
    return of_record(&record, params);
  }
  /// A small graph as YAML text (plugins from the default plugin path). Inputs that no edge
  /// feeds are fed by the test as "node.port".
  static Harness graph(const std::string& yaml);

  Harness(Harness&&) noexcept;
  Harness& operator=(Harness&&) noexcept;
  ~Harness();  ///< stops the nodes if finish() was not called

  /// Queues a message on an input (before the first run for an optional input, so that it is
  /// connected; required inputs and latest() inputs are always connected).
  template <class T>
  void feed(const std::string& input, T value, int64_t stamp_ns) {
    feed_packet(input, Packet::of<T>(std::make_shared<const T>(std::move(value)), stamp_ns,
                                     next_seq(input)));
  }
  void feed_packet(const std::string& input, Packet p);
  /// Connects an optional input without feeding it yet.
  void connect(const std::string& input);
  /// End of stream on one input.
  void close(const std::string& input);

  /// Starts the nodes (first call) and runs rounds until nothing can run or `max_rounds`
  /// rounds have run: every message fed so far is processed; sources fire once per round.
  /// False once a node has failed (see error()).
  bool run(size_t max_rounds = SIZE_MAX);
  /// One round; false when nothing ran.
  bool step();
  /// Closes every input, runs to the end of every stream and stops the nodes.
  RunResult finish();

  /// Changes a dynamic parameter ("param" for one node, "node.param" in a graph). "" when
  /// accepted, else the error a graph file would get. Applied before the next round.
  std::string set_param(const std::string& param, const ConfigValue& value);
  std::vector<ParamState> params(const std::string& node = "") const;

  /// Everything an output ("port" or "node.port") sent so far.
  std::vector<Packet> packets(const std::string& output) const;
  template <class T>
  std::vector<Received<T>> outputs(const std::string& output) const {
    std::vector<Received<T>> out;
    for (const Packet& p : packets(output)) out.push_back({p.stamp_ns, p.seq, p.as<T>()});
    return out;
  }
  void clear_outputs();

  bool ok() const;
  const std::string& error() const;
  /// The node instance of this run, as class N (null when it is not one).
  template <class N>
  N* instance(const std::string& node = "") const {
    return dynamic_cast<N*>(raw_instance(node));
  }

  struct Impl;  ///< implementation (framework/core/testing.cpp)

 private:
  explicit Harness(std::unique_ptr<Impl> impl);
  static Harness of_record(const tether_plugin_record* record, const ParamMap& params);
  uint64_t next_seq(const std::string& input);
  Node* raw_instance(const std::string& node) const;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tether::testing

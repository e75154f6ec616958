// Node: the unit a plugin provides. declare() says what it is; process() does the work.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tether/packet.hpp"
#include "tether/params.hpp"
#include "tether/spec.hpp"

namespace tether {

class Context;

/// Base class of every plugin node. A run creates a fresh instance of every node, so nothing
/// carries over from one run to the next. Lifecycle: declare (also used by tools, without
/// running), bound parameter fields written, start (parameters validated), process (once per
/// firing; sources: until ctx.finish()), stop (always called once the run ends, also after a
/// failure elsewhere). Dynamic parameters change between two process() calls, never during one.
class Node {
 public:
  virtual ~Node() = default;
  virtual void declare(Spec& spec) = 0;
  virtual void start(const Params& params) { (void)params; }
  virtual void process(Context& ctx) = 0;
  virtual void stop() {}
};

namespace detail {
class NodeRunner;
}

/// What a node sees during one process() call. Made by the runtime (and tether/testing.hpp).
class Context {
 public:
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  /// The message on `port` for this firing (trigger inputs) or its newest value (latest
  /// inputs); null when there is none.
  template <class T>
  std::shared_ptr<const T> get(const Input<T>& port) const {
    return in_[port.index].template as<T>();
  }
  const Packet& packet(int input) const { return in_[input]; }
  template <class T>
  const Packet& packet(const Input<T>& port) const {
    return in_[port.index];
  }
  template <class T>
  bool has(const Input<T>& port) const {
    return !in_[port.index].empty();
  }

  /// Sends a new message stamped with the firing's stamp (sources: set_stamp or now).
  template <class T>
  void send(const Output<T>& port, T value) {
    send(port, std::make_shared<const T>(std::move(value)));
  }
  template <class T>
  void send(const Output<T>& port, std::shared_ptr<const T> value) {
    emit(port.index, Packet::of<T>(std::move(value), stamp_, seq_[port.index]++));
  }
  /// Forwards a packet unchanged (same payload, stamp and sequence number).
  template <class T>
  void forward(const Output<T>& port, const Packet& p) {
    emit(port.index, p);
  }

  /// Stamp of this firing: that of the triggering input (the newest of a synchronised set).
  int64_t stamp_ns() const { return stamp_; }
  void set_stamp(int64_t stamp_ns) { stamp_ = stamp_ns; }

  /// Sources: no more messages; the node's outputs are closed after this call.
  void finish() { finished_ = true; }
  bool finished() const { return finished_; }

  bool stopping() const;
  /// Deterministic (replay, test, fit) runs: sources must not pace to the wall clock.
  bool deterministic() const { return deterministic_; }
  /// Sleeps until the steady-clock time, or less when the run is stopping; returns at once
  /// in deterministic runs.
  void sleep_until(int64_t steady_ns);
  const std::string& node_name() const { return name_; }
  /// Adds `n` to this node's counter `what` ("dropped_samples", ...), reported with the run's
  /// statistics (`tether run --stats`, NodeStats::counters). Any thread of the node.
  void count(const std::string& what, uint64_t n = 1);

 private:
  friend class detail::NodeRunner;
  Context(std::string node_name, detail::NodeRunner* runner, size_t inputs, size_t outputs,
          bool deterministic)
      : name_(std::move(node_name)), runner_(runner), in_(inputs), seq_(outputs, 0),
        deterministic_(deterministic) {}
  void emit(int output, Packet p);

  std::string name_;
  detail::NodeRunner* runner_;
  std::vector<Packet> in_;
  std::vector<uint64_t> seq_;
  int64_t stamp_ = 0;
  bool finished_ = false;
  bool deterministic_ = false;
};

}  // namespace tether

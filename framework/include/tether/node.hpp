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

/// Base class of every plugin node. Lifecycle: declare (also used by tools, without running),
/// start (parameters validated), process (once per firing; sources: until ctx.finish()),
/// stop (always called once the run ends, also after a failure elsewhere).
class Node {
 public:
  virtual ~Node() = default;
  virtual void declare(Spec& spec) = 0;
  virtual void start(const Params& params) { (void)params; }
  virtual void process(Context& ctx) = 0;
  virtual void stop() {}
};

/// Implemented by the schedulers: where sent packets go and what the run looks like.
class Emitter {
 public:
  virtual ~Emitter() = default;
  virtual void emit(int output, Packet p) = 0;
  virtual bool stopping() const = 0;
  virtual bool deterministic() const = 0;
  /// Sleeps until the steady-clock time, or less when the run is stopping.
  virtual void sleep_until(int64_t steady_ns) = 0;
};

/// What a node sees during one process() call.
class Context {
 public:
  Context(std::string node_name, Emitter* emitter, size_t inputs, size_t outputs)
      : name_(std::move(node_name)), emitter_(emitter), in_(inputs), seq_(outputs, 0) {}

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
    emitter_->emit(port.index, Packet::of<T>(std::move(value), stamp_, seq_[port.index]++));
  }
  /// Forwards a packet unchanged (same payload, stamp and sequence number).
  template <class T>
  void forward(const Output<T>& port, const Packet& p) {
    emitter_->emit(port.index, p);
  }

  /// Stamp of this firing: that of the triggering input (the newest of a synchronised set).
  int64_t stamp_ns() const { return stamp_; }
  void set_stamp(int64_t stamp_ns) { stamp_ = stamp_ns; }

  /// Sources: no more messages; the node's outputs are closed after this call.
  void finish() { finished_ = true; }
  bool finished() const { return finished_; }

  bool stopping() const { return emitter_->stopping(); }
  /// Deterministic (replay, test, fit) runs: sources must not pace to the wall clock.
  bool deterministic() const { return emitter_->deterministic(); }
  void sleep_until(int64_t steady_ns) {
    if (!deterministic()) emitter_->sleep_until(steady_ns);
  }
  const std::string& node_name() const { return name_; }

  // Runtime side.
  std::vector<Packet>& inputs() { return in_; }

 private:
  std::string name_;
  Emitter* emitter_;
  std::vector<Packet> in_;
  std::vector<uint64_t> seq_;
  int64_t stamp_ = 0;
  bool finished_ = false;
};

}  // namespace tether

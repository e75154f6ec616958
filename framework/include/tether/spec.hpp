// Spec: everything a node declares about itself (ports, parameters, synchronisation), in one
// place, before it runs. The runtime validates graphs against it and `tether inspect` prints it.
#pragma once

#include <deque>
#include <string>
#include <vector>

#include "tether/packet.hpp"
#include "tether/params.hpp"

namespace tether {

/// How an input takes part in firing a node.
enum class InputMode {
  Trigger,  ///< queued; a message (or a synchronised set) makes the node run
  Latest,   ///< sampled: the newest value is visible when the node runs, but never triggers it
};

/// How several trigger inputs are combined into one firing.
enum class SyncPolicy {
  Exact,        ///< one message per input, all with the same stamp
  Approximate,  ///< one message per input, stamps within a tolerance
  Any,          ///< each message fires on its own (oldest stamp first)
};

struct PortSpec {
  std::string name;
  std::string type;  ///< message type name; "*" for Any
  std::string doc;
  bool is_input = true;
  bool required = true;  ///< inputs: must be connected
  InputMode mode = InputMode::Trigger;
  int same_as = -1;  ///< outputs: index of the input whose type this output forwards
};

/// Handle to a declared port, held by the node and passed to Context to read or send.
template <class T>
struct Input {
  int index = -1;
};
template <class T>
struct Output {
  int index = -1;
};

/// Fluent refinement of an input: `in_ = s.input<Window>("window", "...").latest().optional();`
template <class T>
class InputDecl {
 public:
  InputDecl(PortSpec* p, int index) : p_(p), index_(index) {}
  InputDecl& optional() { p_->required = false; return *this; }
  InputDecl& latest() { p_->mode = InputMode::Latest; return *this; }
  operator Input<T>() const { return Input<T>{index_}; }  // NOLINT: intended conversion

 private:
  PortSpec* p_;
  int index_;
};

class Spec {
 public:
  /// One-line description shown by `tether plugins` and `tether inspect`.
  void doc(std::string text) { doc_ = std::move(text); }

  template <class T>
  InputDecl<T> input(std::string name, std::string doc) {
    inputs_.push_back(PortSpec{std::move(name), MessageTraits<T>::name, std::move(doc)});
    return InputDecl<T>(&inputs_.back(), static_cast<int>(inputs_.size()) - 1);
  }

  template <class T>
  Output<T> output(std::string name, std::string doc) {
    PortSpec p{std::move(name), MessageTraits<T>::name, std::move(doc)};
    p.is_input = false;
    outputs_.push_back(std::move(p));
    return Output<T>{static_cast<int>(outputs_.size()) - 1};
  }

  /// An output that carries whatever type arrives on `in` (pass-through, delay, recorder tap).
  template <class T>
  Output<Any> output_like(const Input<T>& in, std::string name, std::string doc) {
    Output<Any> o = output<Any>(std::move(name), std::move(doc));
    outputs_.back().same_as = in.index;
    return o;
  }

  ParamDecl param(std::string name, bool def, std::string doc);
  ParamDecl param(std::string name, int def, std::string doc);
  ParamDecl param(std::string name, int64_t def, std::string doc);
  ParamDecl param(std::string name, double def, std::string doc);
  ParamDecl param(std::string name, const char* def, std::string doc);
  ParamDecl param(std::string name, std::string def, std::string doc);
  ParamDecl param(std::string name, std::vector<double> def, std::string doc);

  /// Combine several trigger inputs by stamp; tolerance for Approximate, in seconds.
  void sync(SyncPolicy policy, double tolerance_s = 0.0) {
    sync_ = policy;
    tolerance_ns_ = static_cast<int64_t>(tolerance_s * 1e9);
  }

  // Read side, for the runtime and tools.
  const std::string& doc() const { return doc_; }
  const std::deque<PortSpec>& inputs() const { return inputs_; }
  const std::deque<PortSpec>& outputs() const { return outputs_; }
  const std::deque<ParamSpec>& params() const { return params_; }
  const ParamSpec* find_param(const std::string& name) const;
  int find_input(const std::string& name) const;
  int find_output(const std::string& name) const;
  SyncPolicy sync_policy() const { return sync_; }
  int64_t sync_tolerance_ns() const { return tolerance_ns_; }
  bool is_source() const { return inputs_.empty(); }

 private:
  ParamDecl add_param(std::string name, ParamType type, ParamValue def, std::string doc);

  std::string doc_;
  // deques: declarations hand out pointers that must stay valid while more are added.
  std::deque<PortSpec> inputs_, outputs_;
  std::deque<ParamSpec> params_;
  SyncPolicy sync_ = SyncPolicy::Exact;
  int64_t tolerance_ns_ = 0;
};

}  // namespace tether

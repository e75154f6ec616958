// Spec: everything a node declares about itself (ports, parameters, synchronisation), in one
// place, before it runs. The runtime validates graphs against it and `tether inspect` prints it.
#pragma once

#include <deque>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "tether/config_value.hpp"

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

namespace detail {
/// The parameter type a bound field of type T reads as.
template <class T>
constexpr ParamType param_type_of() {
  if constexpr (std::is_same_v<T, bool>) return ParamType::Bool;
  else if constexpr (std::is_integral_v<T>) return ParamType::Int;
  else if constexpr (std::is_floating_point_v<T>) return ParamType::Double;
  else if constexpr (std::is_same_v<T, std::string>) return ParamType::String;
  else if constexpr (std::is_same_v<T, std::vector<double>>) return ParamType::DoubleList;
  else if constexpr (std::is_same_v<T, std::vector<std::string>>) return ParamType::StringList;
  else static_assert(sizeof(T) == 0, "bound parameters are bool, integers, floating point, "
                                     "std::string, std::vector<double> or "
                                     "std::vector<std::string>");
}
/// A checked parameter value as the field's type.
template <class T>
T param_as(const ParamValue& v) {
  if constexpr (std::is_same_v<T, bool>) return std::get<bool>(v);
  else if constexpr (std::is_integral_v<T>) return static_cast<T>(std::get<int64_t>(v));
  else if constexpr (std::is_floating_point_v<T>) {
    if (auto* i = std::get_if<int64_t>(&v)) return static_cast<T>(*i);
    return static_cast<T>(std::get<double>(v));
  } else return std::get<T>(v);
}
template <class T, class D>
ParamValue param_default(const D& d) {
  if constexpr (std::is_same_v<T, bool>) return static_cast<bool>(d);
  else if constexpr (std::is_integral_v<T>) return static_cast<int64_t>(d);
  else if constexpr (std::is_floating_point_v<T>) return static_cast<double>(d);
  else return T(d);
}
}  // namespace detail

class Spec {
 public:
  Spec() = default;
  /// `configured`: the parameters the graph sets for this node, readable in declare() so that
  /// ports can follow them (see config()); null for tools that only inspect a plugin.
  explicit Spec(const std::map<std::string, ConfigValue>* configured) : configured_(configured) {}

  /// One-line description shown by `tether plugins` and `tether inspect`.
  void doc(std::string text) { doc_ = std::move(text); }

  /// Real-time runs: this node waits on something outside the graph inside process() (a
  /// disk, a device), so it gets a thread of its own instead of a worker of the shared pool.
  void own_thread() { own_thread_ = true; }

  template <class T>
  InputDecl<T> input(std::string name, std::string doc) {
    check_new_port(inputs_, name, "input");
    inputs_.push_back(PortSpec{std::move(name), MessageTraits<T>::name, std::move(doc)});
    return InputDecl<T>(&inputs_.back(), static_cast<int>(inputs_.size()) - 1);
  }

  template <class T>
  Output<T> output(std::string name, std::string doc) {
    check_new_port(outputs_, name, "output");
    PortSpec p{std::move(name), MessageTraits<T>::name, std::move(doc)};
    p.is_input = false;
    outputs_.push_back(std::move(p));
    return Output<T>{static_cast<int>(outputs_.size()) - 1};
  }

  /// An output whose type is named at declare time, by a parameter (a ROS 2 subscriber's
  /// `type`): `type` is a registered message type name; the node sends packets of that type
  /// (Context::forward with packets made by the MessageRegistry's codecs).
  Output<Any> output_of_type(std::string name, std::string type, std::string doc) {
    check_new_port(outputs_, name, "output");
    PortSpec p{std::move(name), std::move(type), std::move(doc)};
    p.is_input = false;
    outputs_.push_back(std::move(p));
    return Output<Any>{static_cast<int>(outputs_.size()) - 1};
  }

  /// A check of the types that reach the inputs, run once the graph's edges are known (a
  /// node that takes Any but can only handle some types: a ROS 2 publisher takes the types
  /// with a ROS 2 form). `check` gets each input's type ("" when unconnected) and returns ""
  /// or what is wrong, which becomes a graph error at the node ("node 'x': ...").
  using InputTypesCheck = std::function<std::string(const std::vector<std::string>& types)>;
  void check_input_types(InputTypesCheck check) { input_check_ = std::move(check); }
  const InputTypesCheck& input_types_check() const { return input_check_; }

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
  ParamDecl param(std::string name, std::vector<std::string> def, std::string doc);

  /// A parameter bound to a member: `s.param("kp", &kp_, 1.5, "P gain").range(0, 10)`.
  /// The field holds the default at once, and the checked value before start(); a dynamic()
  /// parameter's field is rewritten between two process() calls when it changes.
  template <class T, class D>
  ParamDecl param(std::string name, T* field, const D& def, std::string doc) {
    constexpr ParamType type = detail::param_type_of<T>();
    ParamValue dv = detail::param_default<T>(def);
    *field = detail::param_as<T>(dv);
    ParamDecl d = add_param(std::move(name), type, std::move(dv), std::move(doc));
    params_.back().bind = [field](const ParamValue& v) { *field = detail::param_as<T>(v); };
    return d;
  }

  ParamDecl param(std::string name, std::vector<double>* field, std::vector<double> def,
                  std::string doc);
  ParamDecl param(std::string name, std::vector<std::string>* field,
                  std::vector<std::string> def, std::string doc);

  /// What the graph file sets for parameter `name`, read during declare(), before parameters
  /// are checked: `def` when it is not set (or not readable as T; the check reports that).
  /// T is bool, int, int64_t, double, std::string or std::vector<std::string> (a list, or a
  /// plain string read as a comma-separated list).
  template <class T>
  T config(const std::string& name, T def) const;
  /// The raw configured value, or null.
  const ConfigValue* configured(const std::string& name) const;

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
  bool wants_own_thread() const { return own_thread_; }
  /// Runtime side: the configuration is only read during declare().
  void clear_config() { configured_ = nullptr; }

 private:
  ParamDecl add_param(std::string name, ParamType type, ParamValue def, std::string doc);
  static void check_new_port(const std::deque<PortSpec>& ports, const std::string& name,
                             const char* kind);

  const std::map<std::string, ConfigValue>* configured_ = nullptr;

  std::string doc_;
  // deques: declarations hand out pointers that must stay valid while more are added.
  std::deque<PortSpec> inputs_, outputs_;
  std::deque<ParamSpec> params_;
  SyncPolicy sync_ = SyncPolicy::Exact;
  int64_t tolerance_ns_ = 0;
  bool own_thread_ = false;
  InputTypesCheck input_check_;
};

template <>
bool Spec::config<bool>(const std::string& name, bool def) const;
template <>
int64_t Spec::config<int64_t>(const std::string& name, int64_t def) const;
template <>
int Spec::config<int>(const std::string& name, int def) const;
template <>
double Spec::config<double>(const std::string& name, double def) const;
template <>
std::string Spec::config<std::string>(const std::string& name, std::string def) const;
template <>
std::vector<std::string> Spec::config<std::vector<std::string>>(
    const std::string& name, std::vector<std::string> def) const;

}  // namespace tether

// Typed node parameters: declared with defaults, ranges, choices and docs; read by name.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "tether/config_value.hpp"

namespace tether {

/// StringList: a YAML list of strings (`[/camera, /person]`); a plain string is read as a
/// comma-separated list, the form such parameters had before lists (`"/camera,/person"`).
enum class ParamType { Bool, Int, Double, String, DoubleList, StringList };
const char* to_string(ParamType t);

using ParamValue = std::variant<bool, int64_t, double, std::string, std::vector<double>,
                                std::vector<std::string>>;
std::string format_param(const ParamValue& v);

/// What a node declares about one parameter.
struct ParamSpec {
  std::string name;
  ParamType type = ParamType::Double;
  ParamValue default_value;
  std::optional<double> min, max;    ///< inclusive range (numbers; list elements)
  std::vector<std::string> choices;  ///< allowed strings, when not empty
  std::string doc;
  bool required = false;  ///< no usable default: the graph must set it
  bool dynamic = false;   ///< may change while the graph runs (between two process() calls)
  size_t min_size = 0, max_size = SIZE_MAX;  ///< lists: allowed number of elements

  /// Bound field: writes a (checked) value into the node's member; set by Spec::param(name, &f..).
  std::function<void(const ParamValue&)> bind;
  /// Called after a run-time change has been written (the node recomputes what depends on it).
  std::function<void()> on_change;

  /// Empty when `v` is acceptable, else what is wrong with it.
  std::string check(const ParamValue& v) const;
  /// Types `v` as this parameter (ints widen to doubles) and checks it. Empty on success, else
  /// the text a graph file would get after "parameter 'NAME' " (e.g. "expects double, got 'x'").
  std::string parse(const ConfigValue& v, ParamValue& out) const;
};

/// Fluent refinement of a declared parameter: `spec.param("gain", 0.5, "P gain").range(0, 10)`.
class ParamDecl {
 public:
  explicit ParamDecl(ParamSpec* s) : s_(s) {}
  ParamDecl& range(double lo, double hi) { s_->min = lo; s_->max = hi; return *this; }
  ParamDecl& min(double lo) { s_->min = lo; return *this; }
  ParamDecl& max(double hi) { s_->max = hi; return *this; }
  ParamDecl& choices(std::vector<std::string> c) { s_->choices = std::move(c); return *this; }
  ParamDecl& required() { s_->required = true; return *this; }
  /// May be changed while the graph runs (`Runtime::set_param`, the live view); the new value
  /// is written between two process() calls, never during one.
  ParamDecl& dynamic() { s_->dynamic = true; return *this; }
  /// Run-time changes call `f` after the bound field holds the new value (implies dynamic()).
  ParamDecl& on_change(std::function<void()> f) {
    s_->dynamic = true;
    s_->on_change = std::move(f);
    return *this;
  }
  /// Lists: exactly `n` elements, or from `lo` to `hi`.
  ParamDecl& size(size_t n) { s_->min_size = s_->max_size = n; return *this; }
  ParamDecl& size(size_t lo, size_t hi) { s_->min_size = lo; s_->max_size = hi; return *this; }

 private:
  ParamSpec* s_;
};

/// The values a node runs with: defaults overlaid by the graph file and --set.
class Params {
 public:
  void set(const std::string& name, ParamValue v) { values_[name] = std::move(v); }
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  const ParamValue& raw(const std::string& name) const;

  /// Typed read; ints widen to double. Throws std::out_of_range for an undeclared name.
  template <class T>
  T get(const std::string& name) const;

  const std::map<std::string, ParamValue>& all() const { return values_; }

 private:
  std::map<std::string, ParamValue> values_;
};

template <>
bool Params::get<bool>(const std::string& name) const;
template <>
int64_t Params::get<int64_t>(const std::string& name) const;
template <>
int Params::get<int>(const std::string& name) const;
template <>
double Params::get<double>(const std::string& name) const;
template <>
std::string Params::get<std::string>(const std::string& name) const;
template <>
std::vector<double> Params::get<std::vector<double>>(const std::string& name) const;
template <>
std::vector<std::string> Params::get<std::vector<std::string>>(const std::string& name) const;

}  // namespace tether

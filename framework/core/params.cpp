#include "tether/params.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace tether {

const char* to_string(ParamType t) {
  switch (t) {
    case ParamType::Bool: return "bool";
    case ParamType::Int: return "int";
    case ParamType::Double: return "double";
    case ParamType::String: return "string";
    case ParamType::DoubleList: return "list of numbers";
  }
  return "?";
}

std::string format_param(const ParamValue& v) {
  std::ostringstream s;
  s.precision(10);
  if (auto* b = std::get_if<bool>(&v)) s << (*b ? "true" : "false");
  else if (auto* i = std::get_if<int64_t>(&v)) s << *i;
  else if (auto* d = std::get_if<double>(&v)) s << *d;
  else if (auto* str = std::get_if<std::string>(&v)) s << '"' << *str << '"';
  else if (auto* l = std::get_if<std::vector<double>>(&v)) {
    s << '[';
    for (size_t k = 0; k < l->size(); ++k) s << (k ? ", " : "") << (*l)[k];
    s << ']';
  }
  return s.str();
}

std::string ParamSpec::check(const ParamValue& v) const {
  auto out_of_range = [&](double x) -> std::string {
    if ((min && x < *min) || (max && x > *max)) {
      std::ostringstream s;
      s.precision(10);
      s << "value " << x << " is out of range";
      if (min && max) s << " [" << *min << ", " << *max << "]";
      else if (min) s << " (minimum " << *min << ")";
      else s << " (maximum " << *max << ")";
      return s.str();
    }
    return "";
  };
  switch (type) {
    case ParamType::Int:
      return out_of_range(static_cast<double>(std::get<int64_t>(v)));
    case ParamType::Double: {
      double x = std::get<double>(v);
      if (!std::isfinite(x)) return "value is not a finite number";
      return out_of_range(x);
    }
    case ParamType::DoubleList:
      for (double x : std::get<std::vector<double>>(v)) {
        auto e = out_of_range(x);
        if (!e.empty()) return "element " + e;
      }
      return "";
    case ParamType::String:
      if (!choices.empty()) {
        const auto& s = std::get<std::string>(v);
        for (const auto& c : choices)
          if (c == s) return "";
        std::string list;
        for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
        return "'" + s + "' is not one of: " + list;
      }
      return "";
    case ParamType::Bool:
      return "";
  }
  return "";
}

const ParamValue& Params::raw(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) throw std::out_of_range("no parameter named '" + name + "'");
  return it->second;
}

template <>
bool Params::get<bool>(const std::string& name) const {
  return std::get<bool>(raw(name));
}
template <>
int64_t Params::get<int64_t>(const std::string& name) const {
  return std::get<int64_t>(raw(name));
}
template <>
int Params::get<int>(const std::string& name) const {
  return static_cast<int>(std::get<int64_t>(raw(name)));
}
template <>
double Params::get<double>(const std::string& name) const {
  const auto& v = raw(name);
  if (auto* i = std::get_if<int64_t>(&v)) return static_cast<double>(*i);
  return std::get<double>(v);
}
template <>
std::string Params::get<std::string>(const std::string& name) const {
  return std::get<std::string>(raw(name));
}
template <>
std::vector<double> Params::get<std::vector<double>>(const std::string& name) const {
  return std::get<std::vector<double>>(raw(name));
}

}  // namespace tether

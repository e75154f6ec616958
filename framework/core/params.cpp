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
    case ParamType::DoubleList: {
      const auto& list = std::get<std::vector<double>>(v);
      if (list.size() < min_size || list.size() > max_size) {
        std::string want = min_size == max_size ? "exactly " + std::to_string(min_size)
                           : max_size == SIZE_MAX ? "at least " + std::to_string(min_size)
                           : "from " + std::to_string(min_size) + " to " + std::to_string(max_size);
        return "has " + std::to_string(list.size()) + " element" + (list.size() == 1 ? "" : "s") +
               ", expects " + want;
      }
      for (size_t k = 0; k < list.size(); ++k) {
        if (!std::isfinite(list[k]))
          return "element " + std::to_string(k + 1) + " is not a finite number";
        auto e = out_of_range(list[k]);
        if (!e.empty()) return "element " + std::to_string(k + 1) + ": " + e;
      }
      return "";
    }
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

std::string ParamSpec::parse(const ConfigValue& v, ParamValue& out) const {
  const std::string expect = std::string("expects ") + to_string(type);
  switch (type) {
    case ParamType::Bool: {
      bool b;
      if (!v.to_bool(b)) return expect + " (true or false), got " + v.describe();
      out = b;
      break;
    }
    case ParamType::Int: {
      int64_t i;
      if (!v.to_int(i)) return expect + " (a whole number), got " + v.describe();
      out = i;
      break;
    }
    case ParamType::Double: {
      double d;
      if (!v.to_double(d)) return expect + " (a number), got " + v.describe();
      out = d;
      break;
    }
    case ParamType::String:
      if (!v.is_scalar()) return expect + ", got " + v.describe();
      out = v.text();
      break;
    case ParamType::DoubleList: {
      if (!v.is_list()) return expect + " such as [1, 2.5], got " + v.describe();
      std::vector<double> list;
      for (size_t k = 0; k < v.items().size(); ++k) {
        const ConfigValue& e = v.items()[k];
        double d;
        if (!e.to_double(d))
          return expect + "; element " + std::to_string(k + 1) + " (" + e.describe() +
                 ") is not a number";
        list.push_back(d);
      }
      out = std::move(list);
      break;
    }
  }
  return check(out);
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

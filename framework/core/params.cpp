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
    case ParamType::StringList: return "list of strings";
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
  } else if (auto* sl = std::get_if<std::vector<std::string>>(&v)) {
    s << '[';
    for (size_t k = 0; k < sl->size(); ++k) s << (k ? ", " : "") << (*sl)[k];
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
    case ParamType::StringList: {
      const auto& list = std::get<std::vector<std::string>>(v);
      if (list.size() < min_size || list.size() > max_size) {
        std::string want = min_size == max_size ? "exactly " + std::to_string(min_size)
                           : max_size == SIZE_MAX ? "at least " + std::to_string(min_size)
                           : "from " + std::to_string(min_size) + " to " + std::to_string(max_size);
        return "has " + std::to_string(list.size()) + " element" + (list.size() == 1 ? "" : "s") +
               ", expects " + want;
      }
      if (!choices.empty())
        for (size_t k = 0; k < list.size(); ++k) {
          bool ok = false;
          for (const auto& c : choices) ok = ok || c == list[k];
          if (!ok) {
            std::string names;
            for (const auto& c : choices) names += (names.empty() ? "" : ", ") + c;
            return "element " + std::to_string(k + 1) + ": '" + list[k] + "' is not one of: " +
                   names;
          }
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
    case ParamType::StringList: {
      std::vector<std::string> list;
      if (v.is_scalar()) {
        // The older form of list parameters: "a,b,c" (blanks around each entry trimmed).
        const std::string& t = v.text();
        if (t.find_first_not_of(" \t") != std::string::npos) {
          size_t from = 0;
          while (true) {
            const size_t comma = t.find(',', from);
            std::string item = t.substr(from, comma == std::string::npos ? comma : comma - from);
            const auto b = item.find_first_not_of(" \t");
            const auto e = item.find_last_not_of(" \t");
            list.push_back(b == std::string::npos ? "" : item.substr(b, e - b + 1));
            if (comma == std::string::npos) break;
            from = comma + 1;
          }
        }
      } else if (v.is_list()) {
        for (size_t k = 0; k < v.items().size(); ++k) {
          const ConfigValue& e = v.items()[k];
          if (!e.is_scalar())
            return expect + "; element " + std::to_string(k + 1) + " (" + e.describe() +
                   ") is not a string";
          list.push_back(e.text());
        }
      } else if (!v.is_null()) {
        return expect + " such as [/camera, /person], got " + v.describe();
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

namespace tether {
template <>
std::vector<std::string> Params::get<std::vector<std::string>>(const std::string& name) const {
  return std::get<std::vector<std::string>>(raw(name));
}
}  // namespace tether

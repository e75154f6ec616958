#include "tether/spec.hpp"

#include <stdexcept>

namespace tether {

ParamDecl Spec::add_param(std::string name, ParamType type, ParamValue def, std::string doc) {
  if (find_param(name))
    throw std::invalid_argument("parameter '" + name + "' is declared twice; give each "
                                "parameter its own name");
  params_.push_back(ParamSpec{std::move(name), type, std::move(def), {}, {}, {}, std::move(doc)});
  return ParamDecl(&params_.back());
}

ParamDecl Spec::param(std::string name, bool def, std::string doc) {
  return add_param(std::move(name), ParamType::Bool, def, std::move(doc));
}
ParamDecl Spec::param(std::string name, int def, std::string doc) {
  return add_param(std::move(name), ParamType::Int, static_cast<int64_t>(def), std::move(doc));
}
ParamDecl Spec::param(std::string name, int64_t def, std::string doc) {
  return add_param(std::move(name), ParamType::Int, def, std::move(doc));
}
ParamDecl Spec::param(std::string name, double def, std::string doc) {
  return add_param(std::move(name), ParamType::Double, def, std::move(doc));
}
ParamDecl Spec::param(std::string name, const char* def, std::string doc) {
  return add_param(std::move(name), ParamType::String, std::string(def), std::move(doc));
}
ParamDecl Spec::param(std::string name, std::string def, std::string doc) {
  return add_param(std::move(name), ParamType::String, std::move(def), std::move(doc));
}
ParamDecl Spec::param(std::string name, std::vector<double> def, std::string doc) {
  return add_param(std::move(name), ParamType::DoubleList, std::move(def), std::move(doc));
}

ParamDecl Spec::param(std::string name, std::vector<std::string> def, std::string doc) {
  return add_param(std::move(name), ParamType::StringList, std::move(def), std::move(doc));
}

ParamDecl Spec::param(std::string name, std::vector<std::string>* field,
                      std::vector<std::string> def, std::string doc) {
  return param<std::vector<std::string>, std::vector<std::string>>(std::move(name), field, def,
                                                                   std::move(doc));
}

ParamDecl Spec::param(std::string name, std::vector<double>* field, std::vector<double> def,
                      std::string doc) {
  return param<std::vector<double>, std::vector<double>>(std::move(name), field, def,
                                                         std::move(doc));
}

void Spec::check_new_port(const std::deque<PortSpec>& ports, const std::string& name,
                          const char* kind) {
  for (const auto& p : ports)
    if (p.name == name)
      throw std::invalid_argument(std::string(kind) + " '" + name + "' is declared twice; " +
                                  "give each " + kind + " its own name");
}

const ConfigValue* Spec::configured(const std::string& name) const {
  if (!configured_) return nullptr;
  auto it = configured_->find(name);
  return it == configured_->end() ? nullptr : &it->second;
}

template <>
bool Spec::config<bool>(const std::string& name, bool def) const {
  const ConfigValue* v = configured(name);
  bool b;
  return v && v->to_bool(b) ? b : def;
}
template <>
int64_t Spec::config<int64_t>(const std::string& name, int64_t def) const {
  const ConfigValue* v = configured(name);
  int64_t i;
  return v && v->to_int(i) ? i : def;
}
template <>
int Spec::config<int>(const std::string& name, int def) const {
  return static_cast<int>(config<int64_t>(name, def));
}
template <>
double Spec::config<double>(const std::string& name, double def) const {
  const ConfigValue* v = configured(name);
  double d;
  return v && v->to_double(d) ? d : def;
}
template <>
std::string Spec::config<std::string>(const std::string& name, std::string def) const {
  const ConfigValue* v = configured(name);
  return v && v->is_scalar() ? v->text() : def;
}

template <>
std::vector<std::string> Spec::config<std::vector<std::string>>(
    const std::string& name, std::vector<std::string> def) const {
  const ConfigValue* v = configured(name);
  if (!v) return def;
  ParamSpec list{name, ParamType::StringList};
  ParamValue out;
  if (!list.parse(*v, out).empty()) return def;
  return std::get<std::vector<std::string>>(out);
}

const ParamSpec* Spec::find_param(const std::string& name) const {
  for (const auto& p : params_)
    if (p.name == name) return &p;
  return nullptr;
}

int Spec::find_input(const std::string& name) const {
  for (size_t i = 0; i < inputs_.size(); ++i)
    if (inputs_[i].name == name) return static_cast<int>(i);
  return -1;
}

int Spec::find_output(const std::string& name) const {
  for (size_t i = 0; i < outputs_.size(); ++i)
    if (outputs_[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace tether

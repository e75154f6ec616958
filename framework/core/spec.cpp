#include "tether/spec.hpp"

namespace tether {

ParamDecl Spec::add_param(std::string name, ParamType type, ParamValue def, std::string doc) {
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

#include "tether/json_schemas.hpp"

#include <map>
#include <stdexcept>

namespace tether::msgs {

const std::map<std::string, std::string>& embedded_schemas();  // generated

const std::string& schema_text(const std::string& name) {
  auto it = embedded_schemas().find(name);
  if (it == embedded_schemas().end())
    throw std::out_of_range("no embedded JSON schema named '" + name + "'");
  return it->second;
}

std::vector<std::string> schema_names() {
  std::vector<std::string> names;
  for (const auto& [name, text] : embedded_schemas()) names.push_back(name);
  return names;
}

}  // namespace tether::msgs

// PluginRegistry: finds plugin shared objects, loads them with dlopen and creates nodes.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tether/node.hpp"

extern "C" struct tether_plugin_record;

namespace tether {

struct PluginInfo {
  std::string name;
  std::string file;  ///< shared object it came from ("(built-in)" when linked in)
  std::string source_file;
  void* (*create)() = nullptr;
};

struct LoadError {
  std::string file;
  std::string message;
};

class PluginRegistry {
 public:
  static PluginRegistry& global();

  /// Directories searched by default: $TETHER_PLUGIN_PATH (':'-separated), then the
  /// `tether/` folder beside libtether (build tree and install tree alike).
  static std::vector<std::string> default_search_path();

  /// Loads every lib*.so in the default search path once; later calls do nothing.
  void load_default();
  void load_directory(const std::string& dir);
  /// Loads one shared object; false (and an entry in errors()) when it fails or is refused.
  bool load_file(const std::string& path);

  const PluginInfo* find(const std::string& name) const;
  std::vector<std::string> names() const;
  std::unique_ptr<Node> create(const std::string& name) const;
  const std::vector<LoadError>& errors() const { return errors_; }

  // Called by TETHER_PLUGIN through tether_register_plugin.
  void add(const ::tether_plugin_record* record);

 private:
  std::vector<PluginInfo> plugins_;
  std::vector<LoadError> errors_;
  std::vector<std::string> loaded_files_;
  std::string loading_file_ = "(built-in)";
  bool defaults_loaded_ = false;
};

}  // namespace tether

#include <dirent.h>
#include <dlfcn.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>

#include "tether/plugin.hpp"
#include "tether/registry.hpp"

namespace tether {

PluginRegistry& PluginRegistry::global() {
  static PluginRegistry registry;
  return registry;
}

void PluginRegistry::add(const tether_plugin_record* r) {
  // The ABI field is read before anything else of a record built by another tether.
  if (r->abi_version != TETHER_ABI_VERSION) {
    std::ostringstream s;
    s << "plugin '" << (r->abi_version >= 1 ? r->name : "?") << "' was built against tether ABI "
      << "version " << r->abi_version << ", but this tether has ABI version "
      << TETHER_ABI_VERSION << " (tether " << TETHER_VERSION
      << "); rebuild the plugin against this tether's headers";
    errors_.push_back({loading_file_, s.str()});
    return;
  }
  for (const auto& p : plugins_) {
    if (p.name == r->name) {
      spdlog::debug("plugin '{}' from {} ignored: already loaded from {}", r->name,
                    loading_file_, p.file);
      return;
    }
  }
  plugins_.push_back({r->name, loading_file_, r->source_file, r->create});
}

static std::string directory_of_libtether() {
  Dl_info info;
  if (dladdr(reinterpret_cast<void*>(&tether_register_plugin), &info) && info.dli_fname) {
    std::string path = info.dli_fname;
    auto slash = path.rfind('/');
    return slash == std::string::npos ? "." : path.substr(0, slash);
  }
  return ".";
}

std::vector<std::string> PluginRegistry::default_search_path() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("TETHER_PLUGIN_PATH")) {
    std::stringstream s(env);
    std::string item;
    while (std::getline(s, item, ':'))
      if (!item.empty()) dirs.push_back(item);
  }
  dirs.push_back(directory_of_libtether() + "/tether");
  return dirs;
}

void PluginRegistry::load_default() {
  if (defaults_loaded_) return;
  defaults_loaded_ = true;
  for (const auto& dir : default_search_path()) load_directory(dir);
}

void PluginRegistry::load_directory(const std::string& dir) {
  DIR* d = opendir(dir.c_str());
  if (!d) {
    spdlog::debug("plugin directory {} not readable", dir);
    return;
  }
  std::vector<std::string> files;
  while (dirent* e = readdir(d)) {
    std::string name = e->d_name;
    if (name.size() > 3 && name.compare(name.size() - 3, 3, ".so") == 0) files.push_back(name);
  }
  closedir(d);
  std::sort(files.begin(), files.end());  // deterministic order, whatever the file system
  for (const auto& f : files) load_file(dir + "/" + f);
}

bool PluginRegistry::load_file(const std::string& path) {
  char resolved[4096];
  std::string canonical = realpath(path.c_str(), resolved) ? resolved : path;
  auto base = canonical.substr(canonical.rfind('/') + 1);
  for (const auto& f : loaded_files_) {
    if (f == canonical || f.substr(f.rfind('/') + 1) == base) return true;  // earlier dir wins
  }
  size_t errors_before = errors_.size(), plugins_before = plugins_.size();
  loading_file_ = canonical;
  void* handle = dlopen(canonical.c_str(), RTLD_NOW | RTLD_LOCAL);
  loading_file_ = "(built-in)";
  if (!handle) {
    const char* e = dlerror();
    errors_.push_back({canonical, std::string("cannot load plugin library: ") +
                                      (e ? e : "unknown dlopen error")});
    return false;
  }
  loaded_files_.push_back(canonical);
  if (errors_.size() != errors_before) return false;
  if (plugins_.size() == plugins_before)
    spdlog::debug("{} registers no plugin (no TETHER_PLUGIN line)", canonical);
  return true;
}

const PluginInfo* PluginRegistry::find(const std::string& name) const {
  for (const auto& p : plugins_)
    if (p.name == name) return &p;
  return nullptr;
}

std::vector<std::string> PluginRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& p : plugins_) out.push_back(p.name);
  std::sort(out.begin(), out.end());
  return out;
}

std::unique_ptr<Node> PluginRegistry::create(const std::string& name) const {
  const PluginInfo* p = find(name);
  if (!p) return nullptr;
  return std::unique_ptr<Node>(static_cast<Node*>(p->create()));
}

}  // namespace tether

extern "C" void tether_register_plugin(const tether_plugin_record* record) {
  tether::PluginRegistry::global().add(record);
}

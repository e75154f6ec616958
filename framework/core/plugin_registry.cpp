#include <cxxabi.h>
#include <dirent.h>
#include <dlfcn.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <climits>
#include <cstdlib>
#include <memory>
#include <sstream>

#include "tether/message_registry.hpp"
#include "tether/plugin.hpp"
#include "tether/registry.hpp"

namespace tether {

namespace {

std::string canonical_path(const std::string& path) {
  char resolved[PATH_MAX];
  return realpath(path.c_str(), resolved) ? std::string(resolved) : path;
}

std::string directory_part(const std::string& path) {
  auto slash = path.rfind('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

std::string file_part(const std::string& path) { return path.substr(path.rfind('/') + 1); }

std::string directory_of_libtether() {
  Dl_info info;
  if (dladdr(reinterpret_cast<void*>(&tether_register_plugin), &info) && info.dli_fname)
    return directory_part(info.dli_fname);
  return ".";
}

std::vector<std::string> plugin_path_dirs() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("TETHER_PLUGIN_PATH")) {
    std::stringstream s(env);
    std::string item;
    while (std::getline(s, item, ':'))
      if (!item.empty()) dirs.push_back(item);
  }
  return dirs;
}

// Where a loaded file was found. Only a TETHER_PLUGIN_PATH file may shadow one of tether's own
// plugins (the `tether/` folder beside libtether); any other clash of names is an error.
enum class Origin { PluginPath, TetherFolder, Other };

Origin origin_of(const std::string& file) {
  if (file.find('/') == std::string::npos) return Origin::Other;  // "(built-in)"
  std::string dir = canonical_path(directory_part(file));
  if (dir == canonical_path(directory_of_libtether() + "/tether")) return Origin::TetherFolder;
  for (const auto& d : plugin_path_dirs())
    if (canonical_path(d) == dir) return Origin::PluginPath;
  return Origin::Other;
}

bool shadows(Origin first, Origin second) {
  return first == Origin::PluginPath && second == Origin::TetherFolder;
}

// dlerror's "undefined symbol: _ZN..." with the C++ name beside the mangled one.
std::string explain_dlerror(const std::string& e) {
  static const std::string key = "undefined symbol: ";
  auto at = e.find(key);
  if (at == std::string::npos) return e;
  auto begin = at + key.size();
  auto end = e.find_first_of(", \t\n", begin);
  std::string mangled = e.substr(begin, end == std::string::npos ? end : end - begin);
  int status = 0;
  std::unique_ptr<char, void (*)(void*)> name(
      abi::__cxa_demangle(mangled.c_str(), nullptr, nullptr, &status), std::free);
  if (status != 0 || !name) return e;
  return e + " (demangled: " + name.get() + ")";
}

}  // namespace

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
  PluginInfo info{r->name, loading_file_, r->source_file, r->create};
  for (auto& p : plugins_) {
    if (p.name != info.name) continue;
    Origin was = origin_of(p.file), now = origin_of(info.file);
    if (shadows(was, now) || shadows(now, was)) {
      // The TETHER_PLUGIN_PATH one wins, whichever was loaded first.
      const PluginInfo& kept = shadows(was, now) ? p : info;
      const PluginInfo& hidden = shadows(was, now) ? info : p;
      spdlog::warn("plugin '{}' of {} is shadowed by the one of {} (found through "
                   "TETHER_PLUGIN_PATH)", info.name, hidden.file, kept.file);
      if (&kept == &info) p = info;
      return;
    }
    std::string where = p.file == info.file
                            ? fmt::format("twice by {}", p.file)
                            : fmt::format("by both {} and {}", p.file, info.file);
    errors_.push_back(
        {info.file, fmt::format("plugin '{}' is registered {}; the first is used. Two plugins "
                                "cannot share a name: rename one (TETHER_PLUGIN(Class, "
                                "\"name\")) or remove one of the files",
                                info.name, where)});
    return;
  }
  plugins_.push_back(std::move(info));
}

std::vector<std::string> PluginRegistry::default_search_path() {
  std::vector<std::string> dirs = plugin_path_dirs();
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
  std::string canonical = canonical_path(path);
  auto base = file_part(canonical);
  for (const auto& f : loaded_files_) {
    if (f == canonical) return true;  // the same file through another path
    if (file_part(f) == base) {       // earlier dir wins, and says so
      spdlog::warn("{} not loaded: it is shadowed by {}, of the same name, found first{}",
                   canonical, f,
                   origin_of(f) == Origin::PluginPath ? " through TETHER_PLUGIN_PATH" : "");
      return true;
    }
  }
  // Conflicts from before this load (built-in types, register_framework_messages) are not
  // this file's.
  for (std::string& e : MessageRegistry::global().take_errors())
    errors_.push_back({"(built-in)", std::move(e)});
  size_t errors_before = errors_.size(), plugins_before = plugins_.size();
  loading_file_ = canonical;
  MessageRegistry::global().set_loading_file(canonical);
  void* handle = dlopen(canonical.c_str(), RTLD_NOW | RTLD_LOCAL);
  loading_file_ = "(built-in)";
  MessageRegistry::global().set_loading_file("(built-in)");
  // A message type registered under a name another file holds with another layout.
  for (std::string& e : MessageRegistry::global().take_errors())
    errors_.push_back({canonical, std::move(e)});
  if (!handle) {
    const char* e = dlerror();
    errors_.push_back({canonical, "cannot load plugin library: " +
                                      explain_dlerror(e ? e : "unknown dlopen error")});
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

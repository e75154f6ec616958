// Checks made before a sink writes: the folder exists (it is created when missing) and the
// file can be created, so a bad path fails at start with a clear message, not after a run.
#pragma once

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace tether::sinks {

/// Creates the parent folder if needed; throws std::runtime_error naming the path and the
/// fix when `path` cannot be written.
inline void check_writable(const std::string& path, const std::string& what) {
  namespace fs = std::filesystem;
  if (path.empty()) throw std::runtime_error(what + ": param 'path' is empty; set a file name");
  const fs::path p(path);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir))
      throw std::runtime_error(what + " '" + path + "': folder '" + dir.string() +
                               "' does not exist and cannot be created (" + ec.message() +
                               "); choose another path");
  }
  if (fs::is_directory(p, ec))
    throw std::runtime_error(what + " '" + path + "' is a folder; give a file name");
  const bool existed = fs::exists(p, ec);
  {
    std::ofstream probe(path, std::ios::app);
    if (!probe)
      throw std::runtime_error(what + " '" + path + "' cannot be written (permissions?)");
  }
  if (!existed) fs::remove(p, ec);
}

}  // namespace tether::sinks

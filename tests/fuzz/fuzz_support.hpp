// Helpers for the fuzz targets: a scratch folder per process for parsers that take a path.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace tether_fuzz {

namespace fs = std::filesystem;

/// This process's scratch folder, on tmpfs when there is one (inputs are rewritten thousands of
/// times a second); removed when the process exits normally.
inline const fs::path& scratch_dir() {
  struct Dir {
    fs::path path;
    Dir() {
      std::error_code ec;
      const char* tmp = std::getenv("TMPDIR");
      fs::path base = fs::is_directory("/dev/shm", ec) ? fs::path("/dev/shm")
                      : tmp && *tmp                     ? fs::path(tmp)
                                                        : fs::temp_directory_path();
      path = base / ("tether-fuzz-" + std::to_string(::getpid()));
      fs::create_directories(path);
    }
    ~Dir() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return dir.path;
}

/// Writes `data` to `path` whole (truncating) and returns the path as a string.
inline std::string write_file(const fs::path& path, const uint8_t* data, size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  return path.string();
}

/// The input as the file `name` in the scratch folder.
inline std::string scratch_file(const std::string& name, const uint8_t* data, size_t size) {
  return write_file(scratch_dir() / name, data, size);
}

}  // namespace tether_fuzz

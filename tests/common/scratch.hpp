// Scratch files for tests. CTest runs every test case as its own process, several at once
// (and CI may run two checkouts side by side), so each process gets its own folder: in tmpfs
// where there is one, removed when the test program ends.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace tether_test {

inline std::filesystem::path scratch_dir() {
  namespace fs = std::filesystem;
  static const fs::path dir = [] {
    const fs::path base =
        fs::is_directory("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
    fs::path d = base / ("tether_test_" + std::to_string(::getpid()));
    fs::create_directories(d);
    struct Cleanup : ::testing::Environment {
      explicit Cleanup(fs::path p) : p_(std::move(p)) {}
      void TearDown() override {
        std::error_code ec;
        fs::remove_all(p_, ec);
      }
      fs::path p_;
    };
    ::testing::AddGlobalTestEnvironment(new Cleanup(d));  // gtest owns it
    return d;
  }();
  return dir;
}

// A path inside this process's scratch folder (not created).
inline std::string scratch_path(const std::string& name) { return (scratch_dir() / name).string(); }

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

inline void spit(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace tether_test

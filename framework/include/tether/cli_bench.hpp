// Pieces every `tether bench ...` subcommand uses (header-only, needs CLI11 like any command):
// the shared `bench` group, the median its summary lines report, and the default data folder.
#pragma once

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace tether::cli {

/// The `bench` subcommand, made by whichever bench command registers first.
inline CLI::App* bench_group(CLI::App& app) {
  try {
    return app.get_subcommand("bench");
  } catch (const CLI::OptionNotFound&) {
    CLI::App* bench = app.add_subcommand("bench", "benchmarks (medians, JSON summary last)");
    bench->require_subcommand(1);
    return bench;
  }
}

/// Median (mean of the middle two for an even count); NaN when empty.
inline double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// `relative` under $TETHER_SHARED_DATA, else under source_dir/../shared/data.
inline std::string shared_data_path(const std::string& source_dir, const std::string& relative) {
  const char* env = std::getenv("TETHER_SHARED_DATA");
  const std::filesystem::path data = env ? std::filesystem::path(env)
                                         : std::filesystem::path(source_dir) / ".." / "shared" / "data";
  return (data / relative).lexically_normal().string();
}

}  // namespace tether::cli

// Skin colours for the people's faces: drawn (seeded) from a labelled skin-pixel file
// (../shared/data/skin/Skin_NonSkin.txt: tab-separated B G R label, 1 = skin), or a built-in
// tone when no file is given, so that a simulation needs nothing outside the repository.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace tether::sim {

using Bgr = std::array<float, 3>;

class SkinPalette {
 public:
  static SkinPalette builtin();
  /// All skin samples of the file; errors name the file and line.
  static SkinPalette from_file(const std::string& path);
  /// A face's colours: one tone drawn with `seed`, and the samples of the file nearest it (a
  /// face of one person has one skin tone, with its shades).
  std::vector<Bgr> face(uint64_t seed, size_t n = 8) const;
  size_t size() const { return samples_.size(); }

 private:
  std::vector<Bgr> samples_;
};

}  // namespace tether::sim

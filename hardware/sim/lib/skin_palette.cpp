#include "skin_palette.hpp"

#include <algorithm>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

namespace tether::sim {

SkinPalette SkinPalette::builtin() {
  SkinPalette p;
  // A light-brown tone and its shades (B G R), as in the synthetic_person source.
  p.samples_ = {{105, 140, 205}, {98, 132, 198}, {112, 148, 212}, {92, 125, 190},
                {108, 145, 202}, {101, 136, 208}, {95, 130, 195}, {115, 150, 215}};
  return p;
}

SkinPalette SkinPalette::from_file(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error("cannot read skin file '" + path +
                             "' (tab-separated B G R label lines, label 1 = skin, e.g. "
                             "../shared/data/skin/Skin_NonSkin.txt); leave skin_file empty for "
                             "the built-in tone");
  SkinPalette p;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty() || line == "\r") continue;
    std::istringstream s(line);
    double b, g, r, label;
    if (!(s >> b >> g >> r >> label) || b < 0 || b > 255 || g < 0 || g > 255 || r < 0 ||
        r > 255)
      throw std::runtime_error(path + ":" + std::to_string(n) +
                               ": expected 'B G R label' with B, G, R in 0-255, got '" + line + "'");
    if (label == 1)
      p.samples_.push_back({static_cast<float>(b), static_cast<float>(g), static_cast<float>(r)});
  }
  if (p.samples_.empty()) throw std::runtime_error(path + ": no skin samples (label 1)");
  return p;
}

std::vector<Bgr> SkinPalette::face(uint64_t seed, size_t n) const {
  std::mt19937_64 rng(seed);
  const Bgr tone = samples_[std::uniform_int_distribution<size_t>(0, samples_.size() - 1)(rng)];
  // The n nearest of up to 4000 samples drawn (seeded), the tone first.
  std::vector<std::pair<float, Bgr>> near;
  const size_t m = std::min<size_t>(4000, samples_.size());
  for (size_t i = 0; i < m; ++i) {
    const Bgr& s = samples_[m == samples_.size() ? i
                                                 : std::uniform_int_distribution<size_t>(
                                                       0, samples_.size() - 1)(rng)];
    float d = 0;
    for (int c = 0; c < 3; ++c) d += (s[c] - tone[c]) * (s[c] - tone[c]);
    near.push_back({d, s});
  }
  std::stable_sort(near.begin(), near.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Bgr> out{tone};
  for (size_t i = 0; i < near.size() && out.size() < n; ++i) out.push_back(near[i].second);
  while (out.size() < n) out.push_back(tone);
  return out;
}

}  // namespace tether::sim

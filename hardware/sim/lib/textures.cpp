#include "textures.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>

namespace tether::sim {
namespace {

cv::Scalar bgr(const Rgb& c, double f = 1) { return cv::Scalar(c[2] * f, c[1] * f, c[0] * f); }

MipTexture with_mips(cv::Mat base, double texels_per_m) {
  MipTexture t;
  t.texels_per_m = texels_per_m;
  t.levels.push_back(base);
  while (t.levels.size() < 6 && t.levels.back().cols >= 32 && t.levels.back().rows >= 8) {
    cv::Mat half;
    cv::resize(t.levels.back(), half, cv::Size(t.levels.back().cols / 2, (t.levels.back().rows + 1) / 2), 0, 0,
               cv::INTER_AREA);
    t.levels.push_back(half);
  }
  return t;
}

void add_grain(cv::Mat& img, cv::RNG& rng, double sd) {
  cv::Mat n(img.size(), CV_16SC3);
  rng.fill(n, cv::RNG::NORMAL, 0, sd);
  cv::Mat f;
  img.convertTo(f, CV_16SC3);
  f += n;
  f.convertTo(img, CV_8UC3);
}

// Muted colours: posters and doors should not look like a shirt to a colour tracker.
cv::Scalar muted(cv::RNG& rng, const Rgb& base) {
  const double a = rng.uniform(0.25, 0.55);
  cv::Scalar c(rng.uniform(30, 230), rng.uniform(30, 230), rng.uniform(30, 230));
  return bgr(base) * (1 - a) + c * a;
}

}  // namespace

MipTexture make_wall_texture(const World& w) {
  const double k = 50;  // texels per metre: 2 cm (small enough to stay in cache)
  const int width = 1024, height = static_cast<int>(std::ceil(w.ceiling * k));
  cv::RNG rng(static_cast<uint64_t>(w.textures.seed) * 7919 + 17);
  cv::Mat t(height, width, CV_8UC3, bgr(w.textures.wall));
  auto row = [&](double z) { return static_cast<int>(std::round((w.ceiling - z) * k)); };
  for (int x = 0; x < width; x += 60) cv::line(t, {x, 0}, {x, height}, bgr(w.textures.wall, 0.85), 1);
  cv::rectangle(t, cv::Point(0, row(0.1)), cv::Point(width, height), bgr(w.textures.wall, 0.45), cv::FILLED);
  const int doors = static_cast<int>(std::round(4 * w.textures.clutter));
  for (int i = 0; i < doors; ++i) {
    const int x = (width / std::max(doors, 1)) * i + rng.uniform(0, width / std::max(doors, 1) - 50);
    const cv::Scalar c = muted(rng, w.textures.wall);
    cv::rectangle(t, cv::Point(x - 2, row(2.1)), cv::Point(x + 47, row(0)), c * 0.6, cv::FILLED);
    cv::rectangle(t, cv::Point(x, row(2.05)), cv::Point(x + 45, row(0)), c, cv::FILLED);
    cv::circle(t, cv::Point(x + 40, row(1.0)), 2, cv::Scalar(40, 40, 40), cv::FILLED);
  }
  const int posters = static_cast<int>(std::round(8 * w.textures.clutter));
  for (int i = 0; i < posters; ++i) {
    const int pw = rng.uniform(20, 50), ph = rng.uniform(20, 45);
    const int x = rng.uniform(0, width - pw), y = row(rng.uniform(1.2, 1.9));
    const cv::Scalar c = muted(rng, w.textures.wall);
    cv::rectangle(t, cv::Rect(x, y, pw, ph), c, cv::FILLED);
    for (int s = y + 3; s < y + ph - 3; s += rng.uniform(3, 8))
      cv::line(t, {x + 3, s}, {x + pw - 3, s}, c * 0.7, 1);
  }
  add_grain(t, rng, 3);
  return with_mips(t, k);
}

MipTexture make_floor_texture(const World& w) {
  const double k = 50;  // 2 cm texels, 0.5 m tiles
  const int n = 512, tile = 25;  // 10.24 m: the tiles repeat unnoticed
  cv::RNG rng(static_cast<uint64_t>(w.textures.seed) * 104729 + 3);
  cv::Mat t(n, n, CV_8UC3);
  for (int ty = 0; ty < n; ty += tile)
    for (int tx = 0; tx < n; tx += tile) {
      const double f = rng.uniform(0.9, 1.1);
      cv::rectangle(t, cv::Rect(tx, ty, tile, tile), bgr(w.textures.floor, f), cv::FILLED);
    }
  for (int i = 0; i < n; i += tile) {
    cv::line(t, {i, 0}, {i, n}, bgr(w.textures.floor, 0.7), 1);
    cv::line(t, {0, i}, {n, i}, bgr(w.textures.floor, 0.7), 1);
  }
  add_grain(t, rng, 5);
  return with_mips(t, k);
}

}  // namespace tether::sim

#include "plot.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace tether::plot {
namespace {

const cv::Scalar kColours[] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44}, {40, 39, 214},
                               {189, 103, 148}, {75, 86, 140}, {194, 119, 227}, {127, 127, 127},
                               {34, 189, 188}, {207, 190, 23}};

/// Round tick step: 1, 2 or 5 times a power of ten, giving about `n` ticks over `span`.
double nice_step(double span, int n) {
  double raw = span / std::max(1, n);
  double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (raw <= m * p) return m * p;
  return 10 * p;
}

std::string tick_label(double v) {
  char buf[32];
  if (v != 0 && (std::fabs(v) >= 1e5 || std::fabs(v) < 1e-3)) snprintf(buf, sizeof buf, "%.1e", v);
  else snprintf(buf, sizeof buf, "%g", std::fabs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

}  // namespace

void save_png(const Figure& f, const std::string& path, int W, int H) {
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 96, right = 20, top = 40, bottom = 60;
  auto ty = [&](double y) { return f.logy ? std::log10(std::max(y, 1e-300)) : y; };
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const auto& s : f.series)
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || (f.logy && s.y[i] <= 0)) continue;
      x0 = std::min(x0, s.x[i]); x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, ty(s.y[i])); y1 = std::max(y1, ty(s.y[i]));
    }
  for (double h : f.hlines) { y0 = std::min(y0, ty(h)); y1 = std::max(y1, ty(h)); }
  if (!std::isfinite(x0)) { x0 = 0; x1 = 1; y0 = 0; y1 = 1; }
  if (x1 <= x0) x1 = x0 + 1;
  if (y1 <= y0) { y0 -= 0.5; y1 += 0.5; }
  double pad = 0.05 * (y1 - y0);
  y0 -= pad; y1 += pad;
  auto px = [&](double x) { return left + (x - x0) / (x1 - x0) * (W - left - right); };
  auto py = [&](double y) { return H - bottom - (ty(y) - y0) / (y1 - y0) * (H - top - bottom); };
  auto pyt = [&](double t) { return H - bottom - (t - y0) / (y1 - y0) * (H - top - bottom); };
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const cv::Scalar grey(200, 200, 200), black(0, 0, 0);

  double sx = nice_step(x1 - x0, 8);
  for (double t = std::ceil(x0 / sx) * sx; t <= x1 + 1e-9 * sx; t += sx) {
    int X = static_cast<int>(px(t));
    cv::line(img, {X, top}, {X, H - bottom}, grey, 1);
    cv::putText(img, tick_label(t), {X - 15, H - bottom + 18}, font, 0.4, black, 1, cv::LINE_AA);
  }
  double sy = nice_step(y1 - y0, 6);
  for (double t = std::ceil(y0 / sy) * sy; t <= y1 + 1e-9 * sy; t += sy) {
    int Y = static_cast<int>(pyt(t));
    cv::line(img, {left, Y}, {W - right, Y}, grey, 1);
    cv::putText(img, tick_label(f.logy ? std::pow(10.0, t) : t), {28, Y + 4}, font, 0.4, black, 1,
                cv::LINE_AA);
  }
  cv::rectangle(img, {left, top}, {W - right, H - bottom}, black, 1);
  for (double h : f.hlines) {
    int Y = static_cast<int>(py(h));
    for (int X = left; X < W - right; X += 12) cv::line(img, {X, Y}, {std::min(X + 6, W - right), Y}, {80, 80, 80}, 1);
  }
  cv::Rect clip(left, top, W - left - right, H - top - bottom);
  for (size_t k = 0; k < f.series.size(); ++k) {
    const auto& s = f.series[k];
    cv::Scalar c = kColours[k % 10];
    cv::Point prev;
    bool have = false;
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || (f.logy && s.y[i] <= 0)) { have = false; continue; }
      cv::Point p(static_cast<int>(px(s.x[i])), static_cast<int>(py(s.y[i])));
      if (s.points) {
        if (clip.contains(p)) cv::circle(img, p, 2, c, cv::FILLED, cv::LINE_AA);
      } else if (have) {
        cv::Point a = prev, b = p;
        if (cv::clipLine(clip, a, b)) cv::line(img, a, b, c, 2, cv::LINE_AA);
      }
      prev = p;
      have = true;
    }
    // Legend, top right.
    if (!s.label.empty()) {
      int Y = top + 18 + 18 * static_cast<int>(k);
      cv::line(img, {W - right - 200, Y - 4}, {W - right - 180, Y - 4}, c, 3);
      cv::putText(img, s.label, {W - right - 175, Y}, font, 0.45, black, 1, cv::LINE_AA);
    }
  }
  int base = 0;
  auto ts = cv::getTextSize(f.title, font, 0.6, 1, &base);
  cv::putText(img, f.title, {(W - ts.width) / 2, 25}, font, 0.6, black, 1, cv::LINE_AA);
  auto xs = cv::getTextSize(f.xlabel, font, 0.5, 1, &base);
  cv::putText(img, f.xlabel, {(W - xs.width) / 2, H - 20}, font, 0.5, black, 1, cv::LINE_AA);
  cv::Mat ylab(24, std::max(1, H), CV_8UC3, cv::Scalar(255, 255, 255));
  auto ys = cv::getTextSize(f.ylabel, font, 0.5, 1, &base);
  cv::putText(ylab, f.ylabel, {(H - ys.width) / 2, 17}, font, 0.5, black, 1, cv::LINE_AA);
  cv::Mat rot;
  cv::rotate(ylab, rot, cv::ROTATE_90_COUNTERCLOCKWISE);
  cv::Mat yband = img(cv::Rect(0, 0, 24, H));
  cv::Mat mask;
  cv::inRange(rot, cv::Scalar(0, 0, 0), cv::Scalar(250, 250, 250), mask);
  rot.copyTo(yband, mask);
  if (!cv::imwrite(path, img)) throw std::runtime_error("cannot write plot '" + path + "'");
}

}  // namespace tether::plot

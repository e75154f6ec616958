#include "top_down_plot.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "plot.hpp"

namespace tether::sim {

void save_top_down_png(const std::string& path, const std::vector<ScoreFrame>& frames,
                       const std::vector<WallLine>& walls, const ScoreSummary& summary,
                       const std::string& title) {
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  auto grow = [&](double x, double y) {
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  };
  for (const auto& f : frames) grow(f.robot_x, f.robot_y), grow(f.person_x, f.person_y);
  for (const auto& w : walls) grow(w.a.x, w.a.y), grow(w.b.x, w.b.y);
  if (!std::isfinite(x0)) x0 = y0 = -1, x1 = y1 = 1;
  x0 -= 1, y0 -= 1, x1 += 1, y1 += 1;
  const int top = 60, margin = 20, max_side = 1100;
  double span = std::max(x1 - x0, y1 - y0);
  double scale = (max_side - 2 * margin) / span;  // px per metre, equal on both axes
  int W = static_cast<int>((x1 - x0) * scale) + 2 * margin;
  int H = static_cast<int>((y1 - y0) * scale) + 2 * margin + top;
  W = std::max(W, 640);
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  auto px = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround(margin + (x - x0) * scale)),
                     static_cast<int>(std::lround(top + margin + (y1 - y) * scale)));
  };
  // 1 m grid, 5 m lines darker.
  for (int gx = static_cast<int>(std::ceil(x0)); gx <= x1; ++gx)
    cv::line(img, px(gx, y0), px(gx, y1), gx % 5 ? cv::Scalar(242, 242, 242) : cv::Scalar(215, 215, 215));
  for (int gy = static_cast<int>(std::ceil(y0)); gy <= y1; ++gy)
    cv::line(img, px(x0, gy), px(x1, gy), gy % 5 ? cv::Scalar(242, 242, 242) : cv::Scalar(215, 215, 215));
  for (const auto& w : walls) cv::line(img, px(w.a.x, w.a.y), px(w.b.x, w.b.y), cv::Scalar(60, 60, 60), 3, cv::LINE_AA);
  const cv::Scalar person(40, 160, 40), robot(200, 90, 20), replicate(0, 140, 255), lost(0, 0, 220);
  for (size_t i = 1; i < frames.size(); ++i) {
    const auto &a = frames[i - 1], &b = frames[i];
    cv::line(img, px(a.person_x, a.person_y), px(b.person_x, b.person_y), person, 2, cv::LINE_AA);
    cv::line(img, px(a.robot_x, a.robot_y), px(b.robot_x, b.robot_y), b.replicating ? replicate : robot,
             2, cv::LINE_AA);
  }
  if (!frames.empty()) {
    cv::circle(img, px(frames[0].person_x, frames[0].person_y), 6, person, cv::FILLED);
    cv::circle(img, px(frames[0].robot_x, frames[0].robot_y), 6, robot, cv::FILLED);
    if (summary.lost_at_s) {
      for (const auto& f : frames)
        if (f.t_s >= *summary.lost_at_s) {
          cv::drawMarker(img, px(f.person_x, f.person_y), lost, cv::MARKER_TILTED_CROSS, 18, 3);
          break;
        }
    }
  }
  cv::putText(img, title, {margin, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  int lx = margin;
  auto legend = [&](const std::string& s, cv::Scalar c) {
    cv::line(img, {lx, 46}, {lx + 24, 46}, c, 3);
    cv::putText(img, s, {lx + 30, 51}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    lx += 40 + static_cast<int>(s.size()) * 9;
  };
  legend("person", person);
  legend("robot", robot);
  legend("robot replicating", replicate);
  if (summary.lost_at_s) legend("lost", lost);
  legend("1 m grid", cv::Scalar(215, 215, 215));
  if (!cv::imwrite(path, img)) throw std::runtime_error("cannot write the plot '" + path + "'");
}

void save_distance_png(const std::string& path, const std::vector<ScoreFrame>& frames,
                       double follow_distance_m, const std::string& title) {
  plot::Figure f;
  f.title = title;
  f.xlabel = "sim time, s";
  f.ylabel = "robot to person, m";
  plot::Series tracked{"tracked", {}, {}, false}, untracked{"not tracked", {}, {}, true},
      walked{"person's speed, m/s", {}, {}, false};
  for (size_t i = 0; i < frames.size(); ++i) {
    const auto& s = frames[i];
    double d = std::hypot(s.person_x - s.robot_x, s.person_y - s.robot_y);
    (s.tracked ? tracked : untracked).x.push_back(s.t_s);
    (s.tracked ? tracked : untracked).y.push_back(d);
    if (i > 0 && s.t_s > frames[i - 1].t_s) {
      walked.x.push_back(s.t_s);
      walked.y.push_back((s.walked_m - frames[i - 1].walked_m) / (s.t_s - frames[i - 1].t_s));
    }
  }
  f.series = {tracked, untracked, walked};
  f.hlines = {follow_distance_m};
  plot::save_png(f, path);
}

}  // namespace tether::sim

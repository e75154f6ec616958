#include "person_motion.hpp"

#include <cmath>

namespace tether::sim {
namespace {
constexpr double kStride = 1.4;  // m per gait cycle (two steps)
}

PersonMotion::PersonMotion(const Person& p)
    : start_x_(p.start_x), start_y_(p.start_y), start_h_(p.start_heading), end_t_(p.start_time) {
  double x = p.start_x, y = p.start_y, h = p.start_heading, t = p.start_time, walked = 0;
  for (const PathStep& s : p.path) {
    Leg l{};
    l.t0 = t;
    l.x0 = x, l.y0 = y, l.h0 = h, l.walked0 = walked, l.stop = s.stop;
    if (s.stop) {
      l.t1 = t + s.stop_s;
      l.x1 = x, l.y1 = y, l.h1 = h + s.turn;
    } else {
      const double d = std::hypot(s.x - x, s.y - y);
      if (d < 1e-9) continue;
      l.t1 = t + d / s.speed;
      l.x1 = s.x, l.y1 = s.y;
      l.h0 = l.h1 = std::atan2(s.y - y, s.x - x);  // faces where it walks
      walked += d;
    }
    legs_.push_back(l);
    x = l.x1, y = l.y1, h = l.h1, t = l.t1;
  }
  end_t_ = t;
}

PersonPose PersonMotion::at(double t) const {
  PersonPose p;
  if (legs_.empty() || t < legs_.front().t0) {
    p.x = start_x_, p.y = start_y_, p.heading = start_h_;
    p.done = legs_.empty();
    return p;
  }
  for (const Leg& l : legs_) {
    if (t >= l.t1) continue;
    const double a = (t - l.t0) / (l.t1 - l.t0);
    p.x = l.x0 + a * (l.x1 - l.x0);
    p.y = l.y0 + a * (l.y1 - l.y0);
    p.heading = l.h0 + a * (l.h1 - l.h0);
    const double len = std::hypot(l.x1 - l.x0, l.y1 - l.y0);
    p.speed = l.stop ? 0 : len / (l.t1 - l.t0);
    p.walked = l.walked0 + a * len;
    p.gait = 2 * M_PI * p.walked / kStride;
    return p;
  }
  const Leg& l = legs_.back();
  p.x = l.x1, p.y = l.y1, p.heading = l.h1;
  p.walked = l.walked0 + (l.stop ? 0 : std::hypot(l.x1 - l.x0, l.y1 - l.y0));
  p.gait = 2 * M_PI * p.walked / kStride;
  p.done = true;
  return p;
}

}  // namespace tether::sim

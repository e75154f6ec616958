#include "person_motion.hpp"

#include <algorithm>
#include <cmath>

namespace tether::sim {
namespace {
constexpr double kStride = 1.4;  // m per gait cycle (two steps)

// A walking leg's speed profile: from v0 up (or down) to its cruise speed and to v1 at its
// end, at `a`; a leg too short for its cruise speed peaks lower.
void profile(PersonMotion::Leg& l, double d, double v, double a) {
  l.vc = v;
  if (a <= 0) {
    l.v0 = l.v1 = v, l.accel = 0, l.ta = 0, l.tc = d / v;
    l.t1 = l.t0 + l.tc;
    return;
  }
  l.accel = a;
  l.vc = std::min(v, std::sqrt((2 * a * d + l.v0 * l.v0 + l.v1 * l.v1) / 2));
  l.vc = std::max({l.vc, l.v0, l.v1});
  const double da = std::abs(l.vc * l.vc - l.v0 * l.v0) / (2 * a);
  const double db = std::abs(l.vc * l.vc - l.v1 * l.v1) / (2 * a);
  l.ta = std::abs(l.vc - l.v0) / a;
  const double tb = std::abs(l.vc - l.v1) / a;
  l.tc = std::max(0.0, d - da - db) / l.vc;
  l.t1 = l.t0 + l.ta + l.tc + tb;
}

}  // namespace

double PersonMotion::Leg::speed_at(double t) const {
  double u = t - t0;
  if (accel <= 0) return vc;
  if (u < ta) return v0 + (vc > v0 ? 1 : -1) * accel * u;
  if (u < ta + tc) return vc;
  u -= ta + tc;
  return vc + (v1 > vc ? 1 : -1) * accel * u;
}

double PersonMotion::Leg::along(double t) const {
  double u = std::max(0.0, t - t0);
  if (accel <= 0) return vc * u;
  auto ramp = [&](double va, double vb, double s) {  // distance s into a ramp va -> vb
    const double dir = vb > va ? 1 : -1;
    return va * s + dir * accel * s * s / 2;
  };
  if (u < ta) return ramp(v0, vc, u);
  double s = ramp(v0, vc, ta);
  if (u < ta + tc) return s + vc * (u - ta);
  s += vc * tc;
  const double tb = std::abs(vc - v1) / accel;
  return s + ramp(vc, v1, std::min(u - ta - tc, tb));
}

PersonMotion::PersonMotion(const Person& p)
    : start_x_(p.start_x), start_y_(p.start_y), start_h_(p.start_heading), end_t_(p.start_time) {
  double x = p.start_x, y = p.start_y, h = p.start_heading, t = p.start_time, walked = 0;
  // Speeds at the joins: 0 next to a stop or an end, else the slower of the two legs'.
  auto walking = [&](size_t i) { return i < p.path.size() && !p.path[i].stop; };
  for (size_t i = 0; i < p.path.size(); ++i) {
    const PathStep& s = p.path[i];
    Leg l{};
    l.t0 = t;
    l.x0 = x, l.y0 = y, l.h0 = h, l.walked0 = walked, l.stop = s.stop;
    if (s.stop) {
      l.t1 = t + s.stop_s;
      l.x1 = x, l.y1 = y, l.h1 = h + s.turn;
    } else {
      const double d = std::hypot(s.x - x, s.y - y);
      if (d < 1e-9) continue;
      l.v0 = i > 0 && walking(i - 1) ? std::min(s.speed, p.path[i - 1].speed) : 0.0;
      l.v1 = walking(i + 1) ? std::min(s.speed, p.path[i + 1].speed) : 0.0;
      profile(l, d, s.speed, p.accel);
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
    const double len = std::hypot(l.x1 - l.x0, l.y1 - l.y0);
    const double a = l.stop ? (t - l.t0) / (l.t1 - l.t0) : std::min(1.0, l.along(t) / len);
    p.x = l.x0 + a * (l.x1 - l.x0);
    p.y = l.y0 + a * (l.y1 - l.y0);
    p.heading = l.h0 + (l.stop ? a : 0.0) * (l.h1 - l.h0);
    p.speed = l.stop ? 0 : l.speed_at(t);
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

#include "plant.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tether::sim {
namespace {
bool limited(double v) { return v > 0 && std::isfinite(v); }
double clamp_abs(double v, double m) { return limited(m) ? std::clamp(v, -m, m) : v; }
}  // namespace

Plant::Plant(Kind kind, PlantParams p, PlantLimits l, double t0, double y0)
    : kind_(kind), p_(p), l_(l), now_(t0), y_(y0) {
  if (!(p.tau > 0) || !(p.delay >= 0) || !std::isfinite(p.K))
    throw std::invalid_argument("plant needs tau > 0, delay >= 0 and a finite K");
}

void Plant::command(double t, double u, bool angle) {
  if (angle && kind_ != Kind::IntegratorDeadTime)
    throw std::invalid_argument("angle commands need an integrator plant");
  if (!angle && kind_ == Kind::FirstOrderDeadTime) u = clamp_abs(u, l_.max_rate);
  if (!angle && kind_ == Kind::IntegratorDeadTime && limited(l_.max_rate))
    u = clamp_abs(u, l_.max_rate / std::abs(p_.K));
  queue_.push_back({t + p_.delay, u, angle});
}

double Plant::input() const {
  if (!held_angle_) return held_;
  // The device's position loop: a rate towards the target angle, at most its top speed.
  const double r = clamp_abs(position_gain * (held_ - y_), l_.max_rate);
  return r / p_.K;
}

void Plant::step(double h) {
  const double u = input(), e = std::exp(-h / p_.tau), target = p_.K * u;
  if (kind_ == Kind::FirstOrderDeadTime) {
    double y = target + (y_ - target) * e;
    if (limited(l_.max_accel)) y = y_ + clamp_abs(y - y_, l_.max_accel * h);
    y = clamp_abs(y, l_.max_rate);
    w_ = (y - y_) / h;
    y_ = y;
  } else {
    double w = target + (w_ - target) * e;
    double y = y_ + target * h + (w_ - target) * p_.tau * (1 - e);
    if (limited(l_.max_accel) && std::abs(w - w_) > l_.max_accel * h) {
      const double w1 = w_ + clamp_abs(w - w_, l_.max_accel * h);
      y = y_ + 0.5 * (w_ + w1) * h;
      w = w1;
    }
    if (limited(l_.max_rate) && std::abs(w) > l_.max_rate) {
      w = clamp_abs(w, l_.max_rate);
      y = y_ + 0.5 * (w_ + w) * h;
    }
    if (y <= l_.lo || y >= l_.hi) {  // end stop: held there
      y = std::clamp(y, l_.lo, l_.hi);
      w = 0;
    }
    w_ = w;
    y_ = y;
  }
}

void Plant::advance(double t, double max_step) {
  while (now_ < t) {
    double next = std::min(t, now_ + max_step);
    if (!queue_.empty() && queue_.front().at < next) next = std::max(now_, queue_.front().at);
    if (next > now_) step(next - now_);
    now_ = next;
    while (!queue_.empty() && queue_.front().at <= now_) {
      held_ = queue_.front().u;
      held_angle_ = queue_.front().angle;
      queue_.pop_front();
    }
  }
  while (!queue_.empty() && queue_.front().at <= now_) {
    held_ = queue_.front().u;
    held_angle_ = queue_.front().angle;
    queue_.pop_front();
  }
}

}  // namespace tether::sim

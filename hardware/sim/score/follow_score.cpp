#include "follow_score.hpp"

#include <algorithm>
#include <cmath>

namespace tether::sim {

namespace {
double point_segment(double px, double py, double ax, double ay, double bx, double by) {
  double dx = bx - ax, dy = by - ay;
  double l2 = dx * dx + dy * dy;
  double u = l2 > 0 ? std::clamp(((px - ax) * dx + (py - ay) * dy) / l2, 0.0, 1.0) : 0.0;
  return std::hypot(px - (ax + u * dx), py - (ay + u * dy));
}
}  // namespace

double FollowScore::distance_to_path(double x, double y, size_t upto) const {
  double best = INFINITY;
  upto = std::min(upto, frames_.size() - 1);
  for (size_t i = 0; i <= upto; ++i) {
    const auto& a = frames_[i];
    const auto& b = frames_[std::min(i + 1, upto)];
    best = std::min(best, point_segment(x, y, a.person_x, a.person_y, b.person_x, b.person_y));
  }
  return best;
}

void FollowScore::add(const ScoreFrame& f) {
  frames_.push_back(f);
  // The path the robot replicates is the one the person walked before it: measured at once,
  // against the person's positions up to this frame.
  if (f.replicating) replication_error_.push_back(distance_to_path(f.robot_x, f.robot_y, frames_.size() - 1));
}

ScoreSummary FollowScore::summary() const {
  ScoreSummary s;
  s.frames = static_cast<int>(frames_.size());
  if (frames_.empty()) {
    s.ended = "stopped";
    return s;
  }
  s.sim_s = frames_.back().t_s - frames_.front().t_s;

  // The loss not recovered from: the run ends in an untracked stretch that lasted at least
  // lost_after_s, or in which the follower gave up on a person still walking.
  std::optional<size_t> loss;
  size_t k = frames_.size();
  while (k > 0 && !frames_[k - 1].tracked) --k;
  if (k < frames_.size()) {
    bool gave_up = false;
    for (size_t i = k; i < frames_.size(); ++i)
      gave_up = gave_up || (frames_[i].follower_gave_up && !frames_[i].person_done);
    if (gave_up || frames_.back().t_s - frames_[k].t_s >= cfg_.lost_after_s) loss = k;
  }

  size_t end = loss ? *loss : frames_.size();
  s.followed_m = end > 0 ? frames_[end - 1].walked_m : 0.0;
  if (loss) s.lost_at_s = frames_[*loss].t_s;

  double sum = 0;
  int n = 0;
  for (size_t i = 0; i < end; ++i) {
    const auto& f = frames_[i];
    if (!f.tracked) continue;
    ++s.tracked_frames;
    if (f.replicating) continue;
    double e = std::abs(std::hypot(f.person_x - f.robot_x, f.person_y - f.robot_y) - cfg_.distance_m);
    sum += e;
    ++n;
    s.distance_error_max_m = std::max(s.distance_error_max_m, e);
  }
  s.distance_error_mean_m = n ? sum / n : 0.0;
  if (!replication_error_.empty())
    s.replication_error_max_m = *std::max_element(replication_error_.begin(), replication_error_.end());
  if (loss) s.ended = "lost";
  else if (frames_.back().person_done) s.ended = "success";
  else s.ended = "stopped";
  return s;
}

}  // namespace tether::sim

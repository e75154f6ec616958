// Scores a simulated following run from the simulator's true state: how far the person was
// followed, how well the distance was held, how closely a lost person's path was replicated.
// Pure bookkeeping (no runtime), so tests can drive it frame by frame.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace tether::sim {

struct ScoreConfig {
  double distance_m = 1.5;    ///< following distance the follower is set to hold
  double lost_after_s = 3.0;  ///< an untracked stretch this long that never ends is a loss
};

/// One camera frame as the scorer sees it.
struct ScoreFrame {
  double t_s = 0;
  double robot_x = 0, robot_y = 0;
  double person_x = 0, person_y = 0;
  double walked_m = 0;         ///< the person's distance walked so far
  bool person_done = false;    ///< the person's script has ended
  bool tracked = false;        ///< the follower's target lies on the person in the image
  bool replicating = false;    ///< the follower drives the person's stored path
  bool follower_gave_up = false;  ///< the follower stopped looking (FollowMode::Stopped)
};

struct ScoreSummary {
  double followed_m = 0;
  double distance_error_mean_m = 0, distance_error_max_m = 0;
  std::optional<double> replication_error_max_m;  ///< none when it never replicated
  int frames = 0;
  int tracked_frames = 0;
  double sim_s = 0;
  std::string ended;                  ///< success | lost | stopped
  std::optional<double> lost_at_s;    ///< start of the loss that was not recovered
};

class FollowScore {
 public:
  explicit FollowScore(ScoreConfig c = {}) : cfg_(c) {}
  void add(const ScoreFrame& f);
  /// The summary of the frames so far.
  ScoreSummary summary() const;
  const std::vector<ScoreFrame>& frames() const { return frames_; }
  /// Distance from (x, y) to the person's path walked up to frame `upto` (inclusive).
  double distance_to_path(double x, double y, size_t upto) const;

 private:
  ScoreConfig cfg_;
  std::vector<ScoreFrame> frames_;
  std::vector<double> replication_error_;  ///< per replicating frame
};

}  // namespace tether::sim

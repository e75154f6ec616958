// sim_score: scores a simulated following run against the simulator's true state and prints
// the summary as the last stdout line (the scenario contract of graphs/sim/), with a top-down
// PNG of both paths. It reads what the follower believes (its target, its mode) only to say
// whether the person was tracked and when the path was replicated.
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <tether/plugin.hpp>
#include <tether/sim_types.hpp>
#include <tether/types.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "follow_score.hpp"
#include "output_path.hpp"
#include "top_down_plot.hpp"
#include "world.hpp"

namespace tether::sim {

class SimScore : public Node {
 public:
  void declare(Spec& s) override {
    s.doc("Scores a simulated following run; prints its JSON summary as the last stdout line.");
    state_ = s.input<SimState>("state", "the simulator's true state, one per camera frame");
    truth_ = s.input<GroundTruth>("truth", "the target's true box in the image").latest();
    target_ = s.input<Target>("target", "the follower's target (tracker or filter output)")
                  .latest()
                  .optional();
    follower_ = s.input<FollowerState>("follower", "the follower's mode (stereo follower)")
                    .latest()
                    .optional();
    s.param("scenario", &scenario_, std::string(), "scenario name (default: the world file's)");
    s.param("follower", &follower_name_, std::string("colour"), "follower name for the summary");
    s.param("distance", &cfg_.distance_m, 1.5, "following distance the follower holds, m")
        .range(0.1, 20);
    s.param("lost_after_s", &cfg_.lost_after_s, 3.0,
            "an untracked stretch this long at the end of the run is a loss, s")
        .range(0.1, 600);
    s.param("box_margin", &box_margin_, 0.1,
            "the target's centre may lie this fraction of the box size outside the true box")
        .range(0, 2);
    s.param("plot", &plot_, std::string(),
            "top-down PNG of both paths ('' for none); the distance over time goes beside it "
            "as NAME_distance.png");
    s.param("summary", &summary_path_, std::string(), "also write the JSON summary here");
    s.param("world", &world_, std::string(), "world file whose walls the plot draws");
    s.param("progress_s", &progress_s_, 10.0, "log progress every this many sim seconds (0: never)")
        .range(0, 1e6);
  }

  void start(const Params&) override {
    if (!plot_.empty()) sinks::check_writable(plot_, "sim_score plot");
    if (!summary_path_.empty()) sinks::check_writable(summary_path_, "sim_score summary");
    if (!world_.empty()) {
      walls_.clear();
      for (const auto& w : load_world(world_).walls) {
        size_t n = w.points.size();
        for (size_t i = 0; i + 1 < n + (w.closed ? 1 : 0); ++i) {
          const auto &a = w.points[i], &b = w.points[(i + 1) % n];
          walls_.push_back({{a[0], a[1]}, {b[0], b[1]}});
        }
      }
    }
    score_ = FollowScore(cfg_);
  }

  void process(Context& ctx) override {
    auto st = ctx.get(state_);
    if (!st) return;
    if (frames_ == 0) wall0_ = std::chrono::steady_clock::now();
    ++frames_;
    if (scenario_.empty()) scenario_ = st->scenario;
    ScoreFrame f;
    f.t_s = st->t_s;
    f.robot_x = st->robot_x, f.robot_y = st->robot_y;
    if (!st->people.empty()) f.person_x = st->people[0].x, f.person_y = st->people[0].y;
    f.walked_m = st->target_walked_m;
    f.person_done = st->target_done;
    auto truth = ctx.get(truth_);
    auto target = ctx.get(target_);
    // A target older than two frames (a tracker that fell behind) does not count.
    bool fresh = target && ctx.packet(target_).stamp_ns >= ctx.stamp_ns() - 2 * period_ns_;
    if (truth && truth->present && fresh && target->present) {
      cv::Rect2d b = truth->box;
      double mx = box_margin_ * b.width, my = box_margin_ * b.height;
      f.tracked = target->center.x >= b.x - mx && target->center.x <= b.x + b.width + mx &&
                  target->center.y >= b.y - my && target->center.y <= b.y + b.height + my;
    }
    if (auto fs = ctx.get(follower_)) {
      f.replicating = fs->mode == FollowMode::Replicating;
      f.follower_gave_up = fs->mode == FollowMode::Stopped;
    }
    if (last_stamp_ > 0) period_ns_ = std::max<int64_t>(period_ns_, ctx.stamp_ns() - last_stamp_);
    last_stamp_ = ctx.stamp_ns();
    score_.add(f);
    if (progress_s_ > 0 && f.t_s >= next_progress_) {
      next_progress_ = f.t_s + progress_s_;
      spdlog::info("sim_score: t = {:.0f} s, person walked {:.1f} m, {}, robot {:.2f} m from them",
                   f.t_s, f.walked_m, f.tracked ? "tracked" : "not tracked",
                   std::hypot(f.person_x - f.robot_x, f.person_y - f.robot_y));
    }
  }

  void stop() override {
    if (frames_ == 0) return;
    double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
    ScoreSummary s = score_.summary();
    auto r3 = [](double v) { return std::round(v * 1000) / 1000; };
    nlohmann::ordered_json j;
    j["scenario"] = scenario_;
    j["follower"] = follower_name_;
    j["followed_m"] = r3(s.followed_m);
    j["distance_error_mean_m"] = r3(s.distance_error_mean_m);
    j["distance_error_max_m"] = r3(s.distance_error_max_m);
    j["replication_error_max_m"] =
        s.replication_error_max_m ? nlohmann::ordered_json(r3(*s.replication_error_max_m)) : nullptr;
    j["frames"] = s.frames;
    // Sim time over the wall time of the run so far (one frame period counted per frame).
    double sim_s = s.sim_s + period_ns_ * 1e-9;
    j["realtime_factor"] = wall > 0 ? std::round(sim_s / wall * 100) / 100 : 0.0;
    j["ended"] = s.ended;
    j["tracked_frames"] = s.tracked_frames;
    j["sim_s"] = r3(sim_s);
    j["lost_at_s"] = s.lost_at_s ? nlohmann::ordered_json(r3(*s.lost_at_s)) : nullptr;
    if (!plot_.empty()) {
      try {
        save_top_down_png(plot_, score_.frames(), walls_, s,
                          scenario_ + " / " + follower_name_ + ": followed " +
                              std::to_string(static_cast<int>(s.followed_m)) + " m, " + s.ended);
        j["plot"] = plot_;
        std::string dist = plot_;
        const auto dot = dist.rfind('.');
        dist = (dot == std::string::npos ? dist : dist.substr(0, dot)) + "_distance.png";
        save_distance_png(dist, score_.frames(), cfg_.distance_m,
                          scenario_ + " / " + follower_name_ + ": distance to the person");
        j["distance_plot"] = dist;
      } catch (const std::exception& e) {
        spdlog::error("sim_score: {}", e.what());
      }
    }
    const std::string line = j.dump();
    if (!summary_path_.empty()) std::ofstream(summary_path_) << line << "\n";
    std::cout << line << std::endl;
  }

 private:
  Input<SimState> state_;
  Input<GroundTruth> truth_;
  Input<Target> target_;
  Input<FollowerState> follower_;
  ScoreConfig cfg_;
  FollowScore score_;
  std::string scenario_, follower_name_, plot_, summary_path_, world_;
  double box_margin_ = 0.1, progress_s_ = 10, next_progress_ = 0;
  std::vector<WallLine> walls_;
  int64_t frames_ = 0, last_stamp_ = 0, period_ns_ = 0;
  std::chrono::steady_clock::time_point wall0_;
};

}  // namespace tether::sim

TETHER_PLUGIN(tether::sim::SimScore, "sim_score")

// visca_ptz: drives a Sony EVI-D31 head over VISCA and reports its measured angles. All its
// inputs are latest(), so it runs as a source on its own clock: each firing applies the newest
// command (fed back from a controller on a delayed edge), asks the head where it is
// (Pan-tiltPosInq) and sends that as `state`. Angles follow REP 103 like pan_tilt_pd: pan > 0
// turns left (VISCA pan > 0 is right), tilt > 0 up.
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <tether/plugin.hpp>
#include <tether/types.hpp>
#include <tuple>

#include "tether/hw/visca_camera.hpp"

namespace tether::hw {

namespace v = visca;

class ViscaPtz : public Node {
 public:
  void declare(Spec& s) override {
    s.doc("Sony EVI-D31 pan/tilt/zoom head over VISCA (serial): command in, measured angles out.");
    command_ = s.input<PanTiltCommand>("command",
                                       "rates (rates true: rad/s, the head drives at "
                                       "the nearest VISCA speed, stops at zero) or "
                                       "absolute angles (rad)")
                   .latest()
                   .optional();
    state_ = s.output<PanTiltCommand>("state",
                                      "measured angles (rad) from the position inquiry; "
                                      "pan_rate/tilt_rate: their change since the last "
                                      "inquiry (rad/s)");
    s.param("device", &device_, "", "serial port of the camera's VISCA IN, e.g. /dev/ttyUSB0")
        .required();
    s.param("baud", &baud_, 9600, "line speed (the EVI-D31 speaks 9600 only)").range(1200, 115200);
    s.param("address", &address_, 1, "camera's place on the VISCA daisy chain").range(1, 7);
    s.param("max_pan_rate", &max_pan_rate_, 80.0 * M_PI / 180,
            "fastest pan, rad/s (EVI-D31: 80 deg/s = speed 18h, faster is capped); also the speed "
            "of angle moves")
        .range(0.06, 1.5)
        .dynamic();
    s.param("max_tilt_rate", &max_tilt_rate_, 50.0 * M_PI / 180,
            "fastest tilt, rad/s (EVI-D31: 50 deg/s = speed 14h, faster is capped)")
        .range(0.044, 1.0)
        .dynamic();
    s.param("reply_timeout_ms", &timeout_ms_, 500,
            "longest wait for an acknowledge or an inquiry answer before the node fails")
        .range(10, 10000);
    s.param("period_s", &period_s_, 0.05, "time between position inquiries (real-time runs)")
        .range(0.005, 10);
    s.param("command_timeout_s", &command_timeout_s_, 0.5,
            "a rate command older than this stops the head (0: never)")
        .range(0, 3600);
    s.param("zoom", &zoom_, -1, "zoom position 0 (wide) .. 1023 (tele); -1 leaves it")
        .range(-1, v::kZoomMax)
        .dynamic();
  }

  void start(const Params&) override {
    try {
      camera_ = std::make_unique<v::ViscaCamera>(device_, baud_, address_, timeout_ms_);
      camera_->initialize();
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("visca_ptz: ") + e.what());
    }
  }

  void process(Context& ctx) override {
    using Clock = std::chrono::steady_clock;
    if (!ctx.deterministic()) {
      const int64_t now = Clock::now().time_since_epoch().count();
      next_ns_ = next_ns_ ? next_ns_ + static_cast<int64_t>(period_s_ * 1e9) : now;
      if (next_ns_ < now) next_ns_ = now;  // late: no burst of inquiries to catch up
      ctx.sleep_until(next_ns_);
    }
    try {
      apply(ctx);
      if (zoom_ >= 0 && zoom_ != zoom_sent_) {
        camera_->command(v::zoom_direct(address_, zoom_), "CAM_Zoom Direct");
        zoom_sent_ = zoom_;
      }
      const v::PanTiltCounts c = camera_->pan_tilt_position();
      const auto t = Clock::now();
      PanTiltCommand st;
      st.pan = -v::pan_deg_from_counts(c.pan) * M_PI / 180;
      st.tilt = v::tilt_deg_from_counts(c.tilt) * M_PI / 180;
      if (last_state_) {
        const double dt = std::chrono::duration<double>(t - last_t_).count();
        if (dt > 0) {
          st.pan_rate = (st.pan - last_state_->pan) / dt;
          st.tilt_rate = (st.tilt - last_state_->tilt) / dt;
        }
      }
      last_state_ = st;
      last_t_ = t;
      ctx.send(state_, st);
    } catch (const v::ViscaError& e) {
      throw std::runtime_error(std::string("visca_ptz: ") + e.what());
    }
  }

  void stop() override {
    if (!camera_) return;
    try {
      camera_->command(v::pan_tilt_stop(address_), "Pan-tiltDrive Stop");
    } catch (const std::exception&) {
      // The line is gone or the camera does not answer: the node has reported that already.
    }
    camera_.reset();
  }

 private:
  void apply(Context& ctx) {
    const auto cmd = ctx.get(command_);
    if (!cmd) return;
    const uint64_t seq = ctx.packet(command_).seq;
    const auto now = std::chrono::steady_clock::now();
    if (!seen_ || seq != last_seq_) last_cmd_t_ = now;
    seen_ = true;
    last_seq_ = seq;
    const int max_pan = std::max(1, v::pan_speed_for(max_pan_rate_ * 180 / M_PI));
    const int max_tilt = std::max(1, v::tilt_speed_for(max_tilt_rate_ * 180 / M_PI));
    if (cmd->rates) {
      if (!std::isfinite(cmd->pan_rate) || !std::isfinite(cmd->tilt_rate))
        throw std::invalid_argument("visca_ptz: input 'command': pan_rate/tilt_rate not finite");
      double pan_rate = cmd->pan_rate, tilt_rate = cmd->tilt_rate;
      if (command_timeout_s_ > 0 &&
          std::chrono::duration<double>(now - last_cmd_t_).count() > command_timeout_s_)
        pan_rate = tilt_rate = 0;  // the controller went quiet: hold still
      const int ps = v::pan_speed_for(pan_rate * 180 / M_PI, max_pan);
      const int ts = v::tilt_speed_for(tilt_rate * 180 / M_PI, max_tilt);
      const v::PanDir pd = ps == 0        ? v::PanDir::Stop
                           : pan_rate > 0 ? v::PanDir::Left
                                          : v::PanDir::Right;
      const v::TiltDir td = ts == 0         ? v::TiltDir::Stop
                            : tilt_rate > 0 ? v::TiltDir::Up
                                            : v::TiltDir::Down;
      const auto drive = std::make_tuple(ps, static_cast<int>(pd), ts, static_cast<int>(td));
      if (sent_drive_ && *sent_drive_ == drive) return;
      camera_->command(v::pan_tilt_drive(address_, pd, td, std::max(ps, 1), std::max(ts, 1)),
                       "Pan-tiltDrive");
      sent_drive_ = drive;
      sent_abs_.reset();
    } else {
      if (!std::isfinite(cmd->pan) || !std::isfinite(cmd->tilt))
        throw std::invalid_argument("visca_ptz: input 'command': pan/tilt not finite");
      const auto target = std::make_pair(v::pan_counts_from_deg(-cmd->pan * 180 / M_PI),
                                         v::tilt_counts_from_deg(cmd->tilt * 180 / M_PI));
      if (sent_abs_ && *sent_abs_ == target) return;
      camera_->command(
          v::pan_tilt_absolute(address_, max_pan, max_tilt, target.first, target.second),
          "Pan-tiltDrive AbsolutePosition");
      sent_abs_ = target;
      sent_drive_.reset();
    }
  }

  Input<PanTiltCommand> command_;
  Output<PanTiltCommand> state_;
  std::string device_;
  int baud_ = 9600, address_ = 1, timeout_ms_ = 500, zoom_ = -1, zoom_sent_ = -1;
  double max_pan_rate_ = 0, max_tilt_rate_ = 0, period_s_ = 0.05, command_timeout_s_ = 0.5;
  std::unique_ptr<v::ViscaCamera> camera_;
  int64_t next_ns_ = 0;
  bool seen_ = false;
  uint64_t last_seq_ = 0;
  std::chrono::steady_clock::time_point last_cmd_t_, last_t_;
  std::optional<std::tuple<int, int, int, int>> sent_drive_;
  std::optional<std::pair<int, int>> sent_abs_;
  std::optional<PanTiltCommand> last_state_;
};

}  // namespace tether::hw

TETHER_PLUGIN(tether::hw::ViscaPtz, "visca_ptz")

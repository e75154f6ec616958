// velocity_mux: one base command from the linear (face area) and angular (rotation)
// controllers. Each arrival emits the sum of the latest values; a value older than `timeout`
// counts as zero, so a stalled controller cannot keep the base moving.
#include <tether/plugin.hpp>
#include <tether/types.hpp>

namespace tether::control {

class VelocityMux : public Node {
 public:
  void declare(Spec& s) override {
    s.doc("Combines a linear and an angular VelocityCommand into one (latest of each).");
    linear_ = s.input<VelocityCommand>("linear", "its `linear` field is used");
    angular_ = s.input<VelocityCommand>("angular", "its `angular` field is used");
    command_ = s.output<VelocityCommand>("command", "linear and angular together");
    s.sync(SyncPolicy::Any);
    s.param("timeout", &timeout_s_, 0.5,
            "a component older than this (s, by stamp) is taken as 0")
        .range(0, 1e6);
  }

  void start(const Params&) override { timeout_ns_ = static_cast<int64_t>(timeout_s_ * 1e9); }

  void process(Context& ctx) override {
    const int64_t now = ctx.stamp_ns();
    if (auto v = ctx.get(linear_)) lin_ = {v->linear, now, true};
    if (auto v = ctx.get(angular_)) ang_ = {v->angular, now, true};
    VelocityCommand c;
    c.linear = fresh(lin_, now) ? lin_.value : 0;
    c.angular = fresh(ang_, now) ? ang_.value : 0;
    ctx.send(command_, c);
  }

 private:
  struct Held { double value = 0; int64_t stamp = 0; bool valid = false; };
  bool fresh(const Held& h, int64_t now) const {
    return h.valid && now - h.stamp <= timeout_ns_;
  }
  Input<VelocityCommand> linear_, angular_;
  Output<VelocityCommand> command_;
  double timeout_s_ = 0.5;
  int64_t timeout_ns_ = 0;
  Held lin_, ang_;
};

}  // namespace tether::control

TETHER_PLUGIN(tether::control::VelocityMux, "velocity_mux")

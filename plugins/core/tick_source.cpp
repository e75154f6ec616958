// A clock: Empty messages at a fixed rate (real-time runs) or as fast as asked (deterministic).
#include <tether/plugin.hpp>

class TickSource : public tether::Node {
 public:
  void declare(tether::Spec& s) override {
    s.doc("Emits Empty ticks at a fixed rate, stamped with the tick time.");
    out_ = s.output<tether::Empty>("tick", "one tick");
    s.param("rate_hz", &rate_hz_, 10.0, "ticks per second").range(1e-3, 1e6);
    s.param("count", &count_, 0, "ticks to emit before ending (0: until stopped)").min(0);
  }
  void start(const tether::Params&) override { period_ns_ = static_cast<int64_t>(1e9 / rate_hz_); }
  void process(tether::Context& ctx) override {
    if (next_ == 0) next_ = tether::now_ns();
    ctx.sleep_until(next_);
    ctx.set_stamp(ctx.deterministic() ? sent_ * period_ns_ : next_);
    ctx.send(out_, tether::Empty{});
    next_ += period_ns_;
    if (count_ > 0 && ++sent_ >= count_) ctx.finish();
    else if (count_ == 0) ++sent_;
  }

 private:
  tether::Output<tether::Empty> out_;
  double rate_hz_ = 10;
  int64_t period_ns_ = 0, next_ = 0, count_ = 0, sent_ = 0;
};

TETHER_PLUGIN(TickSource, "tick_source")

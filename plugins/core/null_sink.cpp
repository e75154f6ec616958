// Consumes any stream; counts messages and reports the count and rate when the run ends.
#include <spdlog/spdlog.h>
#include <tether/plugin.hpp>

class NullSink : public tether::Node {
 public:
  void declare(tether::Spec& s) override {
    s.doc("Discards messages, logging how many arrived and at what rate.");
    in_ = s.input<tether::Any>("in", "any message");
    s.param("label", &label_, "", "name used in the final log line (default: node name)");
  }
  void process(tether::Context& ctx) override {
    if (count_++ == 0) first_ = ctx.stamp_ns();
    last_ = ctx.stamp_ns();
    if (label_.empty()) label_ = ctx.node_name();
  }
  void stop() override {
    double span = (last_ - first_) / 1e9;
    spdlog::info("{}: {} messages{}", label_.empty() ? "null_sink" : label_, count_,
                 count_ > 1 && span > 0 ? fmt::format(", {:.1f} per second of stamps", (count_ - 1) / span) : "");
  }
  uint64_t count() const { return count_; }

 private:
  tether::Input<tether::Any> in_;
  std::string label_;
  uint64_t count_ = 0;
  int64_t first_ = 0, last_ = 0;
};

TETHER_PLUGIN(NullSink, "null_sink")

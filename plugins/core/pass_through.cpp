// The smallest useful plugin: forwards every message unchanged (no copy: same payload).
#include <tether/plugin.hpp>

class PassThrough : public tether::Node {
 public:
  void declare(tether::Spec& s) override {
    s.doc("Forwards every message unchanged.");
    in_ = s.input<tether::Any>("in", "any message");
    out_ = s.output_like(in_, "out", "the same message");
  }
  void process(tether::Context& ctx) override { ctx.forward(out_, ctx.packet(in_)); }

 private:
  tether::Input<tether::Any> in_;
  tether::Output<tether::Any> out_;
};

TETHER_PLUGIN(PassThrough, "pass_through")

// Test-only nodes for the DDS tests (built into build/tests/ros2_plugins, never installed):
// a source that sends a given CDR sample (decoded by its Ros2Codec) a number of times, a
// sink that writes the CDR of what it receives as hex lines, and an Empty source (a type
// with no ROS 2 form).
#include <tether/framework_messages.hpp>
#include <tether/message_registry.hpp>
#include <tether/plugin.hpp>

#include <fstream>
#include <stdexcept>

namespace {

const tether::Ros2Codec* find_form(const std::string& ros_type, const std::string& as) {
  for (const auto& [mt, f] : tether::MessageRegistry::global().find_ros2(ros_type))
    if (f->decode && f->encode && (as.empty() || mt->name == as)) return f;
  return nullptr;
}

std::string unhex(const std::string& h) {
  std::string out;
  for (size_t i = 0; i + 1 < h.size(); i += 2) out += static_cast<char>(std::stoi(h.substr(i, 2), nullptr, 16));
  return out;
}
std::string hex(const std::string& b) {
  static const char* d = "0123456789abcdef";
  std::string out;
  for (unsigned char c : b) {
    out += d[c >> 4];
    out += d[c & 15];
  }
  return out;
}

class TestSource : public tether::Node {
 public:
  void declare(tether::Spec& s) override {
    tether::register_framework_messages();
    s.doc("test: sends cdr_hex (decoded as `as` from ros_type) `count` times");
    s.param("ros_type", &ros_type_, std::string(), "ROS type of the sample");
    s.param("as", &as_, std::string(), "tether type");
    s.param("cdr_hex", &hex_, std::string(), "the sample");
    s.param("count", &count_, 3, "copies");
    s.param("period_s", &period_, 0.05, "between copies");
    out_ = s.output_of_type("out", s.config<std::string>("as", "*"), "the sample");
  }
  void start(const tether::Params&) override {
    form_ = find_form(ros_type_, as_);
    if (!form_) throw std::runtime_error("no form " + ros_type_ + " as " + as_);
  }
  void process(tether::Context& ctx) override {
    if (sent_ >= count_) {
      ctx.finish();
      return;
    }
    if (next_ == 0) next_ = tether::now_ns();
    ctx.sleep_until(next_);
    next_ += static_cast<int64_t>(period_ * 1e9);
    tether::Ros2Header h;
    tether::Packet p = form_->decode(unhex(hex_), &h);
    ctx.forward(out_, p.restamped(p.stamp_ns, sent_++));
  }

 private:
  std::string ros_type_, as_, hex_;
  int64_t count_ = 3, sent_ = 0, next_ = 0;
  double period_ = 0.05;
  const tether::Ros2Codec* form_ = nullptr;
  tether::Output<tether::Any> out_;
};

class TestSink : public tether::Node {
 public:
  void declare(tether::Spec& s) override {
    tether::register_framework_messages();
    s.doc("test: writes the CDR (ros_type) of each message as a hex line to `path`");
    in_ = s.input<tether::Any>("in", "anything with a ROS 2 form");
    s.param("path", &path_, std::string(), "output file");
    s.param("ros_type", &ros_type_, std::string(), "ROS type to encode as");
    s.param("delay_s", &delay_s_, 0.0, "seconds to spend on each message (a slow consumer)");
    s.param("frame_id", &frame_id_, std::string(), "header.frame_id");
    s.param("stamps_path", &stamps_path_, std::string(),
            "also write each packet's stamp (ns) and tether::now_ns() at arrival to this file");
  }
  void start(const tether::Params&) override {
    out_.open(path_, std::ios::app);
    if (!stamps_path_.empty()) stamps_.open(stamps_path_, std::ios::app);
  }
  void process(tether::Context& ctx) override {
    const tether::Packet& p = ctx.packet(in_);
    const tether::MessageType* mt = tether::MessageRegistry::global().find(p.type());
    const tether::Ros2Codec* f = mt ? mt->ros2_form(ros_type_) : nullptr;
    if (!f || !f->encode) throw std::runtime_error(std::string("no ROS form for ") + p.type());
    if (stamps_.is_open()) stamps_ << p.stamp_ns << " " << tether::now_ns() << std::endl;
    out_ << hex(f->encode(p, tether::Ros2Header{p.stamp_ns, frame_id_}, {})) << std::endl;
    if (delay_s_ > 0) ctx.sleep_until(tether::now_ns() + static_cast<int64_t>(delay_s_ * 1e9));
  }

 private:
  double delay_s_ = 0;
  tether::Input<tether::Any> in_;
  std::string path_, ros_type_, frame_id_, stamps_path_;
  std::ofstream out_, stamps_;
};

class TestTick : public tether::Node {
 public:
  void declare(tether::Spec& s) override {
    s.doc("test: one Empty message");
    out_ = s.output<tether::Empty>("out", "ticks");
  }
  void process(tether::Context& ctx) override {
    ctx.send(out_, tether::Empty{});
    ctx.finish();
  }

 private:
  tether::Output<tether::Empty> out_;
};

}  // namespace

TETHER_PLUGIN(TestSource, "ros2_test_source")
TETHER_PLUGIN(TestSink, "ros2_test_sink")
TETHER_PLUGIN(TestTick, "ros2_test_tick")

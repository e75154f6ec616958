#include "test_nodes.hpp"

#include <gtest/gtest.h>
#include <tether/registry.hpp>

#include <chrono>
#include <stdexcept>
#include <thread>

namespace tt {

// t_counter
void Counter::declare(tether::Spec& s) {
  s.doc("test: counts up");
  out_ = s.output<Value>("value", "the count");
  s.param("count", 10, "how many").min(0);
  s.param("step_ms", 10.0, "stamp step").min(0);
  s.param("offset_ms", 0.0, "first stamp");
  s.param("rate_hz", 0.0, "pace to this rate in real-time runs (0: as fast as possible)").min(0);
}
void Counter::start(const tether::Params& p) {
  count_ = p.get<int64_t>("count");
  step_ = static_cast<int64_t>(p.get<double>("step_ms") * 1e6);
  offset_ = static_cast<int64_t>(p.get<double>("offset_ms") * 1e6);
  rate_ = p.get<double>("rate_hz");
  k_ = 0;
  t0_ = tether::now_ns();
}
void Counter::process(tether::Context& ctx) {
  if (k_ >= count_) {
    ctx.finish();
    return;
  }
  if (rate_ > 0) ctx.sleep_until(t0_ + static_cast<int64_t>(k_ * 1e9 / rate_));
  if (ctx.stopping()) {
    ctx.finish();
    return;
  }
  ctx.set_stamp(offset_ + k_ * step_);
  ctx.send(out_, Value{k_});
  ++k_;
}

// t_plant
void Plant::declare(tether::Spec& s) {
  s.doc("test: a source with a fed-back command");
  u_ = s.input<Value>("u", "command fed back on a delayed edge").latest().optional();
  out_ = s.output<Value>("value", "the count");
  s.param("count", 10, "how many").min(0);
  s.param("rate_hz", 0.0, "pace to this rate in real-time runs (0: as fast as possible)").min(0);
}
void Plant::start(const tether::Params& p) {
  count_ = p.get<int64_t>("count");
  rate_ = p.get<double>("rate_hz");
  t0_ = tether::now_ns();
}
void Plant::process(tether::Context& ctx) {
  if (k_ >= count_ || ctx.stopping()) {
    ctx.finish();
    return;
  }
  if (rate_ > 0) ctx.sleep_until(t0_ + static_cast<int64_t>(k_ * 1e9 / rate_));
  auto u = ctx.get(u_);
  commands.push_back(u ? u->v : -1);
  ctx.set_stamp((k_ + 1) * 1000000);
  ctx.send(out_, Value{k_});
  ++k_;
}

// t_recorder
void Recorder::declare(tether::Spec& s) {
  s.doc("test: records values");
  in_ = s.input<Value>("value", "values to record");
  hint_ = s.input<Value>("hint", "a fed-back value").latest().optional();
  s.param("sleep_us", 0, "time spent per message").min(0);
}
void Recorder::start(const tether::Params& p) { sleep_us_ = p.get<int64_t>("sleep_us"); }
void Recorder::process(tether::Context& ctx) {
  if (sleep_us_) std::this_thread::sleep_for(std::chrono::microseconds(sleep_us_));
  auto v = ctx.get(in_);
  auto h = ctx.get(hint_);
  seen.push_back({v->v, ctx.stamp_ns(), ctx.packet(in_).seq, h ? h->v : -1});
}

// t_scale
void Scale::declare(tether::Spec& s) {
  s.doc("test: multiplies");
  in_ = s.input<Value>("in", "input");
  out_ = s.output<Value>("out", "scaled");
  s.param("factor", 2, "multiplier");
  s.param("throw_at", -1, "value on which process() throws");
  s.param("hang_ms", 0, "sleep this long on the first message").min(0);
}
void Scale::start(const tether::Params& p) {
  factor_ = p.get<int64_t>("factor");
  throw_at_ = p.get<int64_t>("throw_at");
  hang_ms_ = p.get<int64_t>("hang_ms");
}
void Scale::process(tether::Context& ctx) {
  auto v = ctx.get(in_);
  if (v->v == throw_at_) throw std::runtime_error("bad value " + std::to_string(v->v));
  if (hang_ms_ > 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(hang_ms_));
    hang_ms_ = 0;
  }
  ctx.send(out_, Value{v->v * factor_});
}

namespace {

/// a + b, with the synchronisation given by the template argument.
template <tether::SyncPolicy P>
class Join : public tether::Node {
 public:
  void declare(tether::Spec& s) override {
    s.doc("test: adds two streams");
    a_ = s.input<Value>("a", "first");
    b_ = s.input<Value>("b", "second");
    out_ = s.output<Value>("sum", "a + b (the present one for Any)");
    s.sync(P, 0.004);
  }
  void process(tether::Context& ctx) override {
    auto a = ctx.get(a_);
    auto b = ctx.get(b_);
    ctx.send(out_, Value{(a ? a->v : 0) * 1000 + (b ? b->v : 0)});
  }

 private:
  tether::Input<Value> a_, b_;
  tether::Output<Value> out_;
};

class ImageSource : public tether::Node {
 public:
  void declare(tether::Spec& s) override {
    s.doc("test: one image");
    out_ = s.output<tether::Image>("image", "a frame");
    s.param("mode", "colour", "what to send").choices({"colour", "grey"});
    s.param("width", 32, "width").range(1, 4096);
  }
  void process(tether::Context& ctx) override {
    ctx.send(out_, tether::Image{cv::Mat(8, 8, CV_8UC3), "bgr8", {}});
    ctx.finish();
  }

 private:
  tether::Output<tether::Image> out_;
};

class TargetSink : public tether::Node {
 public:
  void declare(tether::Spec& s) override {
    s.doc("test: needs targets");
    in_ = s.input<tether::Target>("target", "targets");
    s.param("gain", 1.0, "a gain").range(0, 10);
    s.param("enabled", true, "a switch");
    s.param("limits", std::vector<double>{0, 1}, "a list").range(-5, 5).size(2);
    s.param("device", "", "a required path").required();
  }
  void process(tether::Context&) override {}

 private:
  tether::Input<tether::Target> in_;
};

/// Fails in start().
class BadStart : public tether::Node {
 public:
  void declare(tether::Spec& s) override {
    s.doc("test: cannot start");
    in_ = s.input<Value>("in", "input");
  }
  void start(const tether::Params&) override { throw std::runtime_error("device missing"); }
  void process(tether::Context&) override {}

 private:
  tether::Input<Value> in_;
};

}  // namespace
}  // namespace tt

TETHER_PLUGIN(tt::Counter, "t_counter")
TETHER_PLUGIN(tt::Recorder, "t_recorder")
TETHER_PLUGIN(tt::Plant, "t_plant")
TETHER_PLUGIN(tt::Scale, "t_scale")
TETHER_PLUGIN(tt::Join<tether::SyncPolicy::Exact>, "t_join_exact")
TETHER_PLUGIN(tt::Join<tether::SyncPolicy::Approximate>, "t_join_approx")
TETHER_PLUGIN(tt::Join<tether::SyncPolicy::Any>, "t_join_any")
TETHER_PLUGIN(tt::ImageSource, "t_image_source")
TETHER_PLUGIN(tt::TargetSink, "t_target_sink")
TETHER_PLUGIN(tt::BadStart, "t_bad_start")

namespace {
// Every framework test sees the plugins of the build tree (pass_through, null_sink ...),
// whichever case CTest runs alone.
class LoadPlugins : public ::testing::Environment {
 public:
  void SetUp() override { tether::PluginRegistry::global().load_default(); }
};
const auto* const kLoadPlugins = ::testing::AddGlobalTestEnvironment(new LoadPlugins);  // NOLINT: gtest owns it
}  // namespace

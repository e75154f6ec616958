// Test nodes (built into the test executables): a source that plays a scripted list of
// Targets with chosen stamps, and recorders that keep what a node sent, by node name.
#pragma once

#include <tether/plugin.hpp>
#include <tether/types.hpp>

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace ttest {

struct Scripted {
  int64_t stamp_ns;
  tether::Target target;
};

/// What the next run of `test_target_script` plays.
inline std::vector<Scripted>& script() {
  static std::vector<Scripted> s;
  return s;
}

template <class T>
std::map<std::string, std::vector<std::pair<int64_t, T>>>& records() {
  static std::map<std::string, std::vector<std::pair<int64_t, T>>> r;
  return r;
}

class TargetScript : public tether::Node {
 public:
  void declare(tether::Spec& s) override {
    s.doc("test: plays ttest::script()");
    out_ = s.output<tether::Target>("target", "scripted target");
  }
  void start(const tether::Params&) override { next_ = 0; }
  void process(tether::Context& ctx) override {
    if (next_ >= script().size()) return ctx.finish();
    ctx.set_stamp(script()[next_].stamp_ns);
    ctx.send(out_, script()[next_].target);
    ++next_;
  }

 private:
  tether::Output<tether::Target> out_;
  size_t next_ = 0;
};

template <class T>
class Recorder : public tether::Node {
 public:
  void declare(tether::Spec& s) override {
    s.doc("test: records messages");
    in_ = s.input<T>("in", "recorded");
  }
  void start(const tether::Params&) override {}
  void process(tether::Context& ctx) override {
    records<T>()[ctx.node_name()].emplace_back(ctx.stamp_ns(), *ctx.get(in_));
  }

 private:
  tether::Input<T> in_;
};

using TargetRecorder = Recorder<tether::Target>;
using EstimateRecorder = Recorder<tether::StateEstimate>;
using WindowRecorder = Recorder<tether::Window>;
using PanTiltRecorder = Recorder<tether::PanTiltCommand>;
using VelocityRecorder = Recorder<tether::VelocityCommand>;

/// A present target centred at (x, y) with a w x h person box around it.
inline tether::Target target_at(double x, double y, double w = 40, double h = 100) {
  tether::Target t;
  t.present = true;
  t.center = {x, y};
  t.area = 400;
  t.box = {x - w / 2, y - 10, w, h};
  t.confidence = 1;
  return t;
}

inline tether::Target missed() { return tether::Target{}; }

}  // namespace ttest

// Registered once per test executable (include this header from exactly one .cpp per test).
TETHER_PLUGIN(ttest::TargetScript, "test_target_script")
TETHER_PLUGIN(ttest::TargetRecorder, "test_record_target")
TETHER_PLUGIN(ttest::EstimateRecorder, "test_record_estimate")
TETHER_PLUGIN(ttest::WindowRecorder, "test_record_window")
TETHER_PLUGIN(ttest::PanTiltRecorder, "test_record_pan_tilt")
TETHER_PLUGIN(ttest::VelocityRecorder, "test_record_velocity")

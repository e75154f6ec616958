// Nodes used by the framework tests, linked into the test executables (built-in plugins).
// A node instance lives for one run: tests read what a node saw from the instance that ran,
// `dynamic_cast<tt::Recorder*>(graph->node("rec"))` after Runtime::run (or
// Harness::instance<tt::Recorder>()), never from global state.
#pragma once

#include <tether/plugin.hpp>
#include <tether/types.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace tt {

struct Value {
  int64_t v = 0;
};

/// One message a Recorder received.
struct Seen {
  int64_t v, stamp;
  uint64_t seq;
  int64_t hint;  // latest value of the hint input, -1 when none
};

/// Counts its stop() calls (the runtime must stop every started node exactly once).
class CountsStops : public tether::Node {
 public:
  void stop() override { ++stops; }
  int stops = 0;
};

/// t_counter: values 0..count-1 with stamps offset + k*step; optional real-time pacing.
class Counter : public CountsStops {
 public:
  void declare(tether::Spec& s) override;
  void start(const tether::Params& p) override;
  void process(tether::Context& ctx) override;

 private:
  tether::Output<Value> out_;
  int64_t count_ = 0, step_ = 0, offset_ = 0, k_ = 0, t0_ = 0;
  double rate_ = 0;
};

/// t_plant: a source whose only input is latest() (a simulator's command): fires on its own,
/// sends 0..count-1 and keeps the newest command it saw at each firing (-1 when none).
class Plant : public CountsStops {
 public:
  void declare(tether::Spec& s) override;
  void start(const tether::Params& p) override;
  void process(tether::Context& ctx) override;
  std::vector<int64_t> commands;  ///< per firing

 private:
  tether::Input<Value> u_;
  tether::Output<Value> out_;
  int64_t count_ = 0, k_ = 0, t0_ = 0;
  double rate_ = 0;
};

/// t_recorder: keeps every value with its stamp, sequence number and latest hint.
class Recorder : public CountsStops {
 public:
  void declare(tether::Spec& s) override;
  void start(const tether::Params& p) override;
  void process(tether::Context& ctx) override;
  std::vector<Seen> seen;  ///< in arrival order (written by the node's thread during the run)

 private:
  tether::Input<Value> in_, hint_;
  int64_t sleep_us_ = 0;
};

/// t_scale: v -> v * factor; throws on the value `throw_at` (when >= 0).
class Scale : public CountsStops {
 public:
  void declare(tether::Spec& s) override;
  void start(const tether::Params& p) override;
  void process(tether::Context& ctx) override;

 private:
  tether::Input<Value> in_;
  tether::Output<Value> out_;
  int64_t factor_ = 2, throw_at_ = -1, hang_ms_ = 0;
};

}  // namespace tt

TETHER_MESSAGE_TYPE(tt::Value, "test.Value")

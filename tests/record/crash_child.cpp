// Child process for the crash-safety tests: records until the parent kills or interrupts it.
//   record_crash_child writer PATH   McapWriter alone, unchunked and flushed per message
//                                    (flush: true), one Target message per millisecond
//   record_crash_child chunked PATH COMPRESSION   McapWriter alone, chunked (16 KiB chunks),
//                                    printing "on_disk N" each time a chunk is handed to the OS
//   record_crash_child idle PATH     a real-time graph whose source sends 20 Targets and then
//                                    nothing (a stream that stops, a source that hangs)
//   record_crash_child graph PATH [flush]   a real-time graph: paced Target source ->
//                                    mcap_recorder (chunked, or flush: true), with SIGINT/SIGTERM
//                                    handlers (exit 130 when interrupted)
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include <tether/plugin.hpp>
#include <tether/types.hpp>

#include "graph_run.hpp"

#include "mcap_writer.hpp"
#include "packet_codec.hpp"

namespace {

// Targets at 1 kHz, stamped with the clock, until the run stops.
class PacedTargets : public tether::Node {
 public:
  void declare(tether::Spec& s) override {
    s.doc("crash test: Targets at 1 kHz until stopped");
    out_ = s.output<tether::Target>("target", "");
  }
  void process(tether::Context& ctx) override {
    if (ctx.stopping()) return ctx.finish();
    if (next_ns_ == 0) next_ns_ = tether::now_ns();
    ctx.sleep_until(next_ns_);
    next_ns_ += 1'000'000;
    ctx.set_stamp(tether::now_ns());
    tether::Target t;
    t.present = true;
    t.center = {static_cast<double>(n_), 1.0 / (n_ + 1)};
    t.id = static_cast<int>(n_++);
    ctx.send(out_, t);
  }

 private:
  tether::Output<tether::Target> out_;
  int64_t next_ns_ = 0;
  uint64_t n_ = 0;
};

}  // namespace

// 20 Targets at 1 kHz, then nothing until the run stops.
class TwentyTargets : public tether::Node {
 public:
  void declare(tether::Spec& s) override {
    s.doc("crash test: 20 Targets, then idle");
    out_ = s.output<tether::Target>("target", "");
  }
  void process(tether::Context& ctx) override {
    if (ctx.stopping()) return ctx.finish();
    if (n_ >= 20) {
      ctx.sleep_until(tether::now_ns() + 50'000'000);
      return;
    }
    ctx.sleep_until(tether::now_ns() + 1'000'000);
    ctx.set_stamp(tether::now_ns());
    tether::Target t;
    t.id = n_++;
    ctx.send(out_, t);
  }

 private:
  tether::Output<tether::Target> out_;
  int n_ = 0;
};

TETHER_PLUGIN(PacedTargets, "rt_paced_targets")
TETHER_PLUGIN(TwentyTargets, "rt_twenty_targets")

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s writer|chunked|graph PATH [COMPRESSION|flush]\n", argv[0]);
    return 2;
  }
  const std::string mode = argv[1], path = argv[2], extra = argc > 3 ? argv[3] : "";
  using namespace tether::record;
  if (mode == "writer" || mode == "chunked") {
    McapWriterOptions o;
    o.flush_each_message = mode == "writer";
    if (!extra.empty()) o.compression = extra;
    o.chunk_size = 16 * 1024;
    McapWriter w(path, o);
    uint64_t reported = 0;
    const ChannelEncoding e = channel_encoding("Target", {});
    const uint16_t c = w.add_channel(w.add_schema(e.schema_name, e.schema_encoding, e.schema_text),
                                     "/target", "json", {{"tether_type", "Target"}});
    for (uint32_t i = 0;; ++i) {
      tether::Target t;
      t.id = static_cast<int>(i);
      const int64_t stamp = tether::now_ns();
      w.write_message(c, i, stamp, stamp,
                      encode_packet(tether::Packet::of<tether::Target>(
                                        std::make_shared<const tether::Target>(t), stamp),
                                    {}));
      if (mode == "chunked" && w.messages_on_disk() != reported) {
        reported = w.messages_on_disk();
        std::printf("on_disk %llu\n", static_cast<unsigned long long>(reported));
        std::fflush(stdout);
      }
      if (mode == "writer" || i % 8 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  tether::GraphDesc g;
  g.add_node("src", mode == "idle" ? "rt_twenty_targets" : "rt_paced_targets");
  g.add_node("rec", "mcap_recorder").params["path"] = tether::ConfigValue(path);
  g.nodes.back().params["topics"] = tether::ConfigValue("/target");
  if (extra == "flush") g.nodes.back().params["flush"] = tether::ConfigValue(true);
  g.add_edge("src.target", "rec.in0");
  return tether_test::run_interruptible(g, tether::RunOptions{}, TETHER_PLUGIN_DIR);
}

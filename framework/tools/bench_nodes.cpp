#include "bench_nodes.hpp"

#include <chrono>
#include <thread>

namespace tether::bench {

ChainProbe& chain_probe() {
  static ChainProbe probe;
  return probe;
}

void BenchSource::declare(Spec& s) {
  s.doc("Benchmark source: numbered messages stamped with their send time.");
  out_ = s.output<Any>("out", "Empty or Image messages");
  s.param("messages", 100000, "how many to send").min(1);
  s.param("payload", "empty", "message type").choices({"empty", "image"});
  s.param("width", 640, "image width").range(1, 16384);
  s.param("height", 480, "image height").range(1, 16384);
  s.param("in_flight", 0, "at most this many unfinished messages (0: no limit)").min(0);
}

void BenchSource::start(const Params& p) {
  messages_ = p.get<int64_t>("messages");
  payload_ = p.get<std::string>("payload");
  in_flight_ = p.get<int64_t>("in_flight");
  sent_ = 0;
  first_ns = 0;
  chain_probe().received = 0;  // (wake_at is BenchIdle's: it may have started first)
  frames_.clear();
  if (payload_ == "image")  // a ring of frames, as a camera driver's buffers
    for (int i = 0; i < 4; ++i)
      frames_.emplace_back(p.get<int>("height"), p.get<int>("width"), CV_8UC3, cv::Scalar(i, 2 * i, 3 * i));
}

void BenchSource::process(Context& ctx) {
  if (in_flight_ > 0)
    while (sent_ - static_cast<int64_t>(chain_probe().received.load(std::memory_order_acquire)) >=
               in_flight_ &&
           !ctx.stopping())
      std::this_thread::yield();
  ctx.set_stamp(now_ns());
  if (sent_ == 0) first_ns = ctx.stamp_ns();
  if (payload_ == "image") {
    auto img = std::make_shared<Image>();
    img->pixels = frames_[sent_ % frames_.size()];  // shares the pixels
    ctx.forward(out_, Packet::of<Image>(std::move(img), ctx.stamp_ns(), sent_));
  } else {
    ctx.forward(out_, Packet::of<Empty>(std::make_shared<Empty>(), ctx.stamp_ns(), sent_));
  }
  if (++sent_ >= messages_) ctx.finish();
}

void BenchRelay::declare(Spec& s) {
  s.doc("Benchmark relay: records hop latency and forwards the payload.");
  in_ = s.input<Any>("in", "any message");
  out_ = s.output_like(in_, "out", "the same payload, restamped");
}

void BenchRelay::process(Context& ctx) {
  const Packet& p = ctx.packet(in_);
  int64_t t = now_ns();
  hop_ns.push_back(t - p.stamp_ns);
  ctx.forward(out_, p.restamped(t, p.seq));
}

void BenchIdle::declare(Spec& s) {
  s.doc("Benchmark idle source: sends nothing; ends when the chain's sink has everything.");
  out_ = s.output<Any>("out", "nothing, ever");
  s.param("until_received", 1, "end once the sink has this many messages").min(1);
}

void BenchIdle::start(const Params& p) {
  until_ = p.get<int64_t>("until_received");
  chain_probe().wake_at = until_;
}

void BenchIdle::process(Context& ctx) {
  // Asleep on its own thread until the sink has everything (or the run stops), so that it
  // takes no time from the chain.
  ChainProbe& probe = chain_probe();
  std::unique_lock<std::mutex> lock(probe.m);
  probe.arrived.wait_for(lock, std::chrono::milliseconds(50), [&] {
    return probe.received.load(std::memory_order_acquire) >= until_ || ctx.stopping();
  });
  if (probe.received.load(std::memory_order_acquire) >= until_) ctx.finish();
}

void BenchSink::declare(Spec& s) {
  s.doc("Benchmark sink: records hop latency and counts arrivals.");
  in_ = s.input<Any>("in", "any message");
}

void BenchSink::process(Context& ctx) {
  int64_t t = now_ns();
  hop_ns.push_back(t - ctx.packet(in_).stamp_ns);
  if (first_ns == 0) first_ns = t;
  last_ns = t;
  ChainProbe& probe = chain_probe();
  if (probe.received.fetch_add(1, std::memory_order_release) + 1 ==
      probe.wake_at.load(std::memory_order_relaxed)) {
    std::lock_guard<std::mutex> lock(probe.m);
    probe.arrived.notify_all();
  }
}

}  // namespace tether::bench

TETHER_PLUGIN(tether::bench::BenchSource, "bench_source")
TETHER_PLUGIN(tether::bench::BenchRelay, "bench_relay")
TETHER_PLUGIN(tether::bench::BenchSink, "bench_sink")
TETHER_PLUGIN(tether::bench::BenchIdle, "bench_idle")

// Nodes of `tether bench chain`, linked into the CLI (registered as built-in plugins) so that
// the command can read what they measured.
#pragma once

#include <tether/plugin.hpp>
#include <tether/types.hpp>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <vector>

namespace tether::bench {

/// Counts what reached the end of the chain; the source reads it to keep one message in flight.
/// The sink wakes `arrived` when the count reaches `wake_at` (BenchIdle's end).
struct ChainProbe {
  std::atomic<uint64_t> received{0};
  std::atomic<uint64_t> wake_at{0};
  std::mutex m;
  std::condition_variable arrived;
};
ChainProbe& chain_probe();

/// Sends `messages` packets (Empty or Image sharing a preallocated frame), each stamped with
/// its send time. `in_flight` > 0: waits until the sink is at most that many behind.
class BenchSource : public Node {
 public:
  void declare(Spec& s) override;
  void start(const Params& p) override;
  void process(Context& ctx) override;
  int64_t first_ns = 0;  ///< when it sent its first message (steady clock)

 private:
  Output<Any> out_;
  int64_t messages_ = 0, sent_ = 0, in_flight_ = 0;
  std::string payload_;
  std::vector<cv::Mat> frames_;
};

/// Records the hop latency (now - stamp of the arriving packet) and forwards the same payload
/// restamped with its own send time.
class BenchRelay : public Node {
 public:
  void declare(Spec& s) override;
  void process(Context& ctx) override;
  std::vector<int64_t> hop_ns;

 protected:
  Input<Any> in_;
  Output<Any> out_;
};

/// Feeds the idle nodes of `tether bench chain --idle-nodes N`: sends nothing, and ends (which
/// ends them) once the chain's sink has received `until_received` messages.
class BenchIdle : public Node {
 public:
  void declare(Spec& s) override;
  void start(const Params& p) override;
  void process(Context& ctx) override;

 private:
  Output<Any> out_;
  uint64_t until_ = 0;
};

class BenchSink : public BenchRelay {
 public:
  void declare(Spec& s) override;
  void process(Context& ctx) override;
  int64_t first_ns = 0, last_ns = 0;
};

}  // namespace tether::bench

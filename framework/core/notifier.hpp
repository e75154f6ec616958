// Wake: what a queue calls when its state changes (a message or the end of the stream for its
// consumer, room for its producer): a thread's Notifier, or a pool node's entry in the worker
// pool's ready queue. Notifier: wakes a waiting thread. Spins briefly (yielding) before
// sleeping on a futex, so that a hop between two busy threads costs a cache-line transfer, not
// a kernel wake-up.
#pragma once

#include <linux/futex.h>
#include <sched.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <climits>
#include <cstdint>
#include <ctime>

#include "tether/packet.hpp"

namespace tether::detail {

class Wake {
 public:
  virtual void wake() = 0;

 protected:
  ~Wake() = default;
};

/// The threads that wait on one Notifier (a source's, a named thread's) all take every change:
/// notify() wakes them all.
class Notifier final : public Wake {
 public:
  void wake() override { notify(); }
  uint32_t epoch() const { return epoch_.load(std::memory_order_seq_cst); }

  void notify() {
    epoch_.fetch_add(1, std::memory_order_seq_cst);
    if (waiters_.load(std::memory_order_seq_cst) > 0)
      syscall(SYS_futex, reinterpret_cast<uint32_t*>(&epoch_), FUTEX_WAKE_PRIVATE, INT_MAX,
              nullptr, nullptr, 0);
  }

  /// Returns when epoch() differs from `seen`, or after about `timeout_ns`.
  void wait(uint32_t seen, int64_t spin_ns, int64_t timeout_ns) {
    int64_t start = now_ns();
    for (int i = 0; epoch_.load(std::memory_order_acquire) == seen; ++i) {
      if ((i & 63) == 63) {
        if (now_ns() - start > spin_ns) break;
        sched_yield();
      }
    }
    if (epoch_.load(std::memory_order_acquire) != seen) return;
    waiters_.fetch_add(1, std::memory_order_seq_cst);
    timespec ts{static_cast<time_t>(timeout_ns / 1000000000), static_cast<long>(timeout_ns % 1000000000)};
    if (epoch_.load(std::memory_order_seq_cst) == seen)
      syscall(SYS_futex, reinterpret_cast<uint32_t*>(&epoch_), FUTEX_WAIT_PRIVATE, seen, &ts,
              nullptr, 0);
    waiters_.fetch_sub(1, std::memory_order_seq_cst);
  }

 private:
  std::atomic<uint32_t> epoch_{0};
  std::atomic<int> waiters_{0};
};

}  // namespace tether::detail

// ReadyQueue: the worker pool's queue of nodes that are ready to fire, nearest the sinks first
// (as MediaPipe's scheduler queue orders calculators), and the idle workers that wait on it.
// A push wakes one sleeping worker, not all of them; a worker that finds the queue empty spins
// briefly (yielding) before it sleeps on a futex.
#pragma once

#include <linux/futex.h>
#include <sched.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <climits>
#include <cstdint>
#include <ctime>
#include <mutex>
#include <vector>

#include "tether/packet.hpp"

namespace tether::detail {

class ReadyQueue {
 public:
  struct Item {
    int rank = 0;   ///< edges on the longest path down to a sink: 0 for a sink
    int order = 0;  ///< position in topological order: on equal ranks the later node goes first
    int id = 0;     ///< the pool's index of the node
  };

  /// True when `a` goes after `b` (a max-heap on "goes first").
  static bool after(const Item& a, const Item& b) {
    if (a.rank != b.rank) return a.rank > b.rank;
    if (a.order != b.order) return a.order < b.order;
    return a.id > b.id;
  }

  /// Queues `item` and wakes one sleeping worker, if any sleeps.
  void push(const Item& item) {
    {
      std::lock_guard<std::mutex> lock(m_);
      heap_.push_back(item);
      std::push_heap(heap_.begin(), heap_.end(), after);
      size_.store(heap_.size(), std::memory_order_seq_cst);
    }
    if (sleepers_.load(std::memory_order_seq_cst) > 0) {
      epoch_.fetch_add(1, std::memory_order_seq_cst);
      const long n = syscall(SYS_futex, reinterpret_cast<uint32_t*>(&epoch_), FUTEX_WAKE_PRIVATE,
                             1, nullptr, nullptr, 0);
      wakes_.fetch_add(1, std::memory_order_relaxed);
      if (n > 0) woken_.fetch_add(static_cast<uint64_t>(n), std::memory_order_relaxed);
    }
  }

  bool try_pop(Item& out) {
    if (size_.load(std::memory_order_seq_cst) == 0) return false;
    std::lock_guard<std::mutex> lock(m_);
    if (heap_.empty()) return false;
    std::pop_heap(heap_.begin(), heap_.end(), after);
    out = heap_.back();
    heap_.pop_back();
    size_.store(heap_.size(), std::memory_order_seq_cst);
    return true;
  }

  size_t size() const { return size_.load(std::memory_order_relaxed); }

  /// Read before the caller looks at what else may end its wait (the end of the run, an
  /// abort), then passed to wait(): a wake_all() after that look is never missed.
  uint32_t epoch() const { return epoch_.load(std::memory_order_seq_cst); }

  /// Returns when the queue may hold an item, when epoch() differs from `seen` (a push with a
  /// sleeper, wake_all()), or after about `timeout_ns` (<= 0: no limit). Spins up to `spin_ns`.
  void wait(uint32_t seen, int64_t spin_ns, int64_t timeout_ns) {
    const int64_t start = now_ns();
    for (int i = 0; idle(seen); ++i) {
      if ((i & 63) == 63) {
        if (now_ns() - start > spin_ns) break;
        sched_yield();
      }
    }
    if (!idle(seen)) return;
    // seq_cst with push()'s `size_` then `sleepers_`: either push() sees this sleeper and
    // moves the epoch, or this sees the item; never both miss.
    sleepers_.fetch_add(1, std::memory_order_seq_cst);
    if (idle(seen)) {
      timespec ts{static_cast<time_t>(timeout_ns / 1000000000),
                  static_cast<long>(timeout_ns % 1000000000)};
      syscall(SYS_futex, reinterpret_cast<uint32_t*>(&epoch_), FUTEX_WAIT_PRIVATE, seen,
              timeout_ns > 0 ? &ts : nullptr, nullptr, 0);
    }
    sleepers_.fetch_sub(1, std::memory_order_seq_cst);
  }

  /// Every worker (the end of the run, an abort): they look at the run's state again.
  void wake_all() {
    epoch_.fetch_add(1, std::memory_order_seq_cst);
    syscall(SYS_futex, reinterpret_cast<uint32_t*>(&epoch_), FUTEX_WAKE_PRIVATE, INT_MAX,
            nullptr, nullptr, 0);
  }

  /// Futex wake-ups that push() made (each of one worker).
  uint64_t wakes() const { return wakes_.load(std::memory_order_relaxed); }
  /// Workers that push()'s wake-ups took out of their sleep, as the kernel counted them.
  uint64_t woken() const { return woken_.load(std::memory_order_relaxed); }
  /// Workers asleep (or about to sleep) in wait().
  int sleepers() const { return sleepers_.load(std::memory_order_seq_cst); }

 private:
  bool idle(uint32_t seen) const {
    return size_.load(std::memory_order_seq_cst) == 0 &&
           epoch_.load(std::memory_order_seq_cst) == seen;
  }

  std::mutex m_;
  std::vector<Item> heap_;
  std::atomic<size_t> size_{0};
  std::atomic<uint32_t> epoch_{0};
  std::atomic<int> sleepers_{0};
  std::atomic<uint64_t> wakes_{0};
  std::atomic<uint64_t> woken_{0};
};

}  // namespace tether::detail
